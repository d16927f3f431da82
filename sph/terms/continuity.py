"""Continuity equation  d rho_i / dt = sum_j m_j v_ij . grad_i W_ij  (Monaghan 1992, eq. 2.17).

With grad_i W_ij = F(r) x_ij this is m_j F (x_ij . v_ij).
"""

from numba import njit

from sph.loops.model import SCALAR, Term
from sph.terms import TERMS

# the density rate, integrated by the scheme's update, and the last one (fused pass)
FIELDS = {"drho": "scalar", "drho_prev": "scalar"}

@njit(cache=True, inline="always")
def pair(i, j, r, xv, w, f, lap, s):
    return (s.m[j] * f * xv,)


@TERMS.add("continuity")
def build(cfg) -> Term:
    return Term(name="continuity", module=__name__, kernel=cfg.kernel, slots=((SCALAR, "drho"),),
                compact=True)
