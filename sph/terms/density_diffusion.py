"""delta-SPH density diffusion (Molteni & Colagrossi 2009), optionally without its
hydrostatic part (Fourtakas, Dominguez, Vacondio & Rogers 2019).

D_i = delta h c0 sum_j psi_ij . grad_i W_ij V_j,  psi_ij = 2 (rho_j - rho_i - rho^H_ji) x_ji / r^2

With grad W = F x_ij this is  -2 delta h c0 (rho_j - rho_i - rho^H_ji) F V_j.
The hydrostatic density difference from the Tait EOS is
rho^H_ji = rho0 [(1 - rho0 g . x_ij / B)^(1/gamma) - 1]; with ``hydrostatic = 0`` it is
dropped and the term is Molteni & Colagrossi's original.
"""

from numba import njit

from sph.loops import SCALAR, Term
from sph.terms import TERMS

FIELDS = {"drho": "scalar"}

@njit(cache=True, inline="always")
def pair(i, j, r, xv, w, f, lap, s, delta_coef, rho0, gx, gy, gz, b_tait, inv_gamma, hydrostatic):
    drho = s.rho[j] - s.rho[i]
    if hydrostatic != 0.0:
        gdx = gx * (s.x[i, 0] - s.x[j, 0]) + gy * (s.x[i, 1] - s.x[j, 1])
        if s.x.shape[1] == 3:
            gdx += gz * (s.x[i, 2] - s.x[j, 2])
        base = 1.0 - rho0 * gdx / b_tait
        if base > 0.0:
            drho -= rho0 * (base**inv_gamma - 1.0)
    return (-2.0 * delta_coef * drho * f * s.m[j] / s.rho[j],)


@TERMS.add("density_diffusion")
def build(cfg) -> Term:
    return Term(
        name="density_diffusion",
        module=__name__,
        kernel=cfg.kernel,
        slots=((SCALAR, "drho"),),
    )
