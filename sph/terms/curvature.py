"""Interface curvature kappa = -div(n / |n|) from the colour gradient n (Morris 2000, eq. 19),
with a first-order consistent kernel gradient (Bonet & Lok 1999) so that the one-sided
neighbourhood of a free surface does not bias it.

Only neighbours with a reliable normal, |n_j| > eps / h, take part (Morris 2000, sec. 3):
div n^ = tr(L T),  L = (-sum_j V_j F x_ij x_ij^T)^-1,  T = sum_j V_j F x_ij (n^_j - n^_i)^T.
Particles whose own normal is not reliable get kappa = 0.
"""

import numpy as np
from numba import njit

from sph.loops import Term
from sph.terms import TERMS


@njit(cache=True, inline="always")
def _unit(s, k, thr):
    dim = s.x.shape[1]
    n2 = 0.0
    for d in range(dim):
        n2 += s.nrm[k, d] * s.nrm[k, d]
    norm = np.sqrt(n2)
    if norm <= thr:
        return 0.0, 0.0, 0.0, False
    z = s.nrm[k, 2] / norm if dim == 3 else 0.0
    return s.nrm[k, 0] / norm, s.nrm[k, 1] / norm, z, True


@njit(cache=True, inline="always")
def pair(i, j, r, xv, w, f, lap, s, thr):
    ni0, ni1, ni2, oki = _unit(s, i, thr)
    nj0, nj1, nj2, okj = _unit(s, j, thr)
    if not (oki and okj):
        return (0.0, 0.0, 0.0, 0.0)
    c = s.m[j] / s.rho[j] * f
    return (c, c * (nj0 - ni0), c * (nj1 - ni1), c * (nj2 - ni2))


@njit(cache=True, inline="always")
def _kappa(i, s, out, div, thr):
    ok = _unit(s, i, thr)[3]
    out[i] = -div if ok else 0.0


@njit(cache=True, inline="always")
def finish2(i, s, out, m, t0, t1, thr):
    a, b, c, d = -m[0][0], -m[0][1], -m[1][0], -m[1][1]
    det = a * d - b * c
    if abs(det) < 1e-12 * (a * a + d * d + 1e-300):
        out[i] = 0.0
        return
    l00, l01, l10, l11 = d / det, -b / det, -c / det, a / det
    div = l00 * t0[0] + l01 * t0[1] + l10 * t1[0] + l11 * t1[1]
    _kappa(i, s, out, div, thr)


@njit(cache=True, inline="always")
def finish3(i, s, out, m, t0, t1, t2, thr):
    a = np.empty((3, 3))
    for p in range(3):
        for q in range(3):
            a[p, q] = -m[p][q]
    if abs(np.linalg.det(a)) < 1e-12 * (a[0, 0] * a[1, 1] * a[2, 2] + 1e-300):
        out[i] = 0.0
        return
    inv = np.linalg.inv(a)
    t = (t0, t1, t2)
    div = 0.0
    for p in range(3):
        for q in range(3):
            div += inv[p, q] * t[p][q]
    _kappa(i, s, out, div, thr)


@TERMS.add("curvature")
def build(cfg) -> Term:
    slots = (("xx", "m"),) + tuple(("x", f"t{d}") for d in range(cfg.dim))
    return Term(
        name="curvature",
        module=__name__,
        kernel=cfg.kernel,
        params=("normal_threshold",),
        slots=slots,
    )


def finisher(cfg):
    func = "finish2" if cfg.dim == 2 else "finish3"
    return (__name__, func, ("normal_threshold",), ("curv",))
