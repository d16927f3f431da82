"""Monaghan artificial viscosity (Monaghan 1992, eq. 4.1, with beta = 0):

a_i = - sum_j m_j Pi_ij grad_i W_ij,  Pi_ij = -alpha c0 mu_ij / rho_ij  for x_ij . v_ij < 0,
mu_ij = h x_ij . v_ij / (r^2 + eta^2), rho_ij = (rho_i + rho_j) / 2; Pi_ij = 0 otherwise.

Against a dummy wall particle j, v_j is the wall velocity that viscous terms see, vt_j
(Adami, Hu & Adams 2012, sec. 2.4): the extrapolated 2 v_w - v~_f on a no-slip wall, the
fluid's own average v~_f on a free-slip one. With the wall's rest velocity instead, every
fluid particle sliding past the wall is braked, whatever the wall condition: a friction
that holds a film of water up the back wall of a dam break.
"""

from numba import njit

from sph.loops.model import TIMES_XIJ, Term
from sph.terms import TERMS


@njit(cache=True, inline="always")
def pair(i, j, r, xv, w, f, lap, s, alpha, c0, h, eta2):
    """xv is x_ij . (v_i - vt_j), from the loop (``Term.wall_velocity``)."""
    mu_ij = h * min(xv, 0.0) / (r * r + eta2)  # branch-free: 0 for separating pairs
    pi_ij = -alpha * c0 * mu_ij / (0.5 * (s.rho[i] + s.rho[j]))
    return (-s.m[j] * pi_ij * f,)


@TERMS.add("artificial_viscosity")
def build(cfg) -> Term:
    return Term(
        name="artificial_viscosity",
        module=__name__,
        kernel=cfg.kernel,
        slots=((TIMES_XIJ, "acc"),),
        wall_velocity=True,
        compact=True,
    )
