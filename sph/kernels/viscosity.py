"""Viscosity kernel of Müller, Charypar & Gross (2003), support radius h.

The kernel is designed so that its Laplacian is positive and linear, lap W = K (h - r),
with W(h) = W'(h) = 0 and unit integral.

3D (the paper): W = C (-r^3 / (2 h^3) + r^2 / h^2 + h / (2 r) - 1), C = 15 / (2 pi h^3),
lap W = 45 / (pi h^6) (h - r) = (6 C / h^3) (h - r).

2D (derived here, the same design rule in two dimensions): solving (1/r)(r W')' = K (h - r)
with W'(h) = W(h) = 0 gives W = K (h r^2/4 - r^3/9 - 5 h^3/36 - (h^3/6) ln(r/h)), and
int W 2 pi r dr = K pi h^5 / 40 = 1 fixes K = 40 / (pi h^5), so lap W = K (h - r).
"""

import math

from numba import njit

from sph.kernels import KERNELS, Kernel

_TINY = 1e-12


@njit(cache=True, inline="always")
def w(r, h, norm, dim):
    if r >= h:
        return 0.0
    r = max(r, _TINY * h)
    if dim == 2:
        h3 = h**3
        return norm * (h * r * r / 4.0 - r**3 / 9.0 - 5.0 * h3 / 36.0 - h3 / 6.0 * math.log(r / h))
    return norm * (-(r**3) / (2.0 * h**3) + r * r / (h * h) + h / (2.0 * r) - 1.0)


@njit(cache=True, inline="always")
def f(r, h, norm, dim):
    if r >= h:
        return 0.0
    r = max(r, _TINY * h)
    if dim == 2:
        return norm * (h / 2.0 - r / 3.0 - h**3 / (6.0 * r * r))
    return norm * (-1.5 * r / h**3 + 2.0 / (h * h) - h / (2.0 * r**3))


@njit(cache=True, inline="always")
def lap(r, h, norm, dim):
    u = max(h - r, 0.0)  # 0 beyond the support: no branch in the pair loop
    if dim == 2:
        return norm * u
    return 6.0 * norm / h**3 * u


KERNELS.add("viscosity")(
    Kernel(
        name="viscosity",
        module=__name__,
        support=1.0,
        norm2d=lambda h: 40.0 / (math.pi * h**5),
        norm3d=lambda h: 15.0 / (2.0 * math.pi * h**3),
        has_lap=True,
    )
)
