"""The drop's page: the x semi-axis of every method against the damped linear
oscillation, the viscous normal mode of Lamb's problem (1932)."""

from __future__ import annotations

import math

import numpy as np

from cases.droplet_oscillation.analytic import drop_normal_mode_2d
from validation.report import plots as P
from validation.report.analysis import across


def plots(runs: list, folder) -> list:
    from cases.droplet_oscillation import Params

    p = Params()
    t = np.linspace(0, p.t_end, 400)
    s = drop_normal_mode_2d(p.sigma, p.R, p.rho0, p.nu)
    a0 = p.R * (1 + p.eps)
    curve = p.R + (a0 - p.R) * np.exp(s.real * t) * np.cos(s.imag * t)
    return [P.series_plot(runs, "semi_axis", (t, curve, "linear viscous normal mode"),
                          "t", "x semi-axis / R", folder / "droplet_semi_axis.png",
                          1.0, 1 / p.R)]


CURVATURE = {
    "gerris": ("Gerris", "height-function curvature, balanced-force surface tension"),
    "interfoam": ("interFoam", "curvature from the gradient of the volume fraction, which "
                               "interface compression keeps about two cells thick"),
}


def findings(runs: list) -> list:
    """Which grid solver is the capillary reference, from the drop at rest of each one's
    finest finished run: the one whose Laplace jump errs least."""
    finest = {}
    for r in runs:
        if r.get("solver") in CURVATURE and r.get("status") == "ok" and \
                math.isfinite(r["metrics"].get("laplace_jump_error", math.nan)):
            if r["solver"] not in finest or across(r) > across(finest[r["solver"]]):
                finest[r["solver"]] = r
    if len(finest) < 2:
        return []
    best, other = sorted(finest.values(), key=lambda r: r["metrics"]["laplace_jump_error"])
    (name, how), (other_name, other_how) = CURVATURE[best["solver"]], CURVATURE[other["solver"]]
    err = {id(r): 100 * r["metrics"]["laplace_jump_error"] for r in (best, other)}
    return [f"{name} is the trusted grid reference for capillary flows: in the drop at rest "
            f"its Laplace pressure jump errs by {err[id(best)]:.2g}% at {across(best):.0f} "
            f"cells across R ({how}), against {err[id(other)]:.2g}% for {other_name} at "
            f"{across(other):.0f} cells ({other_how})."]
