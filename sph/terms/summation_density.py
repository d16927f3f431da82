"""Summation density  rho_i = sum_j m_j W_ij, the sum including j = i.

Müller et al. (2003), eq. (3); Monaghan (1992), eq. (2.7).
"""

from numba import njit

from sph.loops.model import SCALAR, Term
from sph.terms import TERMS


@njit(cache=True, inline="always")
def pair(i, j, r, xv, w, f, lap, s):
    return (s.m[j] * w,)


@TERMS.add("summation_density")
def build(cfg) -> Term:
    return Term(
        name="summation_density",
        module=__name__,
        kernel=cfg.density_kernel,
        needs=("w",),
        slots=((SCALAR, "rho"),),
        compact=True,
    )
