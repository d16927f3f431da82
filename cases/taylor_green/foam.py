"""interFoam set-up of the Taylor-Green vortex: one phase (alpha = 1 everywhere) in the
periodic square, all four sides ``cyclic``, the exact velocity written into 0/U cell by
cell by ``init_alpha.py``; the pressure is the solver's own from its first step.
interFoam is a two-phase solver run here with one phase, which reduces it to the
incompressible Navier-Stokes equations (PIMPLE, second-order in space). The largest
speed and the kinetic energy come from the cell fields written WRITES times over the
run, the field error from the last one; a grid has no particles, so no neighbour
spread.
"""

from __future__ import annotations

import numpy as np

from validation.case import Gate
from validation.foam.read import cell_fields, written_times
from validation.foam.spec import AIR, FoamSpec, Phase

CELLS = (16, 32, 64)  # meshes of make validate, cells across L
WRITES = 40  # field writes over the run, the probes' interval of the particle solvers


def foam_spec(p, cells: int) -> FoamSpec:
    """``cells`` across the side L."""
    return FoamSpec(
        case="taylor_green", lo=(0.0, 0.0), hi=(p.L, p.L), cells=(cells, cells),
        patches=dict(left="cyclic", right="cyclic", bottom="cyclic", top="cyclic"),
        water=Phase(rho=p.rho0, nu=p.nu), air=AIR, sigma=0.0, g=(0.0, 0.0),
        t_end=p.t_end, write_interval=p.t_end / WRITES, max_co=0.5,
        max_dt=p.t_end / WRITES, alpha0=1.0, momentum_predictor=True, init="script",
        templates=(("init_alpha.py.j2", "init_alpha.py"),),
        context=dict(speed=p.U, length=p.L),
    )


def foam_series(p, spec: FoamSpec, case_dir) -> dict:
    frames = [cell_fields(case_dir, t) for t in written_times(case_dir)]
    t = [f.t for f in frames]
    speed = [np.linalg.norm(f["U"][:, :2], axis=1) for f in frames]
    return {"max_speed": {"t": t, "y": [float(s.max()) for s in speed]},
            "kinetic_energy": {"t": t, "y": [float(0.5 * p.rho0 * np.sum(s**2 * f.area))
                                             for s, f in zip(speed, frames, strict=True)]}}


def foam_metrics(p, spec: FoamSpec, case_dir, series: dict) -> dict:
    from cases.taylor_green import grid_metrics

    f = cell_fields(case_dir)
    return grid_metrics(p, series, f.xy[:, :2], f["U"][:, :2], f.t)


GATES = [
    Gate("decay_error", 0.05,
         "the same 5% of the exact rate as SPH: second-order finite volumes resolve the "
         "vortex's single Fourier mode to O(h^2)"),
    Gate("ke_decay_error", 0.05, "the same 5% of the exact rate 2 b as SPH"),
    Gate("velocity_l1", 0.05, "the same 5% in L1 as SPH"),
]
