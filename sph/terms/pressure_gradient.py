"""Momentum-conserving pressure gradient of weakly-compressible SPH (Monaghan 1992, eq. 3.3):

a_i = - sum_j m_j ((p_i + p_b) / rho_i^2 + (p_j + p_b) / rho_j^2) grad_i W_ij,

with p_b a uniform background pressure (``pressure_background``, in rho0 U^2; 0 by
default). Over a full, uniform support the p_b part sums to zero; where the support is
disordered or a particle nears a wall's particles it pushes particles apart, so that a
fluid that fills closed walls holds no negative pressure (Morris, Fox & Zhu 1997, who
take p = c^2 rho; Adami, Hu & Adams 2013 for the cavity). A free surface has no such
level: there p_b would push the surface particles out.

With the walls' ``wall_suction`` off (a wall that pushes the fluid and never pulls it),
a fluid particle's own tension does not act across a pair with a wall particle: there
p_i enters as max(p_i, 0). Otherwise a thin layer along a wall whose continuity density
has fallen below rho0 (p_i < 0) is drawn into the wall by its own pressure, with nothing
to hold it out against gravity.
"""

from numba import njit

from sph.config import option
from sph.loops.model import TIMES_XIJ, Term
from sph.terms import TERMS

OPTIONS = {"pressure_background": option(0.0, "wcsph: a uniform pressure added to every "
                                         "pressure of the momentum equation, in rho0 U^2, "
                                         "for a fluid that fills closed walls", lower=">=0")}


@njit(cache=True, inline="always")
def pair(i, j, r, xv, w, f, lap, s, p_back, wall_suction):
    ri, rj = s.rho[i], s.rho[j]
    pi = s.p[i]
    if wall_suction == 0.0 and s.kind[j] != 0 and pi < 0.0:
        pi = 0.0  # a fluid in tension is not drawn into a wall that never pulls
    return (-s.m[j] * ((pi + p_back) / (ri * ri) + (s.p[j] + p_back) / (rj * rj)) * f,)


@TERMS.add("pressure_gradient")
def build(cfg) -> Term:
    return Term(name="pressure_gradient", module=__name__, kernel=cfg.kernel,
                slots=((TIMES_XIJ, "acc"),), compact=True)
