"""The Taylor-Green vortex's page: the largest speed and the kinetic energy of every
method against the exact decay, and what the finest runs find."""

from __future__ import annotations

import math

import numpy as np

from validation.report import plots as P
from validation.report.analysis import finest_finished, number
from validation.verdict import across

from .analytic import kinetic_energy, max_speed


def plots(runs: list, folder) -> list:
    from cases.taylor_green import Params

    p = Params()
    t = np.linspace(0.0, p.t_end, 41)
    exact = "exact decay (Taylor & Green 1937)"
    return [P.series_plot(runs, "max_speed", (t, max_speed(t, p.U, p.nu, p.L) / p.U, exact),
                          "t U / L", "largest speed / U", folder / "taylor_green_speed.png",
                          p.U / p.L, 1 / p.U),
            P.series_plot(runs, "kinetic_energy",
                          (t, kinetic_energy(t, p.U, p.nu, p.L, p.rho0) /
                           kinetic_energy(0.0, p.U, p.nu, p.L, p.rho0), exact),
                          "t U / L", "kinetic energy / its start", folder /
                          "taylor_green_energy.png", p.U / p.L,
                          1 / kinetic_energy(0.0, p.U, p.nu, p.L, p.rho0))]


def findings(runs: list) -> list:
    """The decay-rate error and the disorder of each method's finest finished run."""
    finest = finest_finished(runs, "decay_error")
    out = []
    for (solver, scheme), r in sorted(finest.items()):
        m = r["metrics"]
        spread = number(m.get("neighbour_spread"))
        tail = f"; the nearest-neighbour distance spreads by {spread:.2g} dx" \
            if math.isfinite(spread) else ""
        out.append(f"{solver} {scheme} at {across(r):.0f} across L: the "
                   f"largest speed decays at {m['decay_ratio']:.3g} times the exact rate, "
                   f"the kinetic energy at {m['ke_decay_ratio']:.3g} times{tail}.")
    return out
