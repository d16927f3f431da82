"""Gerris set-up of the Martin & Moyce dam break: the SPH case's tank (6a x 4a) built of
3 x 2 square boxes of side 2a, each 2^level cells across (2^level / 2 across a), water
under air with the interFoam set-up's densities and viscosities, no surface tension.
Every wall is free-slip, as for every solver of the case (see its description); the top
is closed (the air above the surge barely moves before T = 3.3). With no-slip walls
(U = V = 0 on the tank's faces) Gerris's front was the one that ran faster as its mesh
was refined (dZ/dT 1.19 and 1.46 at levels 4 and 5, against 1.29 and 1.33 free-slip).

The front is that of every solver (:func:`cases.dam_break.band_front`), from T sampled
along the floor band at each of its heights, and the residual height the T = 0.5
crossing up the back wall's first column, read from Gerris's own ``OutputLocation``
probes at the SPH probe interval, as interFoam's from its sampled lines. The metrics and
gates are those of SPH and interFoam; ``front_vs_reference`` compares this front with
interFoam's finest mesh, so it is the cross-check of the grid reference.
"""

from __future__ import annotations

import math

import numpy as np

from validation.foam.read import last_crossing
from validation.gerris.read import location
from validation.gerris.tank import Tank, tank_files

LEVELS = (4, 5, 6)  # levels of make validate: 8, 16 and 32 cells across a
BOX = 2.0  # side of a box, in a
BOXES = (3, 2)  # boxes along x and y


def cells_across(p, level: int) -> float:
    return 2**level / BOX


def gerris_files(p, level: int) -> list:
    side = BOX * p.a
    h = side / 2**level
    nx, ny = BOXES
    from cases.dam_break import band_heights

    floor = [(h * (i + 0.5), y) for y in band_heights(p) for i in range(nx * 2**level)]
    back = [(0.5 * h, h * (j + 0.5)) for j in range(ny * 2**level)]
    tank = Tank(side, BOXES, (p.a, 2 * p.a), p.rho0, p.g, p.t_end, slip=True)
    return tank_files("dam_break", "The Martin & Moyce column", level, tank,
                      f"step = {0.02 * math.sqrt(p.a / p.g)}", {"floor": floor, "back": back})


def crossings(path, along: str, offset: float) -> dict:
    """{"t", "y"}: the last T = 0.5 crossing along an ``OutputLocation`` line of points,
    in tank coordinates (``offset`` added to Gerris's ``along`` coordinate)."""
    times, tables = location(path)
    return {"t": times, "y": [last_crossing(np.asarray(tab[along]) + offset, tab["T"])
                              for tab in tables]}


def band_fronts(path, offset: float) -> dict:
    """{"t", "y"}: :func:`cases.dam_break.band_front` of the floor band's points, written
    height after height along x (tank coordinates: ``offset`` added to Gerris's x)."""
    from cases.dam_break import FRONT_ROWS, band_front

    times, tables = location(path)
    fronts = []
    for tab in tables:
        x = np.asarray(tab["x"]).reshape(FRONT_ROWS, -1)[0] + offset
        fronts.append(band_front(x, np.asarray(tab["T"]).reshape(FRONT_ROWS, -1).mean(axis=0)))
    return {"t": times, "y": fronts}


def gerris_series(p, case_dir) -> dict:
    half = 0.5 * BOX * p.a
    return {"front": band_fronts(case_dir / "floor", half),
            "height": crossings(case_dir / "back", "y", half)}


def gerris_metrics(p, series: dict, case_dir) -> dict:
    from cases.dam_break import score_series

    return score_series(p, series)


def _same_as_sph(metric: str, note: str = ""):
    from cases.dam_break import GATES

    gate = next(g for g in GATES if g.metric == metric and g.engineering)
    return gate.for_grid_solver(note)


GATES = [_same_as_sph("front_speed_error"), _same_as_sph("height_mean_error"),
         _same_as_sph("front_vs_reference", ", against interFoam's front (the "
                      "cross-check of the two grid solvers)")]
