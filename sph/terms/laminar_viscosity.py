"""Laminar viscosity of Morris, Fox & Zhu (1997), eq. (8):

a_i = sum_j m_j (mu_i + mu_j) x_ij . grad_i W_ij / (rho_i rho_j (r^2 + eta^2)) v_ij,

with eta^2 = 0.01 h^2 and x_ij . grad W = F r^2. Here mu_i = mu_j = mu.
"""

from numba import njit

from sph.loops.model import TIMES_VIJ, Term
from sph.terms import TERMS


@njit(cache=True, inline="always")
def pair(i, j, r, xv, w, f, lap, s, mu, eta2):
    return (2.0 * mu * s.m[j] * f * r * r / (s.rho[i] * s.rho[j] * (r * r + eta2)),)


@TERMS.add("laminar_viscosity")
def build(cfg) -> Term:
    return Term(
        name="laminar_viscosity",
        module=__name__,
        kernel=cfg.kernel,
        slots=((TIMES_VIJ, "acc"),),
        compact=True,
    )
