"""interFoam set-up of the 2D drop oscillation: the SPH case's elliptic drop inside a
closed box of side 5R filled with a light outer phase, rho_out = rho / 1000 and the same
kinematic viscosity. The reference is the two-phase form of the Lamb frequency,
omega^2 = 6 sigma / ((rho + rho_out) R^3), which is 0.05% lower than the vacuum form.

The x semi-axis is that of the equivalent ellipse, 2 sqrt(<(x - x_mean)^2>) weighted by
alpha over the cells of each written time, as in the SPH run. (The alpha = 0.5 crossing
along the x axis gives the same period but is noisy with interface wiggles.) The initial alpha
is written by ``init_alpha.py`` from the cell centres. The time step is held below the
capillary limit of Brackbill et al. (1992).

The companion run ``static`` is the circular drop at rest (eps = 0) in the same box for
``STATIC_TIME`` of t_end: its Laplace jump is the mean ``p`` inside r < R/2 minus outside
r > 3R/2 at the last written time, and its spurious speed the largest |U| over the
written times, as for SPH and Gerris.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from validation.case import Gate
from validation.foam.read import cell_fields, written_times
from validation.foam.spec import FoamSpec, Phase, capillary_dt

# meshes of make validate, cells across R: four periods at 40 cells would take about two
# hours on a 2-core machine (a two-period run took 55 minutes)
CELLS = (5, 10, 20)
DENSITY_RATIO = 1000.0
BOX = 2.5  # half-width of the box, in R
SUBSAMPLE = 8
WRITES = 80  # field writes over the run: 40 a period, for the fit


def foam_spec(p, cells: int) -> FoamSpec:
    """``cells`` across the radius R."""
    h = p.R / cells
    half = round(BOX * cells) * h
    outer = Phase(rho=p.rho0 / DENSITY_RATIO, nu=p.nu)
    return FoamSpec(
        case="droplet_oscillation", lo=(-half, -half), hi=(half, half),
        cells=(2 * round(BOX * cells),) * 2,
        patches=dict(left="wall", right="wall", bottom="wall", top="wall"),
        water=Phase(rho=p.rho0, nu=p.nu), air=outer, sigma=p.sigma, g=(0.0, 0.0),
        t_end=p.t_end, write_interval=p.t_end / WRITES, max_co=0.25,
        max_dt=0.5 * capillary_dt(p.rho0 + outer.rho, p.sigma, h), init="script",
        templates=(("init_alpha.py.j2", "init_alpha.py"),),
        context=dict(a=p.R * (1 + p.eps), b=p.R / (1 + p.eps), sub=SUBSAMPLE),
    )


def semi_axis(f) -> float:
    """2 sqrt(<(x - x_mean)^2>) over the cells, weighted by alpha times cell area."""
    w, x = f["alpha.water"] * f.area, f.xy[:, 0]
    mean = np.sum(w * x) / np.sum(w)
    return float(2 * np.sqrt(np.sum(w * (x - mean) ** 2) / np.sum(w)))


def foam_series(p, spec: FoamSpec, case_dir) -> dict:
    frames = [cell_fields(case_dir, t) for t in written_times(case_dir)]
    t = [f.t for f in frames]
    return {"semi_axis": {"t": t, "y": [semi_axis(f) for f in frames]},
            "area": {"t": t, "y": [float(np.sum(f["alpha.water"] * f.area)) for f in frames]}}


def foam_metrics(p, spec: FoamSpec, case_dir, series: dict) -> dict:
    from cases.droplet_oscillation import score

    area = series["area"]["y"]
    return score(p, series["semi_axis"]["t"], series["semi_axis"]["y"],
                 (area[-1] - area[0]) / area[0], rho_out=spec.air.rho)


COMPANION_METRICS = {"static": ("laplace_jump_error", "spurious_speed")}


def foam_companions(p, cells: int) -> dict:
    """The circular drop at rest, run beside the oscillating one."""
    from cases.droplet_oscillation import STATIC_TIME

    return {"static": foam_spec(replace(p, eps=0.0, t_end=STATIC_TIME * p.t_end), cells)}


def foam_companion_metrics(p, name: str, spec: FoamSpec, case_dir) -> dict:
    from cases.droplet_oscillation import pressure_jump, static_metrics

    frames = [cell_fields(case_dir, t) for t in written_times(case_dir)[1:]]
    last = frames[-1]
    jump = pressure_jump(last["p"], last.area, np.hypot(*last.xy.T), p.R)
    fastest = max(float(np.linalg.norm(f["U"], axis=1).max()) for f in frames)
    return static_metrics(p, jump, fastest)


def _decay_gate() -> Gate:
    from cases.droplet_oscillation import GATES as SPH_GATES

    [gate] = [g for g in SPH_GATES if g.metric == "decay_error"]
    return gate.for_grid_solver(", the light outer phase's own damping (a thousandth of "
                                "the drop's density and viscosity) left out of the "
                                "reference")


GATES = [
    Gate("period_error", 0.05,
         "the same 5% limit as SPH, against the two-phase period of Lamb (1932): the "
         "O(eps^2) nonlinear shift is under 1%"),
    _decay_gate(),
]
