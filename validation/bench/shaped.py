"""The attainable flop rate of each pair loop of the step, from a kernel of its shape.

A pair loop cannot run faster than the machine can load, for every recorded pair, the
neighbour's values the loop needs, and do the loop's count of floating-point operations.
A kernel of the phase's shape does exactly that and nothing else: over the scene's own
neighbour record (the same targets, the same pairs, the same order), each pair gathers
``gathered(dim)[phase]`` numbers of the neighbour, forms x_ij and r^2, and spends the rest of the
phase's flops per pair in chains of multiply-adds on four independent accumulators, in
double precision. Its rate F = flops / time is the ceiling of that phase in the roofline
(Williams, Waterman & Patterson 2009): a pair loop of few flops per gathered number is
bound by the gathers, which the peak rate of a flop-heavy kernel (``roofline.flop_rate``)
does not see.

The neighbour's values are read from one packed row per particle, the fastest of the
layouts measured on this machine: gathering five numbers from one (n, 5) array took 0.6
of the time of gathering them from the step's separate arrays (x, v, m).
"""

from __future__ import annotations

import time

import numba
import numpy as np
from numba import njit

LANES = 4


def gathered(dim: int) -> dict:
    """The numbers of the neighbour each pair loop reads: density x_j, v_j, m_j; walls x_j,
    v_j, p_j, rho_j; forces x_j, v_j or vt_j, m_j, rho_j, p_j."""
    return {"density": 2 * dim + 1, "walls": 2 * dim + 2, "forces": 2 * dim + 3}


VALUES = gathered(2)


def chain_length(values: int, flops_per_pair: int, dim: int = 2) -> int:
    """Multiply-adds per accumulator so that the kernel does about ``flops_per_pair``:
    3 dim - 1 for x_ij and r^2, values - dim adds of the other numbers, 2 per multiply-add
    and the sums of the accumulators."""
    rest = flops_per_pair - (3 * dim - 1) - (values - dim) - LANES
    return max(1, round(rest / (2 * LANES)))


def kernel_flops(values: int, chain: int, dim: int = 2) -> int:
    """The flops per pair the kernel of ``values`` and ``chain`` does."""
    return 3 * dim - 1 + (values - dim) + 2 * LANES * chain + LANES


@njit(cache=True, inline="always")
def chains(a0, a1, a2, a3, b0, b1, b2, b3, n):
    """Four independent chains of ``n`` multiply-adds a = 0.999 a + b, and their sum."""
    for _ in range(n):
        a0 = a0 * 0.999 + b0
        a1 = a1 * 0.999 + b1
        a2 = a2 * 0.999 + b2
        a3 = a3 * 0.999 + b3
    return a0 + a1 + a2 + a3


@njit(cache=True, inline="always")
def separation(P, i, j, dim):
    """(x_ij along the first two axes, r^2 over ``dim`` axes) of rows i and j of ``P``,
    whose first ``dim`` columns are the position."""
    d0 = P[i, 0] - P[j, 0]
    d1 = P[i, 1] - P[j, 1]
    r2 = d0 * d0 + d1 * d1
    for a in range(2, dim):
        da = P[i, a] - P[j, a]
        r2 += da * da
    return d0, d1, r2


def make_kernel(values: int, chain: int, dim: int = 2):
    """A parallel loop over ``rows`` of the record: for each pair, x_ij, r^2 from the
    first ``dim`` columns of the packed rows ``P``, the sum of its other columns, then
    ``chain`` multiply-adds on each of four accumulators (:data:`generated.SHAPED`)."""
    from validation.bench import generated

    return generated.kernel(generated.SHAPED, values=values, chain=chain, dim=dim)


def packed(state, values: int) -> np.ndarray:
    """One row per particle: x, then v, m, rho, p as far as ``values`` columns go."""
    dim = state.x.shape[1]
    cols = ([state.x[:, a] for a in range(dim)] + [state.v[:, a] for a in range(dim)]
            + [state.m, state.rho, state.p])
    return np.ascontiguousarray(np.stack(cols[:values], axis=1))


def rows_of(sim, phase: str):
    """The targets of ``phase`` in the record: the fluid, or the walls whose fluid
    neighbours the record holds (None when it holds none)."""
    c = sim.cells
    if phase != "walls":
        return np.arange(sim.nf, dtype=np.int64)
    if c.walls_listed_for == 0.0:
        return None
    return np.ascontiguousarray(c.wl[: c.walls_near])


def rates(sim, counts: dict, threads: int, repeats: int = 5) -> dict:
    """{phase: attainable flops per second} of each pair loop of :func:`gathered` on the record
    of ``sim``'s last evaluation, at ``threads`` threads: the flops per pair of the kernel
    shaped to the phase (``counts[phase][2]`` flops per pair) times the record's pairs
    over the kernel's median time."""
    dim = sim.state.x.shape[1]
    numba.set_num_threads(threads)
    c = sim.cells
    out = {}
    for phase, values in gathered(dim).items():
        rows = rows_of(sim, phase)
        if rows is None or len(rows) == 0:
            continue
        chain = chain_length(values, counts[phase][2], dim)
        kernel = make_kernel(values, chain, dim)
        P = packed(sim.state, values)
        res = np.empty(len(rows))
        kernel(P, c.nbr, c.cnt, rows, res)
        times = []
        for _ in range(repeats):
            t0 = time.perf_counter()
            for _ in range(10):
                kernel(P, c.nbr, c.cnt, rows, res)
            times.append((time.perf_counter() - t0) / 10)
        pairs = int(c.cnt[rows].sum())
        out[phase] = kernel_flops(values, chain, dim) * pairs / float(np.median(times))
    return out
