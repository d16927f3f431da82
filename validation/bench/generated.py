"""The bench's compiled kernels with their constants written into the source (the
dimension, the numbers a pair gathers, the length of its chains), so that Numba compiles
each shape as the step's own loops are compiled, with its loops' bounds known. Each
source is written once to the suite's cache folder (:func:`sph.loops.cache.load_source`),
named by its digest, and compiled with Numba's cache, so that a later process loads it
from disk instead of compiling it again.
"""

from __future__ import annotations

import hashlib
from functools import cache

from sph.loops.cache import load_source

SHAPED = '''
from numba import njit, prange
from validation.bench.shaped import chains, separation


@njit(parallel=True, fastmath=True, cache=True)
def kernel(P, nbr, cnt, rows, out):
    for ii in prange(rows.shape[0]):
        i = rows[ii]
        total = 0.0
        for k in range(cnt[i]):
            j = nbr[i, k]
            d0, d1, r2 = separation(P, i, j, {dim})
            g = 0.0
            for c in range({dim}, {values}):
                g += P[j, c]
            total += chains(r2, d0, d1, g, g, r2, d0, d1, {chain})
        out[ii] = total
'''

PEAK = '''
from numba import njit, prange
from validation.bench.shaped import chains, separation


@njit(parallel=True, fastmath=True, cache=True)
def kernel(x, v, nbr, cnt, nf, out):
    for i in prange(nf):
        total = 0.0
        for k in range(cnt[i]):
            j = nbr[i, k]
            d0, d1, r2 = separation(x, i, j, {dim})
            total += chains(v[j, 0], v[j, 1], r2, d0, r2, d0, d1, r2, {chain})
        out[i] = total
'''


@cache
def kernel(template: str, **constants):
    """The ``kernel`` of ``template`` (:data:`SHAPED` or :data:`PEAK`) with ``constants``
    filled in, from the cache folder (written there on first use)."""
    src = template.format(**constants)
    name = "sph_bench_" + hashlib.sha1(src.encode()).hexdigest()[:16]
    return load_source(name, src).kernel
