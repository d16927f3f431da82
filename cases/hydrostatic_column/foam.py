"""interFoam set-up of the hydrostatic column: water of depth H under air at rest in a
closed-bottom tank open at the top, and the same metrics as the SPH run, taken from ``p``.

The gauge pressure is zero at the top of the box (``constant/hRef``), so the exact water
pressure adds the weight of the air column above the surface, rho_air g (1.5 H - H),
which is 5e-4 of rho0 g H.
"""

from __future__ import annotations

import math

import numpy as np

from cases.hydrostatic_column.analytic import hydrostatic_pressure
from validation import metrics as M
from validation.case import Gate
from validation.foam.read import cell_fields
from validation.foam.spec import AIR, FoamSpec, Phase

BAND_CELLS = 2  # cells below the surface left out, as the SPH band of one support

CELLS = (10, 20, 40)  # meshes of make validate, cells across H


def foam_spec(p, cells: int) -> FoamSpec:
    """``cells`` across the depth H."""
    h = p.H / cells
    lo, hi = (0.0, 0.0), (round(p.width / h) * h, 1.5 * p.H)
    n = (round(p.width / h), round(1.5 * cells))
    return FoamSpec(
        case="hydrostatic_column", lo=lo, hi=hi, cells=n,
        patches=dict(left="wall", right="wall", bottom="wall", top="atmosphere"),
        water=Phase(rho=p.rho0, nu=p.nu), air=AIR, sigma=0.0, g=(0.0, -p.g),
        t_end=p.t_end, write_interval=p.t_end / 40, max_dt=p.t_end / 200,
        init="setFields", templates=(("setFieldsDict.j2", "system/setFieldsDict"),),
        context=dict(depth=p.H),
    )


def foam_metrics(p, spec: FoamSpec, case_dir, series: dict) -> dict:
    f = cell_fields(case_dir)
    return grid_metrics(p, f.xy[:, 1], f["alpha.water"], f["p"], f["U"], f.area,
                        spec.hi[0] - spec.lo[0], spec.hi[1], spec.spacing)


GRID_METRICS = ("pressure_l2", "pressure_linf", "max_speed", "surface_drift")


def grid_metrics(p, y, alpha, pressure, velocity, area, width: float, top: float,
                 spacing: float) -> dict:
    """The SPH metrics from the cells of any grid solver: gauge pressure zero at the top of
    a box of height ``top``, so the exact water pressure adds the air column's weight,
    rho_air g (top - H); the cells within ``BAND_CELLS`` of the surface are left out."""
    water = alpha > 0.5
    below = water & (y < p.H - BAND_CELLS * spacing)
    exact = hydrostatic_pressure(y[below], p.rho0, p.g, p.H) + AIR.rho * p.g * (top - p.H)
    scale = p.rho0 * p.g * p.H
    depth = float(np.sum(alpha * area) / width)
    return {
        "pressure_l2": M.rel_l2(pressure[below], exact, scale),
        "pressure_linf": M.rel_linf(pressure[below], exact, scale),
        "max_speed": float(np.linalg.norm(velocity[water], axis=1).max() /
                           math.sqrt(p.g * p.H)),
        "surface_drift": (depth - p.H) / p.H,
    }


def foam_profiles(p, spec: FoamSpec, case_dir) -> dict:
    """Gauge pressure p / (rho0 g H) against y / H in the water at the last time, each cell
    row averaged (the air column's weight above the surface taken off, as in the metric)."""
    f = cell_fields(case_dir)
    water = f["alpha.water"] > 0.5
    gauge = f["p"][water] - AIR.rho * p.g * (spec.hi[1] - p.H)
    prof = M.binned_profile(f.xy[water, 1] / p.H, gauge / (p.rho0 * p.g * p.H), 0.0,
                            spec.hi[1] / p.H, spec.spacing / p.H)
    return {"pressure": {"t": f.t, **prof}}


def _sph_gates(*names) -> list:
    """The SPH gates on ``names``, for a grid solver."""
    from cases.hydrostatic_column import GATES as SPH_GATES

    return [g.for_grid_solver() for g in SPH_GATES if g.metric in names]


GATES = [
    Gate("pressure_l2", 1e-3,
         "interFoam's p_rgh form balances gravity and pressure exactly at rest, so "
         "1e-3 of rho0 g H leaves room only for the linear solvers' tolerances"),
    *_sph_gates("max_speed"),
]
