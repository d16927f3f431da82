"""Geometry shared by the cases: water blocks in tanks, with the walls a scheme needs."""

from __future__ import annotations

import contextlib
import contextvars
import math

from sph.particles import Particles, wall_layers
from sph.schemes import SCHEMES

PARTICLE_WALLS = ("adami", "akinci")  # wall treatments made of wall particles
_CHOSEN = contextvars.ContextVar("scheme_options", default=None)


@contextlib.contextmanager
def chosen_options(options: dict):
    """Let the set-up that a case builds inside this block see the run's own scheme
    options (``walls``, ``hdx``), so that a wall treatment chosen by option gets the wall
    particles it needs."""
    token = _CHOSEN.set(dict(options or {}))
    try:
        yield
    finally:
        _CHOSEN.reset(token)


def _chosen() -> dict:
    return _CHOSEN.get() or {}


def wall_kind(scheme: str) -> str:
    return _chosen().get("walls", SCHEMES.get(scheme).defaults["walls"])


def support_layers(scheme: str, hdx: float | None = None) -> int:
    """Wall-particle layers that cover a full kernel support (Adami et al. 2012)."""
    defaults = SCHEMES.get(scheme).defaults
    from sph.kernels import get_kernel

    layers = int(_chosen().get("wall_layers", defaults.get("wall_layers", 0)))
    if layers > 0:
        return layers

    h = hdx if hdx is not None else _chosen().get("hdx", defaults["hdx"])
    return max(1, math.ceil(get_kernel(defaults["kernel"]).support * h - 1e-9))


def lattice_smoothing(scheme: str, hdx: float) -> dict:
    """The scheme option h/dx = ``hdx`` for wcsph on a lattice; the Müller scheme keeps its
    own support. On a square lattice the discrete kernel-gradient moment
    -sum_j V_j F_ij (x_ij . e)^2 of Wendland C2 (2D) is 0.974 at h/dx = 1.3 but 0.997 at
    1.5, so at 1.3 every gradient and the Morris Laplacian are 2.6% weak at every dx."""
    return {"hdx": hdx} if scheme == "wcsph" else {}


def with_walls(fluid: Particles, scheme: str, lo, hi, dx: float, rho0: float, faces) -> Particles:
    """``fluid`` plus wall particles on ``faces`` when the scheme's walls are made of them
    (dummy particles, boundary particles); reflecting walls are the domain faces
    themselves and need none."""
    if wall_kind(scheme) not in PARTICLE_WALLS:
        return fluid
    walls = wall_layers(lo, hi, dx, support_layers(scheme), rho0, faces)
    return Particles.concat(fluid, walls)
