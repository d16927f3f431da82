"""Müller's viscosity (Müller, Charypar & Gross 2003, eq. 14):

f_i = mu sum_j m_j (v_j - v_i) / rho_j lap W_visc,   a_i = f_i / rho_i.

``pressure_form = "rho_i"`` (``divide_by_rho_i = 1``) divides by rho_i instead of rho_j,
as the seed's description of the method writes it.
As a ``TIMES_VIJ`` slot the coefficient multiplies v_i - v_j, hence the minus sign.
"""

from numba import njit

from sph.loops.model import TIMES_VIJ, Term
from sph.terms import TERMS


@njit(cache=True, inline="always")
def pair(i, j, r, xv, w, f, lap, s, mu, divide_by_rho_i):
    rj = s.rho[i] if divide_by_rho_i != 0.0 else s.rho[j]
    return (-mu * s.m[j] / (rj * s.rho[i]) * lap,)


@TERMS.add("muller_viscosity")
def build(cfg) -> Term:
    return Term(
        name="muller_viscosity",
        module=__name__,
        kernel=cfg.viscosity_kernel,
        needs=("lap",),
        slots=((TIMES_VIJ, "acc"),),
        compact=True,
    )
