"""Gerris set-up of the Taylor-Green vortex: one box of side L, periodic along both axes
(the box is its own right-hand and top neighbour), one phase, the exact velocity at
t = 0 by ``Init``; Gerris's projection gives the pressure. The largest speed
(``OutputScalarStats`` of the velocity's norm) and the kinetic energy (``OutputScalarSum``
of |v|^2 / 2, at unit density) WRITES times over the run, the field error from the VTK
field at the end; a grid has no particles, so no neighbour spread.
"""

from __future__ import annotations

import numpy as np

from validation.gerris.read import read_vtk, scalar_sum, stats_max

from .foam import GATES as FOAM_GATES
from .foam import WRITES

LEVELS = (4, 5, 6)  # levels of make validate: 16, 32 and 64 cells across L
TEMPLATE = "taylor_green.gfs.j2"


def cells_across(p, level: int) -> float:
    return 2**level


def gerris_files(p, level: int) -> list:
    return [(TEMPLATE, "taylor_green.gfs",
             dict(title="The decaying Taylor-Green vortex", length=p.L, speed=p.U,
                  nu=p.nu, t_end=p.t_end, dt_out=p.t_end / WRITES))]


def gerris_series(p, case_dir) -> dict:
    energy = scalar_sum(case_dir / "energy")
    return {"max_speed": stats_max(case_dir / "speed"),
            "kinetic_energy": {"t": energy["t"], "y": [p.rho0 * e for e in energy["y"]]}}


def gerris_metrics(p, series: dict, case_dir) -> dict:
    from cases.taylor_green import grid_metrics

    field = read_vtk(case_dir / "end.vtk")
    xy = field["xy"] + 0.5 * p.L  # Gerris's box is centred on the origin
    return grid_metrics(p, series, xy, np.stack([field["U"], field["V"]], axis=1), p.t_end)


GATES = FOAM_GATES  # the exact rates and field, as for interFoam
