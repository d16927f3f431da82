"""Compiled loops of the particle probes (:mod:`validation.probes`,
:mod:`validation.probes3d`): one pass over the fluid particles per sample, where the
probes of a tank experiment are sampled at the instruments' 1 kHz, so that a probe costs
no more than a few of the simulation's own per-particle passes.

* :func:`shepard_at`: p(r_k) = sum_j w_jk p_j / sum_j w_jk over the fluid within R of
  point r_k, w_jk = 1 - (|r_k - r_j| / R)^2 (a kernel-free Shepard average), 0 where no
  particle is in range.
* :func:`line_fraction`: the water fraction c(z_k) = sum_j V_j [W(|r_k - r_j|) +
  W(|r_k - r_j'|)] at points r_k = (a, b, z_k) of a vertical line, r_j' the image of
  particle j in the floor z = 0, W the probes' Wendland C2 kernel in 3D.

Each is checked against its NumPy form in ``tests/test_probes3d.py``.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from sph.kernels import get_kernel

FRACTION_KERNEL = "wendland_c2"  # the kernel of the water fraction, for every particle solver
FRACTION_HDX = 1.3  # its smoothing length in particle spacings
_W = get_kernel(FRACTION_KERNEL).impl.w


@njit(cache=True)
def shepard_at(x, p, points, radius):
    """The Shepard average of ``p`` within ``radius`` at each row of ``points``."""
    n, m, dim = x.shape[0], points.shape[0], x.shape[1]
    lo, hi = np.empty(dim), np.empty(dim)
    for d in range(dim):
        lo[d] = points[:, d].min() - radius
        hi[d] = points[:, d].max() + radius
    total, value = np.zeros(m), np.zeros(m)
    r2 = radius * radius
    for j in range(n):
        inside = True
        for d in range(dim):
            if x[j, d] < lo[d] or x[j, d] > hi[d]:
                inside = False
        if not inside:
            continue
        for k in range(m):
            d2 = 0.0
            for d in range(dim):
                d2 += (x[j, d] - points[k, d]) ** 2
            if d2 < r2:
                w = 1.0 - d2 / r2
                total[k] += w
                value[k] += w * p[j]
    out = np.zeros(m)
    for k in range(m):
        if total[k] > 0.0:
            out[k] = value[k] / total[k]
    return out


@njit(cache=True)
def line_fraction(x, volume, a, b, z, h, norm, reach):
    """c at the points (a, b, z_k) from the particles at ``x`` (n, 3) and their floor
    images; the z_k evenly spaced from z_0."""
    m = z.size
    out = np.zeros(m)
    dz = z[1] - z[0] if m > 1 else 1.0
    for j in range(x.shape[0]):
        ex, ey = x[j, 0] - a, x[j, 1] - b
        if abs(ex) >= reach or abs(ey) >= reach:
            continue
        across2 = ex * ex + ey * ey
        for zj in (x[j, 2], -x[j, 2]):
            first = max(0, int(math.floor((zj - reach - z[0]) / dz)))
            last = min(m - 1, int(math.ceil((zj + reach - z[0]) / dz)))
            for k in range(first, last + 1):
                r = math.sqrt(across2 + (z[k] - zj) ** 2)
                if r < reach:
                    out[k] += volume[j] * _W(r, h, norm, 3)
    return out
