"""Geometry shared by the cases: water blocks in tanks, with the walls a scheme needs.

Every helper takes the scheme and the run's own scheme options (``options``: those a run
sets over the case's, e.g. ``walls`` or ``wall_layers``), as a case's ``setup`` receives
them, so that a wall treatment chosen by option gets the wall particles it needs.
"""

from __future__ import annotations

import math

from sph import Domain
from sph.kernels import get_kernel
from sph.particles import Particles, block, wall_layers
from sph.schemes import SCHEMES
from sph.walls import WALLS


def wall_kind(scheme: str, options: dict | None = None) -> str:
    """The wall treatment a run of ``scheme`` with ``options`` uses."""
    return (options or {}).get("walls", SCHEMES.get(scheme).defaults["walls"])


def wall_particles(scheme: str, options: dict | None = None) -> bool:
    """Whether that wall treatment is made of wall particles (``wall_particles`` of the
    registered wall part), which the case must then lay on its faces."""
    return bool(getattr(WALLS.get(wall_kind(scheme, options)), "wall_particles", False))


def support_layers(scheme: str, options: dict | None = None, hdx: float | None = None) -> int:
    """Wall-particle layers that cover a full kernel support (Adami et al. 2012)."""
    defaults, options = SCHEMES.get(scheme).defaults, options or {}
    layers = int(options.get("wall_layers", defaults.get("wall_layers", 0)))
    if layers > 0:
        return layers
    h = hdx if hdx is not None else options.get("hdx", defaults["hdx"])
    return max(1, math.ceil(get_kernel(defaults["kernel"]).support * h - 1e-9))


def lattice_smoothing(scheme: str, hdx: float) -> dict:
    """The scheme option h/dx = ``hdx`` for a scheme whose kernel is Wendland C2 on a
    lattice; the others keep their own support. On a square lattice the discrete
    kernel-gradient moment -sum_j V_j F_ij (x_ij . e)^2 of Wendland C2 (2D) is 0.974 at
    h/dx = 1.3 but 0.997 at 1.5, so at 1.3 every gradient and the Morris Laplacian are
    2.6% weak at every dx."""
    return {"hdx": hdx} if SCHEMES.get(scheme).defaults.get("kernel") == "wendland_c2" else {}


def with_walls(fluid: Particles, scheme: str, options: dict | None, lo, hi, dx: float,
               rho0: float, faces) -> Particles:
    """``fluid`` plus wall particles on ``faces`` when the scheme's walls are made of them
    (dummy particles, boundary particles); reflecting walls are the domain faces
    themselves and need none."""
    if not wall_particles(scheme, options):
        return fluid
    walls = wall_layers(lo, hi, dx, support_layers(scheme, options), rho0, faces)
    return Particles.concat(fluid, walls)


def water_column(scheme: str, options: dict | None, dx: float, rho0: float, width: float,
                 height: float, length: float, tank_h: float):
    """A water column (width, height) against the left wall of an open tank (length,
    tank_h): its particles with the walls the scheme needs, and the domain."""
    lo, hi = (0.0, 0.0), (length, tank_h)
    water = block((0.0, 0.0), (width, height), dx, rho0)
    parts = with_walls(water, scheme, options, lo, hi, dx, rho0, [(0, -1), (0, 1), (1, -1)])
    return parts, Domain(lo=lo, hi=hi)
