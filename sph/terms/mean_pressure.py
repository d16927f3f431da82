"""Müller's symmetric pressure force with the spiky kernel (Müller, Charypar & Gross 2003):

f_i = - sum_j m_j (p_i + p_j) / (2 rho_j) grad W_spiky,   a_i = f_i / rho_i.

``pressure_form = "rho_j"`` (``divide_by_rho_i = 0``) is the paper's: divide by rho_j,
so that the pair force m_i m_j (p_i + p_j) / (2 rho_i rho_j) is antisymmetric and momentum
is conserved. ``"rho_i"`` (``divide_by_rho_i = 1``) is the variant written in the seed's
description of the method: a_i = - sum_j m_j (p_i + p_j) / (2 rho_i^2) grad W, whose pair
forces no longer cancel when rho_i != rho_j.

With Akinci et al.'s (2012) boundary particles (``mirror_walls = 1``) a wall particle j
takes i's own pressure and density, p_j = p_i and rho_j = rho_i, so that its force is
their eq. (10): - Psi_j p_i / rho_i^2 grad W (its mass m_j is Psi_j).
"""

from numba import njit

from sph.loops.model import TIMES_XIJ, Term
from sph.terms import TERMS


@njit(cache=True, inline="always")
def pair(i, j, r, xv, w, f, lap, s, divide_by_rho_i, mirror_walls):
    if mirror_walls != 0.0 and s.kind[j] != 0:
        return (-s.m[j] * s.p[i] / (s.rho[i] * s.rho[i]) * f,)
    rj = s.rho[i] if divide_by_rho_i != 0.0 else s.rho[j]
    return (-s.m[j] * (s.p[i] + s.p[j]) / (2.0 * rj * s.rho[i]) * f,)


@TERMS.add("mean_pressure")
def build(cfg) -> Term:
    return Term(
        name="mean_pressure",
        module=__name__,
        kernel=cfg.pressure_kernel,
        slots=((TIMES_XIJ, "acc"),),
        compact=True,
    )
