"""Diagnostic pass: per particle, the number of neighbours and the sums of their indices
and squared indices, written to ``p``, ``rho`` and ``drho``. Used to check the cell-list
loops against a tree search; it is not part of any scheme."""

from numba import njit

from sph.loops.model import SCALAR, Pass, Term

FIELDS = {"drho": "scalar"}

@njit(cache=True, inline="always")
def pair(i, j, r, xv, w, f, lap, s):
    fj = float(j)
    return (1.0, fj, fj * fj)


def neighbour_pass(kernel: str = "wendland_c2") -> Pass:
    term = Term(
        name="neighbour_stats",
        module=__name__,
        kernel=kernel,
        needs=(),
        slots=((SCALAR, "p"), (SCALAR, "rho"), (SCALAR, "drho")),
    )
    return Pass(name="neighbour_stats", terms=(term,))
