"""Cubic B-spline kernel (Monaghan & Lattanzio 1985), support 2h, q = r / h.

W = s [1 - 1.5 q^2 + 0.75 q^3] for q < 1, s 0.25 (2 - q)^3 for 1 <= q < 2,
with s = 10 / (7 pi h^2) in 2D and s = 1 / (pi h^3) in 3D.
"""

import math

from numba import njit

from sph.kernels import KERNELS, Kernel


@njit(cache=True, inline="always")
def w(r, h, norm, dim):
    q = r / h
    if q >= 2.0:
        return 0.0
    if q < 1.0:
        return norm * (1.0 - 1.5 * q * q + 0.75 * q * q * q)
    t = 2.0 - q
    return norm * 0.25 * t * t * t


@njit(cache=True, inline="always")
def dwdr(r, h, norm):
    q = r / h
    if q >= 2.0:
        return 0.0
    if q < 1.0:
        return norm / h * (-3.0 * q + 2.25 * q * q)
    t = 2.0 - q
    return -0.75 * norm / h * t * t


@njit(cache=True, inline="always")
def f(r, h, norm, dim):
    q = r / h
    if q >= 2.0:
        return 0.0
    if q < 1.0:
        return norm / (h * h) * (-3.0 + 2.25 * q)
    return dwdr(r, h, norm) / r


@njit(cache=True, inline="always")
def lap(r, h, norm, dim):
    q = r / h
    if q >= 2.0:
        return 0.0
    if q < 1.0:
        d2 = norm / (h * h) * (-3.0 + 4.5 * q)
    else:
        d2 = norm / (h * h) * 1.5 * (2.0 - q)
    return d2 + (dim - 1) * f(r, h, norm, dim)


KERNELS.add("cubic_spline")(
    Kernel(
        name="cubic_spline",
        module=__name__,
        support=2.0,
        norm2d=lambda h: 10.0 / (7.0 * math.pi * h**2),
        norm3d=lambda h: 1.0 / (math.pi * h**3),
        has_lap=True,
    )
)
