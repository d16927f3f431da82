"""Müller's viscosity (Müller, Charypar & Gross 2003, eq. 14):

f_i = mu sum_j m_j (v_j - v_i) / rho_j lap W_visc,   a_i = f_i / rho_i.

``form = 1`` divides by rho_i instead of rho_j, as the seed text writes it.
As a slot "v" term the coefficient multiplies v_i - v_j, hence the minus sign.
"""

from numba import njit

from sph.loops import Term
from sph.terms import TERMS


@njit(cache=True, inline="always")
def pair(i, j, r, xv, w, f, lap, s, mu, form):
    rj = s.rho[i] if form != 0.0 else s.rho[j]
    return (-mu * s.m[j] / (rj * s.rho[i]) * lap,)


@TERMS.add("muller_viscosity")
def build(cfg) -> Term:
    return Term(
        name="muller_viscosity",
        module=__name__,
        kernel=cfg.viscosity_kernel,
        needs=("lap",),
        params=("mu", "pressure_form"),
        slots=(("v", "acc"),),
    )
