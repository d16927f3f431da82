"""The SPHERIC Test 2 scene (Kleefsman et al. 2005): the tank, the water behind its door,
the box on the floor, and where the experiment's instruments sit, with their probes as
every particle solver reads them.

Coordinates as in the test-case description: x from the downstream wall (the end away
from the water), y across the tank, z up from the floor. All lengths in metres, from the
header of ``spheric_test2_kleefsman_2005.csv``.
"""

from __future__ import annotations

from functools import partial

import numpy as np

from sph.particles import WALL, Particles
from validation.probes import Series
from validation.probes3d import column_height, face_pressure

TANK = (3.22, 1.0, 1.0)  # length, width, height of the experiment's tank (open roof)
WATER = ((1.992, 0.0, 0.0), (3.22, 1.0, 0.55))  # the reservoir's water at t = 0
BOX = ((0.6635, 0.295, 0.0), (0.8245, 0.698, 0.161))  # the obstacle on the floor
GAUGES = {"H1": 0.496, "H2": 0.992, "H3": 1.488, "H4": 2.638}  # x of each, at y = 0.5
GAUGE_Y = 0.5
# The experiment's series labelled H1 and H3, read at the description's positions,
# contradict the flow: the column labelled H3 (x = 1.488 m, 0.5 m from the door) stays
# dry until 0.9 s, after the surge has hit the box at 0.4 s, while the one labelled H1
# (x = 0.496 m, in the box's lee) is wet from 0.2 s. interFoam and both SPH schemes of
# this suite put the surge at x = 1.488 m by 0.35 s and water in the box's lee only
# from about 1 s: the two columns are read here as each other's gauge.
COLUMNS = {"H1": "H3_m", "H2": "H2_m", "H3": "H1_m", "H4": "H4_m"}
SENSOR_Y = 0.295 + 0.176  # every pressure sensor is 0.176 m from the box's side y = 0.295
SENSOR_OFFSETS = (0.021, 0.061, 0.101, 0.141)  # P1-P4 up the front face, P5-P8 along the top


def _centres(lo: float, hi: float, dx: float) -> np.ndarray:
    """The cell centres of round((hi - lo) / dx) equal cells over [lo, hi]."""
    n = max(int(np.rint((hi - lo) / dx)), 1)
    return lo + (hi - lo) / n * (np.arange(n) + 0.5)


def _grid(axes) -> np.ndarray:
    return np.stack([g.ravel() for g in np.meshgrid(*axes, indexing="ij")], axis=1)


def filled(lo, hi, dx: float, rho0: float, kind: int = 0) -> Particles:
    """Particles filling the box [lo, hi] exactly: round((hi - lo) / dx) cells along
    each axis, each spacing stretched to fit (by under half a spacing over the box), a
    particle at each cell's centre with the cell's mass rho0 V_cell. A lattice of one
    spacing would overshoot the 1.228 m reservoir or the 0.161 m box by up to dx / 2."""
    axes = [_centres(a, b, dx) for a, b in zip(lo, hi, strict=True)]
    volume = float(np.prod([(b - a) / len(c) for a, b, c in zip(lo, hi, axes, strict=True)]))
    return Particles(x=_grid(axes), v=0.0, mass=rho0 * volume, rho=rho0, kind=kind)


def tank_walls(lo, hi, dx: float, layers: int, rho0: float, faces) -> Particles:
    """Dummy wall particles in ``layers`` rows outside each of ``faces`` ((axis, side)
    pairs) of the box [lo, hi], each row (k + 1/2) dx beyond its face, over the same
    cells along the faces as :func:`filled` lays the water on, and on over the corners.
    The tank's 3.22 m is no whole number of spacings: rows counted from the low face, as
    a single lattice would lay them, would stand up to dx / 2 inside the far face."""
    axes = []
    for d, (a, b) in enumerate(zip(lo, hi, strict=True)):
        below = a - dx * (np.arange(layers)[::-1] + 0.5) if (d, -1) in faces else []
        above = b + dx * (np.arange(layers) + 0.5) if (d, 1) in faces else []
        axes.append(np.concatenate([below, _centres(a, b, dx), above]))
    x = _grid(axes)
    inside = np.all((x > np.asarray(lo)) & (x < np.asarray(hi)), axis=1)
    return Particles(x=x[~inside], v=0.0, mass=rho0 * dx ** len(lo), rho=rho0, kind=WALL)


def box_particles(dx: float, rho0: float) -> Particles:
    """The box as wall particles filling it, its faces half a spacing beyond the outer
    rows, as a dummy-particle wall's faces are."""
    return filled(*BOX, dx, rho0, WALL)


def sensors() -> dict:
    """{name: (centre, axis of the face's normal)}: P1-P4 on the box's face towards the
    water (x = 0.8245), P5-P8 on its top (z = 0.161), 0.021 to 0.141 m from the edge
    between them."""
    face, top = BOX[1][0], BOX[1][2]
    out = {f"P{k + 1}": ((face, SENSOR_Y, z), 0) for k, z in enumerate(SENSOR_OFFSETS)}
    out.update({f"P{k + 5}": ((face - s, SENSOR_Y, top), 2)
                for k, s in enumerate(SENSOR_OFFSETS)})
    return out


def probes(dx: float, top: float, sensor_d: float, sample_dt: float) -> list:
    """The series of every instrument: H1-H4 as the wet length of a vertical line from
    the floor to ``top`` (:func:`validation.probes3d.column_height`), P1-P8 as the mean
    pressure over a sensor face of diameter ``sensor_d``, each point's pressure the
    Shepard average within 2 dx (:func:`validation.probes3d.face_pressure`); all sampled
    every ``sample_dt``."""
    out = [Series(name, partial(column_height, at=(x, GAUGE_Y), dx=dx, top=top), sample_dt)
           for name, x in GAUGES.items()]
    out += [Series(name, partial(face_pressure, centre=c, axis=a, diameter=sensor_d,
                                 radius=2 * dx), sample_dt)
            for name, (c, a) in sensors().items()]
    return out
