"""Wendland C4 kernel (Wendland 1995; Dehnen & Aly 2012), support 2h, q = r / h.

W = s (1 - q/2)^6 (35 q^2 / 12 + 3 q + 1), s = 9 / (4 pi h^2) in 2D, 495 / (256 pi h^3) in 3D.
W' = -(14/3) s q (1 + 5 q / 2) (1 - q/2)^5 / h, and
W'' = -(14/3) s (1 - q/2)^4 (1 + 2 q - 35 q^2 / 4) / h^2.
"""

import math

from numba import njit

from sph.kernels import KERNELS, Kernel


@njit(cache=True, inline="always")
def w(r, h, norm, dim):
    q = r / h
    u = max(1.0 - 0.5 * q, 0.0)  # 0 beyond the support: no branch in the pair loop
    u3 = u * u * u
    return norm * u3 * u3 * (35.0 / 12.0 * q * q + 3.0 * q + 1.0)


@njit(cache=True, inline="always")
def f(r, h, norm, dim):
    q = r / h
    u = max(1.0 - 0.5 * q, 0.0)  # 0 beyond the support: no branch in the pair loop
    u2 = u * u
    return -14.0 / 3.0 * norm * (1.0 + 2.5 * q) * u2 * u2 * u / (h * h)


@njit(cache=True, inline="always")
def lap(r, h, norm, dim):
    q = r / h
    u = max(1.0 - 0.5 * q, 0.0)  # 0 beyond the support: no branch in the pair loop
    u2 = u * u
    d2 = -14.0 / 3.0 * norm / (h * h) * u2 * u2 * (1.0 + 2.0 * q - 8.75 * q * q)
    return d2 + (dim - 1) * f(r, h, norm, dim)


KERNELS.add("wendland_c4")(
    Kernel(
        name="wendland_c4",
        module=__name__,
        support=2.0,
        norm2d=lambda h: 9.0 / (4.0 * math.pi * h**2),
        norm3d=lambda h: 495.0 / (256.0 * math.pi * h**3),
        has_lap=True,
    )
)
