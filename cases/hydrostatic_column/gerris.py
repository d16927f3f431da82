"""Gerris set-up of the hydrostatic column: water of depth H under air at rest in a closed
tank of width 1 and height 1.5 H, built of 2 x 3 square boxes of side H/2 (the dam
break's tank, ``cases/dam_break/gerris``), each 2^level cells across.

Gerris's pressure is defined up to a constant in a closed box; it is referred to the mean
over the top cell row, so that the gauge pressure is zero at the top of the box, as
interFoam's. The metrics are interFoam's, from the cell centres at the end, read by an
``OutputLocation`` probe.
"""

from __future__ import annotations

import numpy as np

from validation.gerris.read import location
from validation.gerris.tank import Tank, tank_files

from .foam import GRID_METRICS, grid_metrics

LEVELS = (3, 4, 5)  # levels of make validate: 16, 32 and 64 cells across H
BOX = 0.5  # side of a box, in H
BOXES = (2, 3)


def cells_across(p, level: int) -> float:
    return 2**level / BOX


def gerris_files(p, level: int) -> list:
    side = BOX * p.H
    nx, ny = round(p.width / side), BOXES[1]
    h = side / 2**level
    centres = [(h * (i + 0.5), h * (j + 0.5)) for j in range(ny * 2**level)
               for i in range(nx * 2**level)]
    tank = Tank(side, (nx, ny), (nx * side, p.H), p.rho0, p.g, p.t_end)
    return tank_files("hydrostatic_column", "The hydrostatic column", level, tank,
                      "start = end", {"cells": centres})


def gerris_series(p, case_dir) -> dict:
    return {}


def gerris_metrics(p, series: dict, case_dir) -> dict:
    _, [f] = location(case_dir / "cells")
    side = BOX * p.H
    y = f["y"] + 0.5 * side
    top, h = BOXES[1] * side, float(y.min() * 2)
    pressure = f["P"] - f["P"][y > top - h].mean()
    velocity = np.column_stack([f["U"], f["V"]])
    return grid_metrics(p, y, f["T"], pressure, velocity, np.full(y.size, h * h),
                        round(p.width / side) * side, top, h)


def _gates():
    """The SPH gates on what the cells give (the uniform start is a particle solver's:
    a grid solver carries no pressure from its start)."""
    from cases.hydrostatic_column import GATES as SPH_GATES

    return [g.for_grid_solver() for g in SPH_GATES
            if g.engineering and g.metric in GRID_METRICS]


GATES = _gates()
