"""Spiky kernel of Desbrun & Gascuel (1996), as used for pressure by Müller et al. (2003).

W(r) = C (h - r)^3 for r < h, support radius h, with C = 15 / (pi h^6) in 3D (the paper's
constant) and C = 10 / (pi h^5) in 2D (from int_0^h C (h - r)^3 2 pi r dr = 1).
W' = -3 C (h - r)^2 stays finite and nonzero as r -> 0, so |grad W| -> 3 C h^2.
F = W'/r; lap W = 6 C (h - r) - 3 (d - 1) C (h - r)^2 / r.
"""

import math

from numba import njit

from sph.kernels import KERNELS, Kernel

_TINY = 1e-12


@njit(cache=True, inline="always")
def w(r, h, norm, dim):
    if r >= h:
        return 0.0
    d = h - r
    return norm * d * d * d


@njit(cache=True, inline="always")
def f(r, h, norm, dim):
    if r >= h or r < _TINY * h:
        return 0.0
    d = h - r
    return -3.0 * norm * d * d / r


@njit(cache=True, inline="always")
def lap(r, h, norm, dim):
    if r >= h or r < _TINY * h:
        return 0.0
    d = h - r
    return 6.0 * norm * d - 3.0 * (dim - 1) * norm * d * d / r


KERNELS.add("spiky")(
    Kernel(
        name="spiky",
        module=__name__,
        support=1.0,
        norm2d=lambda h: 10.0 / (math.pi * h**5),
        norm3d=lambda h: 15.0 / (math.pi * h**6),
        has_lap=True,
    )
)
