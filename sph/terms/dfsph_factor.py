"""Summation density and the DFSPH factor of Bender & Koschier (2015, eq. 8; 2017, eq. 11):

rho_i = sum_j m_j W_ij   (j = i and boundary particles included, m_b = Psi_b),
alpha_i = rho_i / (|sum_j m_j grad W_ij|^2 + sum_{j fluid} |m_j grad W_ij|^2).

alpha_i turns a density error into the stiffness that removes it in one Jacobi step:
with kappa_i = (rho*_i - rho0) alpha_i / dt^2 and the pressure acceleration
a_i = -sum_j m_j (kappa_i / rho_i + kappa_j / rho_j) grad W_ij, the change of rho*_i from
kappa_i alone is -(rho*_i - rho0). A boundary particle adds to the first sum only, since
it does not move (Bender & Koschier 2017, sec. 4.1). Where the denominator vanishes (an
isolated particle) alpha_i = 0: no pressure.

The pass also counts each particle's neighbours within the support (j != i, boundary
particles included): a particle with fewer than ``min_neighbours`` of them is marked
deficient (``dfsph_full`` = 0), and the divergence solve leaves its density change alone,
as SPlisHSPlasH does (Bender et al., TimeStepDFSPH: fewer than 20 neighbours in 3D,
7 in 2D, at its support of 2 dx; :mod:`sph.integrators.dfsph`).
"""

from numba import njit

from sph.loops.model import SCALAR, TIMES_XIJ, Finisher, Term
from sph.terms import TERMS

FIELDS = {"alpha": "scalar", "dfsph_full": "scalar"}


@njit(cache=True, inline="always")
def pair(i, j, r, xv, w, f, lap, s):
    mf = s.m[j] * f  # grad W_ij = F x_ij
    own = mf * mf * r * r if s.kind[j] == 0 else 0.0
    return (s.m[j] * w, mf, own, 1.0 if w > 0.0 and j != i else 0.0)


@njit(cache=True)
def finish(i, s, rho_out, alpha_out, full_out, rho, grad, squares, count, min_neighbours):
    rho_out[i] = rho
    full_out[i] = 1.0 if count >= min_neighbours else 0.0
    g2 = squares
    for d in range(len(grad)):
        g2 += grad[d] * grad[d]
    alpha_out[i] = rho / g2 if g2 > 0.0 else 0.0


@TERMS.add("dfsph_factor")
def build(cfg) -> Term:
    return Term(
        name="dfsph_factor",
        module=__name__,
        kernel=cfg.density_kernel,
        needs=("w", "f"),
        slots=((SCALAR, "rho"), (TIMES_XIJ, "dfsph_grad"), (SCALAR, "dfsph_squares"),
               (SCALAR, "dfsph_count")),
        compact=True,
    )


def finisher(cfg):
    return Finisher(__name__, "finish", ("rho", "alpha", "dfsph_full"))
