"""The pressure acceleration of DFSPH (Bender & Koschier 2017, eqs. 9 and 12), from the
stiffness kappa = p / rho that a solver iteration found:

a_i = - sum_j m_j (kappa_i / rho_i + kappa_j / rho_j) grad W_ij,

the symmetric SPH pressure gradient with p / rho^2 = kappa / rho. A boundary particle b
(m_b = Psi_b, Akinci et al. 2012) mirrors i's own stiffness: - Psi_b kappa_i / rho_i grad W_ib.
The solvers call this pass once per iteration with the iteration's increment of kappa.
"""

from numba import njit

from sph.loops.model import TIMES_XIJ, Term
from sph.terms import TERMS

# the increment of an iteration and its acceleration; the totals of the constant-density
# and the divergence-free solver, kept from step to step as their warm starts
FIELDS = {"kappa": "scalar", "dvp": "vector", "kappa_d": "scalar", "kappa_v": "scalar"}


@njit(cache=True, inline="always")
def pair(i, j, r, xv, w, f, lap, s):
    ki = s.kappa[i] / s.rho[i]
    if s.kind[j] != 0:
        return (-s.m[j] * ki * f,)
    return (-s.m[j] * (ki + s.kappa[j] / s.rho[j]) * f,)


@TERMS.add("dfsph_pressure")
def build(cfg) -> Term:
    return Term(name="dfsph_pressure", module=__name__, kernel=cfg.pressure_kernel,
                slots=((TIMES_XIJ, "dvp"),), compact=True)
