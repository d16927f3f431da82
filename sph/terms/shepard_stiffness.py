"""A Shepard filter (Shepard 1968) of the density solver's stiffness, for its warm start:

kappa_i <- sum_j V_j W_ij kappa_j / sum_j V_j W_ij   over the fluid j (i included),
V_j = m_j / rho_j.

The constant-density system of DFSPH is built from the product of two kernel gradients,
whose stencil does not see a particle-scale (checkerboard) pattern of stiffness: the
Jacobi iteration neither creates nor damps it, so a warm start carries it from step to
step. Filtering the warm start once per step removes that pattern and leaves a smooth
field (a linear one exactly, away from the surface); the iteration then restores the
constraint. The filter of pressure in projection SPH is the same idea (Xu, Stansby &
Laurence 2009, sec. 3.3).
"""

from numba import njit

from sph.loops import SCALAR, Finisher, Term
from sph.terms import TERMS


@njit(cache=True, inline="always")
def pair(i, j, r, xv, w, f, lap, s):
    if s.kind[j] != 0:
        return (0.0, 0.0)
    vw = s.m[j] / s.rho[j] * w
    return (vw, vw * s.kappa_d[j])


@njit(cache=True)
def finish(i, s, out, weight, total):
    out[i] = total / weight if weight > 0.0 else 0.0


@TERMS.add("shepard_stiffness")
def build(cfg) -> Term:
    return Term(name="shepard_stiffness", module=__name__, kernel=cfg.kernel, needs=("w",),
                slots=((SCALAR, "shepard_w"), (SCALAR, "shepard_k")))


def finisher(cfg):
    return Finisher(__name__, "finish", ("kappa",))
