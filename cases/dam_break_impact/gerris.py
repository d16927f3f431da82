"""Gerris set-up of the Lobovsky et al. (2014) dam break: the SPH case's column (0.6 m x
H) in a closed tank 1.61 m long, built of 5 x 2 square boxes of side 0.322 m (0.644 m
high, above any run-up before t* = 5.6), each 2^level cells across; water under air,
no-slip walls, as interFoam's (with free-slip walls the mean load after the run-up was
0.92 rho g H at 7.5 cells across H, as free-slip SPH's 0.93).

The pressure at P1 is read, as interFoam's, in the wall cell at the sensor's height, by
an ``OutputLocation`` probe every 0.005 sqrt(H / g), the event times Gerris's step lands
on (interFoam's step is capped at the same interval). Sampled at every step instead, with
its own CFL-limited step or with that cap as a ``dtmax``, Gerris's level 5 changes: a
pressure pulse of 2.3 rho g H reaches P1 at t* = 2.1, 13% before the surge (the mechanism
is not established); with the landing step its surge arrives on time. A closed box fixes its
pressure only up to a constant, so the gauge is referred to a second point in the air at
the top of the tank. The metrics and gates are those of SPH.
"""

from __future__ import annotations

import math

from validation.gerris.read import location
from validation.gerris.tank import Tank, tank_files

from .foam import GATES as FOAM_GATES

LEVELS = (3, 4, 5)  # levels of make validate: 7.5, 15 and 30 cells across H
BOXES = (5, 2)


def side(p) -> float:
    return p.tank_length / BOXES[0]


def cells_across(p, level: int) -> float:
    return 2**level * p.H / side(p)


def gerris_files(p, level: int) -> list:
    s = side(p)
    h = s / 2**level
    sensor = (p.tank_length - 0.5 * h, max(p.sensor_z, 0.5 * h))
    air = (0.5 * p.tank_length, BOXES[1] * s - 0.5 * h)
    tank = Tank(s, BOXES, (p.width, p.H), p.rho0, p.g, p.t_end)
    return tank_files("dam_break_impact", "The Lobovsky et al. (2014) dam break", level, tank,
                      f"step = {0.005 * math.sqrt(p.H / p.g)}", {"sensor": [sensor, air]})


def gerris_series(p, case_dir) -> dict:
    times, tables = location(case_dir / "sensor")
    gauge = [float(tab["P"][0] - tab["P"][1]) for tab in tables]
    return {"p1": {"t": times, "y": gauge}}


def gerris_metrics(p, series: dict, case_dir) -> dict:
    from cases.dam_break_impact import score_series

    return score_series(p, series)


GATES = FOAM_GATES
