"""Colour field of Müller et al. (2003), section 3.4, with c_j = 1:

n_i = grad c = sum_j m_j / rho_j grad W_poly6,   lap c_i = sum_j m_j / rho_j lap W_poly6.

The sums include j = i (grad W(0) = 0, lap W(0) != 0). The force itself, -sigma lap(c) n / |n|, is
applied per particle by :func:`sph.updates.colour_tension` where |n| exceeds the threshold.
"""

from numba import njit

from sph.loops.model import SCALAR, TIMES_XIJ, Term
from sph.terms import TERMS

FIELDS = {"nrm": "vector", "curv": "scalar"}  # colour gradient and Laplacian

@njit(cache=True, inline="always")
def pair(i, j, r, xv, w, f, lap, s):
    vj = s.m[j] / s.rho[j]
    return (vj * f, vj * lap)


@TERMS.add("colour_field")
def build(cfg) -> Term:
    return Term(
        name="colour_field",
        module=__name__,
        kernel=cfg.density_kernel,
        needs=("f", "lap"),
        slots=((TIMES_XIJ, "nrm"), (SCALAR, "curv")),
        compact=True,
    )
