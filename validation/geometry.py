"""Geometry shared by the cases: water blocks in tanks, with the walls a scheme needs."""

from __future__ import annotations

import math

from sph.particles import Particles, wall_layers
from sph.schemes import SCHEMES


def wall_kind(scheme: str) -> str:
    return SCHEMES.get(scheme).defaults["walls"]


def support_layers(scheme: str, hdx: float | None = None) -> int:
    """Dummy-wall layers that cover a full kernel support (Adami et al. 2012)."""
    defaults = SCHEMES.get(scheme).defaults
    from sph.kernels import get_kernel

    h = hdx if hdx is not None else defaults["hdx"]
    return max(1, math.ceil(get_kernel(defaults["kernel"]).support * h - 1e-9))


def with_walls(fluid: Particles, scheme: str, lo, hi, dx: float, rho0: float, faces) -> Particles:
    """``fluid`` plus dummy wall particles on ``faces`` when the scheme uses them; the
    Müller scheme's reflecting walls are the domain faces themselves and need none."""
    if wall_kind(scheme) != "adami":
        return fluid
    walls = wall_layers(lo, hi, dx, support_layers(scheme), rho0, faces)
    return Particles.concat(fluid, walls)
