"""Wendland C2 kernel (Wendland 1995; Dehnen & Aly 2012), support 2h, q = r / h.

W = s (1 - q/2)^4 (2 q + 1), with s = 7 / (4 pi h^2) in 2D and 21 / (16 pi h^3) in 3D.
W' = -5 s q (1 - q/2)^3 / h, so F = W'/r = -5 s (1 - q/2)^3 / h^2, and
W'' = s (1 - q/2)^2 (10 q - 5) / h^2.
"""

import math

from numba import njit

from sph.kernels import KERNELS, Kernel


@njit(cache=True, inline="always")
def w(r, h, norm, dim):
    q = r / h
    u = max(1.0 - 0.5 * q, 0.0)  # 0 beyond the support: no branch in the pair loop
    u2 = u * u
    return norm * u2 * u2 * (2.0 * q + 1.0)


@njit(cache=True, inline="always")
def f(r, h, norm, dim):
    q = r / h
    u = max(1.0 - 0.5 * q, 0.0)  # 0 beyond the support: no branch in the pair loop
    return -5.0 * norm * u * u * u / (h * h)


@njit(cache=True, inline="always")
def lap(r, h, norm, dim):
    q = r / h
    u = max(1.0 - 0.5 * q, 0.0)  # 0 beyond the support: no branch in the pair loop
    return norm / (h * h) * u * u * ((10.0 * q - 5.0) - 5.0 * (dim - 1) * u)


KERNELS.add("wendland_c2")(
    Kernel(
        name="wendland_c2",
        module=__name__,
        support=2.0,
        norm2d=lambda h: 7.0 / (4.0 * math.pi * h**2),
        norm3d=lambda h: 21.0 / (16.0 * math.pi * h**3),
        has_lap=True,
    )
)
