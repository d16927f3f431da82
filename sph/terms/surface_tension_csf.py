"""Continuum surface force on a free surface, applied through the pressure operator.

Brackbill et al. (1992) and Morris (2000) write the surface force as sigma kappa n with
n = grad c. On a free surface only the liquid side of the colour jump carries particles.
A Laplace pressure jump sigma kappa is the same as a uniform pressure offset -sigma kappa,
and the momentum equation's discrete pressure gradient turns such an offset into a force
on the particles near the free surface whose integral over the surface is exactly the
offset (that is how a weakly-compressible free surface holds p = 0). So

a_i = sigma kappa_i sum_j m_j (1 / rho_i^2 + 1 / rho_j^2) grad_i W_ij,

with kappa_i the band curvature of :mod:`sph.terms.curvature_band` (zero away from the
surface). In equilibrium the liquid's pressure is then sigma kappa everywhere, the surface
layer included, and the two sums cancel there. The strength is the physical sigma;
nothing is fitted.
"""

from numba import njit

from sph.loops.model import TIMES_XIJ, Term
from sph.terms import TERMS


@njit(cache=True, inline="always")
def pair(i, j, r, xv, w, f, lap, s, sigma):
    k = s.curv_band[i]
    if k == 0.0:
        return (0.0,)
    ri, rj = s.rho[i], s.rho[j]
    return (sigma * k * s.m[j] * (1.0 / (ri * ri) + 1.0 / (rj * rj)) * f,)


@TERMS.add("surface_tension_csf")
def build(cfg) -> Term:
    return Term(
        name="surface_tension_csf",
        module=__name__,
        kernel=cfg.kernel,
        slots=((TIMES_XIJ, "acc"),),
        compact=True,
    )
