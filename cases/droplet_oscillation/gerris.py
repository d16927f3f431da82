"""Gerris set-up of the 2D drop oscillation: the SPH case's elliptic drop in a box of
side 5R, outer phase rho / 1000 with the same kinematic viscosity, uniform mesh of
2^level cells across the box (2^level / 5 across R). Surface tension is Gerris's
balanced-force CSF with height-function curvature (Popinet 2009).

The x semi-axis is that of the equivalent ellipse, 2 sqrt(<x^2> - <x>^2) weighted by the
volume fraction, from Gerris's own volume integrals (``OutputScalarSum`` of T, T x and
T x^2) forty times a period, as interFoam's from its cells. The circular drop at
rest gives the Laplace jump (the mean pressure inside r < R/2 minus outside r > 3R/2,
read from its VTK field) and the largest speed over its run (``OutputScalarStats``).
"""

from __future__ import annotations

import numpy as np

from cases.droplet_oscillation import PERIODS, STATIC_TIME, pressure_jump, static_metrics
from validation.gerris.read import read_vtk, scalar_sum, stats_max

from .foam import GATES as FOAM_GATES

LEVELS = (5, 6, 7)  # levels of make validate: 6.4, 12.8 and 25.6 cells across R
DENSITY_RATIO = 1000.0
BOX = 5.0  # side of the box, in R
WRITES = 40 * PERIODS  # forty a period
TEMPLATE = "droplet_oscillation.gfs.j2"


def cells_across(p, level: int) -> float:
    return 2**level / BOX


def gerris_files(p, level: int) -> list:
    """The oscillating drop, then the circular drop at rest for half as long."""
    common = dict(box=BOX * p.R, ratio=DENSITY_RATIO, sigma=p.sigma, rho=p.rho0,
                  rho_out=p.rho0 / DENSITY_RATIO, nu=p.nu)
    moving = dict(common, title="The 2D drop oscillation of the SPH case", static=False,
                  t_end=p.t_end, a=p.R * (1 + p.eps), b=p.R / (1 + p.eps),
                  dt_out=p.t_end / WRITES, vtk="end.vtk")
    still = dict(common, title="The circular drop at rest", static=True,
                 t_end=STATIC_TIME * p.t_end, a=p.R, b=p.R, dt_out=p.t_end / WRITES,
                 vtk="static.vtk")
    return [(TEMPLATE, "droplet_oscillation.gfs", moving),
            (TEMPLATE, "static_drop.gfs", still)]


def gerris_series(p, case_dir) -> dict:
    area, first, second = (scalar_sum(case_dir / n) for n in ("area", "first", "second"))
    a, x1, x2 = (np.asarray(s["y"]) for s in (area, first, second))
    semi = 2 * np.sqrt(np.maximum(x2 / a - (x1 / a) ** 2, 0.0))
    still = stats_max(case_dir / "speed")
    return {"semi_axis": {"t": area["t"], "y": semi.tolist()}, "area": area,
            "static_speed": still}


def gerris_metrics(p, series: dict, case_dir) -> dict:
    from cases.droplet_oscillation import score

    area = series["area"]["y"]
    out = score(p, series["semi_axis"]["t"], series["semi_axis"]["y"],
                (area[-1] - area[0]) / area[0], rho_out=p.rho0 / DENSITY_RATIO)
    field = read_vtk(case_dir / "static.vtk")
    r = np.hypot(field["xy"][:, 0], field["xy"][:, 1])
    jump = pressure_jump(field["P"], field["area"], r, p.R)
    return {**out, **static_metrics(p, jump, max(series["static_speed"]["y"]))}


GATES = FOAM_GATES  # the two-phase Lamb period, as for interFoam
