"""Müller's symmetric pressure force with the spiky kernel (Müller, Charypar & Gross 2003):

f_i = - sum_j m_j (p_i + p_j) / (2 rho_j) grad W_spiky,   a_i = f_i / rho_i.

The mean (p_i + p_j) / 2 halves the pressure gradient: in the bulk sum_j V_j p_i grad W_ij
= 0 and sum_j V_j p_j grad W_ij = grad p, so f_i = -grad p / 2 (measured on a lattice at
the scheme's support of 3 dx: 0.48 grad p). A fluid at rest then holds twice the pressure
its load needs, and a drop whose pressure starts at the Laplace jump sigma / R is
compressed towards 2 sigma / R, a density 22% above rho0 at k = (3 U)^2. With
``pressure_pair = "sum"`` the pair takes p_i + p_j, f_i = -sum_j m_j (p_i + p_j) / rho_j
grad W = -grad p: the symmetric pressure force of Monaghan (1992) written with Müller's
densities, antisymmetric in the pair as the paper's is.

``pressure_form = "rho_j"`` (``divide_by_rho_i = 0``) is the paper's: divide by rho_j,
so that the pair force m_i m_j (p_i + p_j) / (2 rho_i rho_j) is antisymmetric and momentum
is conserved. ``"rho_i"`` (``divide_by_rho_i = 1``) is the variant written in the seed's
description of the method: a_i = - sum_j m_j (p_i + p_j) / (2 rho_i^2) grad W, whose pair
forces no longer cancel when rho_i != rho_j.

With Akinci et al.'s (2012) boundary particles (``mirror_walls = 1``) a wall particle j
takes i's own pressure and density, p_j = p_i and rho_j = rho_i, so that its force is
their eq. (10): - Psi_j p_i / rho_i^2 grad W (its mass m_j is Psi_j), doubled with the sum
as for a fluid neighbour at i's pressure.
"""

from numba import njit

from sph.config import option
from sph.loops.model import TIMES_XIJ, Term
from sph.terms import TERMS

OPTIONS = {"pressure_pair": option("mean", "muller: the pair's pressure, the paper's mean "
                                   "(p_i + p_j) / 2, whose force is -grad p / 2, or the sum "
                                   "p_i + p_j, whose force is -grad p", ("mean", "sum"))}
PAIR_SCALE = {"mean": 0.5, "sum": 1.0}  # the factor on p_i + p_j


@njit(cache=True, inline="always")
def pair(i, j, r, xv, w, f, lap, s, divide_by_rho_i, mirror_walls, pair_scale):
    if mirror_walls != 0.0 and s.kind[j] != 0:
        return (-2.0 * pair_scale * s.m[j] * s.p[i] / (s.rho[i] * s.rho[i]) * f,)
    rj = s.rho[i] if divide_by_rho_i != 0.0 else s.rho[j]
    return (-pair_scale * s.m[j] * (s.p[i] + s.p[j]) / (rj * s.rho[i]) * f,)


@TERMS.add("mean_pressure")
def build(cfg) -> Term:
    return Term(
        name="mean_pressure",
        module=__name__,
        kernel=cfg.pressure_kernel,
        slots=((TIMES_XIJ, "acc"),),
        compact=True,
    )
