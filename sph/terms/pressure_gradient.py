"""Momentum-conserving pressure gradient of weakly-compressible SPH (Monaghan 1992, eq. 3.3):

a_i = - sum_j m_j (p_i / rho_i^2 + p_j / rho_j^2) grad_i W_ij.
"""

from numba import njit

from sph.loops.model import TIMES_XIJ, Term
from sph.terms import TERMS


@njit(cache=True, inline="always")
def pair(i, j, r, xv, w, f, lap, s):
    ri, rj = s.rho[i], s.rho[j]
    return (-s.m[j] * (s.p[i] / (ri * ri) + s.p[j] / (rj * rj)) * f,)


@TERMS.add("pressure_gradient")
def build(cfg) -> Term:
    return Term(name="pressure_gradient", module=__name__, kernel=cfg.kernel,
                slots=((TIMES_XIJ, "acc"),), compact=True)
