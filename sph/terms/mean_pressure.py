"""Müller's symmetric pressure force with the spiky kernel (Müller, Charypar & Gross 2003):

f_i = - sum_j m_j (p_i + p_j) / (2 rho_j) grad W_spiky,   a_i = f_i / rho_i.

``form = 0`` is the paper's (divide by rho_j; the pair force m_i m_j (p_i+p_j)/(2 rho_i rho_j)
is antisymmetric, so momentum is conserved). ``form = 1`` is the seed text's variant, which
divides by rho_i, so that a_i = - sum_j m_j (p_i + p_j) / (2 rho_i^2) grad W: the pair forces
no longer cancel when rho_i != rho_j.
"""

from numba import njit

from sph.loops import Term
from sph.terms import TERMS


@njit(cache=True, inline="always")
def pair(i, j, r, xv, w, f, lap, s, form):
    rj = s.rho[i] if form != 0.0 else s.rho[j]
    return (-s.m[j] * (s.p[i] + s.p[j]) / (2.0 * rj * s.rho[i]) * f,)


@TERMS.add("mean_pressure")
def build(cfg) -> Term:
    return Term(
        name="mean_pressure",
        module=__name__,
        kernel=cfg.pressure_kernel,
        params=("pressure_form",),
        slots=(("x", "acc"),),
    )
