"""Poly6 kernel of Müller, Charypar & Gross (2003), support radius h.

W(r) = C (h^2 - r^2)^3 for r < h, with C = 315 / (64 pi h^9) in 3D (the paper's constant)
and C = 4 / (pi h^8) in 2D (from  int_0^h C (h^2 - r^2)^3 2 pi r dr = 1).
F = W'/r = -6 C (h^2 - r^2)^2;  lap W = C (h^2 - r^2) ((24 + 6 d) r^2 - 6 d h^2).
"""

import math

from numba import njit

from sph.kernels import KERNELS, Kernel


@njit(cache=True, inline="always")
def w(r, h, norm, dim):
    d = max(h * h - r * r, 0.0)  # 0 beyond the support: no branch in the pair loop
    return norm * d * d * d


@njit(cache=True, inline="always")
def f(r, h, norm, dim):
    d = max(h * h - r * r, 0.0)  # 0 beyond the support: no branch in the pair loop
    return -6.0 * norm * d * d


@njit(cache=True, inline="always")
def lap(r, h, norm, dim):
    d = max(h * h - r * r, 0.0)  # 0 beyond the support: no branch in the pair loop
    return norm * d * ((24.0 + 6.0 * dim) * r * r - 6.0 * dim * h * h)


KERNELS.add("poly6")(
    Kernel(
        name="poly6",
        module=__name__,
        support=1.0,
        norm2d=lambda h: 4.0 / (math.pi * h**8),
        norm3d=lambda h: 315.0 / (64.0 * math.pi * h**9),
        has_lap=True,
    )
)
