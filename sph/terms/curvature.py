"""Interface curvature kappa = -div_s(n / |n|) from the colour gradient n (Morris 2000,
eq. 19), as a surface divergence with a first-order consistent kernel gradient (Bonet &
Lok 1999) restricted to the tangent plane.

Only neighbours with a reliable normal take part (Morris 2000, sec. 3), each with the
surface weight s_j = S(|n_j|) of :func:`surface_weight`, which rises smoothly from 0 to 1
between 2/3 and 4/3 of the threshold t = ``normal_threshold``: a particle that drifts
across the threshold then enters or leaves the sums gradually, where a sharp cut switches
its neighbours' curvature, and so the force, in one step (on the oscillating drop at
eps = 0.1 such switches pumped energy into the surface until the run diverged).
The weighted neighbours form a thin band along the surface, so the full correction
matrix M = sum_j V_j s_j F x_ij x_ij^T is near-singular across it; the normal derivative
of a unit normal is zero anyway, so only the tangential block is inverted:
kappa = -tr(Ms^-1 Ts), Ms = -E^T M E, Ts = E^T T E,
T = sum_j V_j s_j F x_ij (n^_j - n^_i)^T, with E the tangent basis of n^_i. Particles
with s_i = 0, or whose neighbours do not span the tangent plane
(det Ms <= 1e-8 tr(Ms)^2), get kappa = 0.
"""

import numpy as np
from numba import njit

from sph.loops.model import TIMES_XIJ, TIMES_XIJ_XIJ, Finisher, Term
from sph.terms import TERMS

FIELDS = {"nrm": "vector", "curv": "scalar"}  # interface normal and curvature

@njit(cache=True, inline="always")
def surface_weight(norm, thr):
    """S(|n|) = 0 below 2 t / 3, 1 above 4 t / 3, the cubic smoothstep 3 u^2 - 2 u^3 of
    u = (|n| - 2 t / 3) / (2 t / 3) between."""
    u = (norm - thr * (2.0 / 3.0)) / (thr * (2.0 / 3.0))
    if u <= 0.0:
        return 0.0
    if u >= 1.0:
        return 1.0
    return u * u * (3.0 - 2.0 * u)


@njit(cache=True, inline="always")
def _norm(s, k):
    n2 = 0.0
    for d in range(s.x.shape[1]):
        n2 += s.nrm[k, d] * s.nrm[k, d]
    return np.sqrt(n2)


@njit(cache=True, inline="always")
def weight_of(s, k, thr):
    """The surface weight of particle k."""
    return surface_weight(_norm(s, k), thr)


@njit(cache=True, inline="always")
def _unit(s, k, thr):
    """The unit normal of particle k and its surface weight."""
    dim = s.x.shape[1]
    norm = _norm(s, k)
    wk = surface_weight(norm, thr)
    if wk == 0.0:
        return 0.0, 0.0, 0.0, 0.0
    z = s.nrm[k, 2] / norm if dim == 3 else 0.0
    return s.nrm[k, 0] / norm, s.nrm[k, 1] / norm, z, wk


@njit(cache=True, inline="always")
def pair(i, j, r, xv, w, f, lap, s, normal_threshold):
    ni0, ni1, ni2, wi = _unit(s, i, normal_threshold)
    nj0, nj1, nj2, wj = _unit(s, j, normal_threshold)
    if wi == 0.0 or wj == 0.0:
        return (0.0, 0.0, 0.0, 0.0)
    c = s.m[j] / s.rho[j] * f * wj
    return (c, c * (nj0 - ni0), c * (nj1 - ni1), c * (nj2 - ni2))


@njit(cache=True)
def finish2(i, s, out, m, t0, t1, normal_threshold):
    """2D: kappa = -(t . T t) / (t . (-M) t), the derivative of n^ along the tangent t."""
    n0, n1, _, wi = _unit(s, i, normal_threshold)
    if wi == 0.0:
        out[i] = 0.0
        return
    a0, a1 = -n1, n0
    den = -(a0 * (m[0][0] * a0 + m[0][1] * a1) + a1 * (m[1][0] * a0 + m[1][1] * a1))
    if den <= 1e-12:
        out[i] = 0.0
        return
    num = a0 * (a0 * t0[0] + a1 * t0[1]) + a1 * (a0 * t1[0] + a1 * t1[1])
    out[i] = -num / den


@njit(cache=True)
def finish3(i, s, out, m, t0, t1, t2, normal_threshold):
    """3D: the surface divergence tr(Ms^-1 Ts) in a tangent basis (e1, e2) of n^."""
    n0, n1, n2, wi = _unit(s, i, normal_threshold)
    if wi == 0.0:
        out[i] = 0.0
        return
    n = np.array([n0, n1, n2])
    helper = np.array([1.0, 0.0, 0.0]) if abs(n0) < 0.9 else np.array([0.0, 1.0, 0.0])
    e1 = np.cross(n, helper)
    e1 /= np.sqrt(np.sum(e1 * e1))
    e2 = np.cross(n, e1)
    basis = (e1, e2)
    mm = np.empty((3, 3))
    tt = np.empty((3, 3))
    cols = (t0, t1, t2)
    for c in range(3):
        for a in range(3):
            mm[c, a] = -m[c][a]
            tt[c, a] = cols[a][c]
    ms = np.empty((2, 2))
    ts = np.empty((2, 2))
    for p in range(2):
        for q in range(2):
            ms[p, q] = basis[p] @ mm @ basis[q]
            ts[p, q] = basis[p] @ tt @ basis[q]
    det = ms[0, 0] * ms[1, 1] - ms[0, 1] * ms[1, 0]
    if abs(det) <= 1e-8 * (ms[0, 0] + ms[1, 1]) ** 2:  # too few neighbours in the plane
        out[i] = 0.0
        return
    inv = np.array([[ms[1, 1], -ms[0, 1]], [-ms[1, 0], ms[0, 0]]]) / det
    out[i] = -(inv[0, 0] * ts[0, 0] + inv[0, 1] * ts[1, 0] + inv[1, 0] * ts[0, 1]
               + inv[1, 1] * ts[1, 1])


@TERMS.add("curvature")
def build(cfg) -> Term:
    slots = ((TIMES_XIJ_XIJ, "m"),) + tuple((TIMES_XIJ, f"t{d}") for d in range(cfg.dim))
    return Term(
        name="curvature",
        module=__name__,
        kernel=cfg.kernel,
        slots=slots,
        compact=True,
    )


def finisher(cfg):
    func = "finish2" if cfg.dim == 2 else "finish3"
    return Finisher(__name__, func, ("curv",))
