"""delta-SPH density diffusion (Molteni & Colagrossi 2009), optionally without its
hydrostatic part (Fourtakas, Dominguez, Vacondio & Rogers 2019).

D_i = delta h c0 sum_j psi_ij . grad_i W_ij V_j,  psi_ij = 2 (rho_j - rho_i - rho^H_ji) x_ji / r^2

With grad W = F x_ij this is  -2 delta h c0 (rho_j - rho_i - rho^H_ji) F V_j.
The hydrostatic density difference from the Tait EOS is
rho^H_ji = rho0 [(1 - rho0 g . x_ij / B)^(1/gamma) - 1]; with ``hydrostatic = 0`` it is
dropped and the term is Molteni & Colagrossi's original.

The root (1 + u)^(1/gamma) - 1, with u = -rho0 g . x_ij / B, is taken from its binomial
series to u^6 when |u| < 0.01 (the remainder is below 1e-13 of the first term), which
is every pair of a scene whose sound speed is ten times its flow speed; the power costs
several times the whole series (on the impact case it would take about two thirds of
the density pass). Larger |u| takes the power itself.
"""

from numba import njit

from sph.loops.model import SCALAR, Term
from sph.terms import TERMS

FIELDS = {"drho": "scalar"}

@njit(cache=True, inline="always")
def root_minus_one(u, a):
    """(1 + u)^a - 1: the binomial series sum_k C(a, k) u^k to k = 6 when |u| < 0.01,
    the power otherwise."""
    if abs(u) >= 0.01:
        return (1.0 + u) ** a - 1.0
    t1 = a * u
    t2 = t1 * (a - 1.0) * 0.5 * u
    t3 = t2 * (a - 2.0) * (1.0 / 3.0) * u
    t4 = t3 * (a - 3.0) * 0.25 * u
    t5 = t4 * (a - 4.0) * 0.2 * u
    t6 = t5 * (a - 5.0) * (1.0 / 6.0) * u
    return t1 + (t2 + (t3 + (t4 + (t5 + t6))))


@njit(cache=True, inline="always")
def pair(i, j, r, xv, w, f, lap, s, delta_coef, rho0, gx, gy, gz, b_tait, inv_gamma, hydrostatic):
    drho = s.rho[j] - s.rho[i]
    if hydrostatic != 0.0:
        gdx = gx * (s.x[i, 0] - s.x[j, 0]) + gy * (s.x[i, 1] - s.x[j, 1])
        if s.x.shape[1] == 3:
            gdx += gz * (s.x[i, 2] - s.x[j, 2])
        u = -rho0 * gdx / b_tait
        if u > -1.0:
            drho -= rho0 * root_minus_one(u, inv_gamma)
    return (-2.0 * delta_coef * drho * f * s.m[j] / s.rho[j],)


@TERMS.add("density_diffusion")
def build(cfg) -> Term:
    return Term(
        name="density_diffusion",
        module=__name__,
        kernel=cfg.kernel,
        slots=((SCALAR, "drho"),),
        compact=True,
    )
