"""Gerris set-up of the Martin & Moyce dam break: the SPH case's tank (6a x 4a) built of
3 x 2 square boxes of side 2a, each 2^level cells across (2^level / 2 across a), water
under air with the interFoam set-up's densities and viscosities, no surface tension.
Every wall is no-slip (U = V = 0 on the tank's outer faces), as interFoam's: the two grid
solvers then solve the same problem; the top is closed (the air above the surge barely
moves before T = 3.3).

The front is the T = 0.5 crossing along the floor's first cell row and the residual
height the crossing up the back wall's first column, read from Gerris's own
``OutputLocation`` probes at the SPH probe interval, as interFoam's from its sampled
lines. The metrics and gates are those of SPH and interFoam; ``front_vs_reference``
compares this front with interFoam's finest mesh, so it is the cross-check of the
grid reference.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from validation.foam.read import last_crossing
from validation.foam.spec import AIR
from validation.gerris.read import location, points

from .foam import NU_WATER

LEVELS = (4, 5, 6)  # levels of make validate: 8, 16 and 32 cells across a
BOX = 2.0  # side of a box, in a
BOXES = (3, 2)  # boxes along x and y


@dataclass(frozen=True)
class Tank:
    """A closed tank of ``boxes`` (along x, y) square Gerris boxes of ``side``, with a
    water column (width, height) against its left wall."""

    side: float
    boxes: tuple
    column: tuple
    rho: float
    g: float
    t_end: float


def tank_files(name: str, title: str, level: int, tank: Tank, probe_event: str,
               probes: dict) -> list:
    """The tank's ``.gfs`` file and the point lists of its ``OutputLocation`` probes
    ({name: [(x, y)]} in tank coordinates, origin at the tank's lower-left corner), written
    at ``probe_event`` (Gerris's event syntax: "step = 0.01", "start = end")."""
    folder = Path(__file__).with_name("gerris")
    nx, ny = tank.boxes
    ids = [[1 + i + nx * j for i in range(nx)] for j in range(ny)]
    edges = [(ids[j][i], ids[j][i + 1], "right") for j in range(ny) for i in range(nx - 1)]
    edges += [(ids[j][i], ids[j + 1][i], "top") for j in range(ny - 1) for i in range(nx)]
    outer = [[side for side, edge in (("left", i == 0), ("right", i == nx - 1),
                                      ("bottom", j == 0), ("top", j == ny - 1)) if edge]
             for j in range(ny) for i in range(nx)]
    half = 0.5 * tank.side
    context = dict(title=title, length=nx * tank.side, height=ny * tank.side, nx=nx, ny=ny,
                   side=tank.side, half=half, rho=tank.rho, rho_air=AIR.rho,
                   mu=tank.rho * NU_WATER, mu_air=AIR.rho * AIR.nu, g=tank.g,
                   column=tank.column, t_end=tank.t_end, probe_event=probe_event,
                   probes=list(probes), edges=edges, outer=outer)
    files = [(str(folder / "tank.gfs.j2"), f"{name}.gfs", context)]
    for probe, xy in probes.items():
        shifted = [(x - half, y - half) for x, y in xy]
        files.append(points(f"{probe}.points", shifted))
    return files


def cells_across(p, level: int) -> float:
    return 2**level / BOX


def gerris_files(p, level: int) -> list:
    side = BOX * p.a
    h = side / 2**level
    nx, ny = BOXES
    floor = [(h * (i + 0.5), 0.5 * h) for i in range(nx * 2**level)]
    back = [(0.5 * h, h * (j + 0.5)) for j in range(ny * 2**level)]
    tank = Tank(side, BOXES, (p.a, 2 * p.a), p.rho0, p.g, p.t_end)
    return tank_files("dam_break", "The Martin & Moyce column", level, tank,
                      f"step = {0.02 * math.sqrt(p.a / p.g)}", {"floor": floor, "back": back})


def crossings(path, along: str, offset: float) -> dict:
    """{"t", "y"}: the last T = 0.5 crossing along an ``OutputLocation`` line of points,
    in tank coordinates (``offset`` added to Gerris's ``along`` coordinate)."""
    times, tables = location(path)
    return {"t": times, "y": [last_crossing(np.asarray(tab[along]) + offset, tab["T"])
                              for tab in tables]}


def gerris_series(p, case_dir) -> dict:
    half = 0.5 * BOX * p.a
    return {"front": crossings(case_dir / "floor", "x", half),
            "height": crossings(case_dir / "back", "y", half)}


def gerris_metrics(p, series: dict, case_dir) -> dict:
    from cases.dam_break import score_series

    return score_series(p, series)


def _same_as_sph(metric: str, note: str = ""):
    from cases.dam_break import GATES

    gate = next(g for g in GATES if g.metric == metric and "wcsph" in g.schemes)
    return gate.for_grid_solver(note)


GATES = [_same_as_sph("front_speed_error"), _same_as_sph("height_mean_error"),
         _same_as_sph("front_vs_reference", ", against interFoam's front (the "
                      "cross-check of the two grid solvers)")]
