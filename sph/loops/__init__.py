"""The one package that owns the neighbour loops: the term data model (:mod:`.model`),
the one-sided and the symmetric generators (:mod:`.onesided`, :mod:`.symmetric`, with
their shared pieces in :mod:`.source`), the compiled-pass cache (:mod:`.cache`) and the
pass bound to its constants (:mod:`.compiled`).

A :class:`Pass` is a list of :class:`Term` pair functions evaluated over every neighbour
pair (i, j) within a cut-off. The loop over i, over the (2 SPLIT + 1)^(dim-1) rows of
cells around i and over the particles in them is generated here as Python source (cells
are numbered along axis 0 first, so the 2 SPLIT + 1 cells of a row are one run of sorted
slots; a periodic axis 0 falls back to cell by cell at its ends), specialised to the dimension, the
kernels and the terms in use, written to a cache folder and compiled by Numba with
``cache=True``. So a term a scheme does not use is never in the loop, and a second process
loads the compiled pass from disk.

Every pair function has the signature ``pair(i, j, r, xv, w, f, lap, s, *params)``: ``r``
is |x_ij|, ``xv`` is x_ij . v_ij, ``w``/``f``/``lap`` are the values of the term's kernel
(only those it declares are computed, the others are 0), ``s`` is the
:class:`sph.state.State`. The names of ``params`` are the names of the scheme constants
they receive (bound by name, read from the signature). It returns a tuple with one number
per declared slot. A slot ``(kind, name)`` accumulates into the accumulator ``name``:

* ``SCALAR``       — the number itself,
* ``TIMES_XIJ``    — the number times x_ij = x_i - x_j (a vector sum),
* ``TIMES_VIJ``    — the number times v_i - vt_j (vt_j = v_j for fluid, the extrapolated
  wall velocity for dummy walls; i is always fluid in such passes),
* ``TIMES_VJ``     — the number times v_j,
* ``TIMES_XIJ_XIJ`` — the number times x_ij x_ij^T (a dim x dim tensor sum),
* ``TIMES_VIJ_XIJ`` — the number times (v_i - vt_j) x_ij^T (a tensor: a velocity gradient).

At the end of the pair loop the accumulators are stored into the State fields of the same
name, or handed to the pass's :class:`Finisher` ``fin(i, s, *outputs, *accumulators,
*params)``: ``outputs`` are the State arrays it writes, accumulators come in order of first
appearance (vectors as tuples, tensors as tuples of rows), and ``params``, like a pair
function's, are bound by name. Inside the parallel loop every write goes
to an array bound before the loop, never through a State attribute: Numba's parfor
lowering drops writes made through a namedtuple attribute.

A pass with ``include_self`` also visits j = i (r = 0), for sums that hold a self term
such as summation density.

The fluid passes of one evaluation share their neighbours: the first after a cell-list
build scans the cells and records each target's neighbours, the others visit the record
(:class:`CompiledPass`), which ``make bench`` times against a scan per pass. The
loops are compiled with LLVM's fast-math flags except "nnan" and "ninf" (``FAST_FLAGS``),
so sums may be reassociated but a NaN still reaches the step's health check.

Three scheme options change the loops, not the sums (``make bench`` measures each):

* ``skin`` (a Verlet list, Verlet 1967): the record reaches (1 + skin) cut-offs and
  serves until a particle has moved half the skin; a pass of ``compact`` terms sums the
  recorded pairs beyond the cut-off as the exact zeros they are, any other pass skips
  them (``Pass.distance_test``).
* ``relative``: the pair vector from float32 offsets of the particles to their cells and
  the cell offset between them, which the record keeps in one byte per neighbour.
* ``symmetric``: each pair once for both particles, in cells coloured in slabs
  (:mod:`sph.loops.symmetric`).
"""


from sph.loops.cache import cache_dir, compile_pass
from sph.loops.compiled import CompiledPass
from sph.loops.model import (
    PAIR_ARGS,
    SCALAR,
    SLOT_KINDS,
    TIMES_VIJ,
    TIMES_VIJ_XIJ,
    TIMES_VJ,
    TIMES_XIJ,
    TIMES_XIJ_XIJ,
    Finisher,
    Pass,
    Term,
)
from sph.loops.onesided import FAST_FLAGS, MODES, generate_source

__all__ = ["CompiledPass", "FAST_FLAGS", "Finisher", "MODES", "PAIR_ARGS", "Pass", "SCALAR",
           "SLOT_KINDS", "TIMES_VIJ", "TIMES_VIJ_XIJ", "TIMES_VJ", "TIMES_XIJ", "TIMES_XIJ_XIJ",
           "Term", "cache_dir", "compile_pass", "generate_source"]
