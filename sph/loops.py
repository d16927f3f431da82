"""The one module that owns the neighbour loops.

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
* ``TIMES_XIJ_XIJ`` — the number times x_ij x_ij^T (a dim x dim tensor sum).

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
(:class:`CompiledPass`); on the 2D dam break that made the step about 25% faster. The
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
  (:mod:`sph.loops_symmetric`).
"""

from __future__ import annotations

import hashlib
import importlib
import importlib.util
import inspect
import os
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import NamedTuple

from numba import get_num_threads

from sph.kernels import get_kernel
from sph.neighbours import SPLIT

SCALAR, TIMES_XIJ, TIMES_VIJ, TIMES_VJ, TIMES_XIJ_XIJ = (
    "scalar", "times_xij", "times_vij", "times_vj", "times_xij_xij")
SLOT_KINDS = (SCALAR, TIMES_XIJ, TIMES_VIJ, TIMES_VJ, TIMES_XIJ_XIJ)
PAIR_ARGS = ("i", "j", "r", "xv", "w", "f", "lap", "s")  # before a pair function's params
# LLVM's fast-math flags without "nnan" and "ninf": sums may be reassociated, divisions
# turned into reciprocal multiplications and products fused, but a NaN or an infinity
# still propagates to the step's health check instead of being assumed away.
FAST_FLAGS = {"reassoc", "nsz", "arcp", "contract", "afn"}
MODES = ("scan", "record", "read", "symmetric")


def _fast_literal(on: bool) -> str:
    """The flags as source text, sorted: a set's own order changes from one process to
    the next (string hashing is salted), and the source is the compiled pass's cache key."""
    return "{" + ", ".join(repr(f) for f in sorted(FAST_FLAGS)) + "}" if on else "False"


def signature_names(module: str, func: str) -> list[str]:
    """The argument names of ``module.func`` (the Python function behind a Numba one)."""
    fn = getattr(importlib.import_module(module), func)
    return list(inspect.signature(getattr(fn, "py_func", fn)).parameters)


@dataclass(frozen=True)
class Term:
    """A registered pair function and how the loop feeds and collects it."""

    name: str
    module: str
    kernel: str
    needs: tuple = ("f",)  # kernel values the pair function reads: "w", "f", "lap"
    slots: tuple = ()  # ((kind, accumulator), ...)
    func: str = "pair"
    # the term's xv is x_ij . (v_i - vt_j): against a dummy wall particle, the velocity
    # that viscous terms see (vt_j = v_j for fluid)
    wall_velocity: bool = False
    # its values are 0 wherever its kernel values are (beyond the kernel's support), so a
    # pair recorded beyond the cut-off adds exact zeros (``Pass.distance_test``)
    compact: bool = False

    @property
    def params(self) -> tuple:
        """The names of the pair function's scalar parameters, after ``PAIR_ARGS``."""
        names = signature_names(self.module, self.func)
        if tuple(names[: len(PAIR_ARGS)]) != PAIR_ARGS:
            raise TypeError(f"term {self.name}: {self.module}.{self.func} must start with "
                            f"({', '.join(PAIR_ARGS)})")
        return tuple(names[len(PAIR_ARGS):])


class Finisher(NamedTuple):
    """The per-target function ``fin(i, s, *outputs, *accumulators, *params)`` that ends a
    pass instead of storing its sums; ``outputs`` name the State fields it writes."""

    module: str
    func: str
    outputs: tuple

    def params(self, n_accumulators: int) -> tuple:
        names = signature_names(self.module, self.func)
        return tuple(names[2 + len(self.outputs) + n_accumulators:])


@dataclass(frozen=True)
class Pass:
    """Terms summed over neighbours in one loop.

    ``targets`` is "fluid" (i < n_fluid) or "wall" (i >= n_fluid); ``sources`` is "all" or
    "fluid" (j < n_fluid only).
    """

    name: str
    terms: tuple
    targets: str = "fluid"
    sources: str = "all"
    finisher: Finisher | None = None
    include_self: bool = False
    fastmath: bool = field(default=False, compare=True)
    record: bool = True  # fluid-target passes share one neighbour record per build
    skin: float = 0.0  # the record reaches (1 + skin) cut-offs and serves several builds
    relative: bool = False  # pair vectors from float32 offsets to each particle's cell
    symmetric: bool = False  # fluid targets: each pair once, both particles' sums from it

    @property
    def distance_test(self) -> bool:
        """Whether a pass over a record with a skin skips the recorded pairs beyond the
        cut-off. A pass whose terms are all ``compact`` does not: those pairs add exact
        zeros, and the loop is rid of a branch taken at random for about a sixth of its
        pairs (measured: density and force passes 1.4 to 1.6 times faster)."""
        return bool(self.skin) and not all(t.compact and t.needs for t in self.terms)

    @property
    def reach_factor(self) -> float:
        """The record's radius over the cut-off: 1 + skin."""
        return 1.0 + self.skin

    def accumulators(self) -> list[tuple[str, str]]:
        """Unique (shape, name) accumulators in order of first appearance."""
        seen: dict[str, str] = {}
        for term in self.terms:
            for kind, name in term.slots:
                if kind not in SLOT_KINDS:
                    raise ValueError(f"term {term.name}: slot kind must be one of {SLOT_KINDS}")
                shape = {SCALAR: "scalar", TIMES_XIJ_XIJ: "tensor"}.get(kind, "vector")
                if seen.setdefault(name, shape) != shape:
                    raise ValueError(f"pass {self.name}: accumulator {name} used with two shapes")
        return list((shape, name) for name, shape in seen.items())

    def param_names(self) -> list[str]:
        names = ["cutoff"]
        for kname in self.kernel_names():
            names += [f"h:{kname}", f"norm:{kname}"]
        for term in self.terms:
            names += [p for p in term.params if p not in names]
        names += [p for p in self.finisher_params() if p not in names]
        return names

    def finisher_params(self) -> tuple:
        return self.finisher.params(len(self.accumulators())) if self.finisher else ()

    def kernel_names(self) -> list[str]:
        out = []
        for term in self.terms:
            if term.needs and term.kernel not in out:
                out.append(term.kernel)
        return out


def _sources_digest(p: Pass) -> str:
    """A hash of every module the pass calls into. Numba's cache checks only the file of
    the cached function, so the digest goes into the generated source: editing a term or
    kernel then yields a new file and a fresh compile instead of a stale cached pass."""
    mods = {get_kernel(k).module for k in p.kernel_names()} | {t.module for t in p.terms}
    if p.finisher:
        mods.add(p.finisher.module)
    h = hashlib.sha1()
    for name in sorted(mods):
        spec = importlib.util.find_spec(name)
        h.update(Path(spec.origin).read_bytes())
    return h.hexdigest()[:16]


def _axis_block(d: int, indent: str, stop: str = str(SPLIT + 1), first: str = str(-SPLIT),
                base: str = "") -> list[str]:
    """The loop over cell offsets o_d in [first, stop) along axis d from the cell
    ``base`` (i's own by default), wrapping across a periodic face (shift sh_d) and
    skipping cells beyond a closed one."""
    base = base or f"cc[i, {d}]"
    return [
        f"{indent}for o{d} in range({first}, {stop}):",
        f"{indent}    c{d} = {base} + o{d}",
        f"{indent}    sh{d} = 0.0",
        f"{indent}    if c{d} < 0:",
        f"{indent}        if periodic[{d}] == 0:",
        f"{indent}            continue",
        f"{indent}        c{d} += nc[{d}]",
        f"{indent}        sh{d} = -box[{d}]",
        f"{indent}    elif c{d} >= nc[{d}]:",
        f"{indent}        if periodic[{d}] == 0:",
        f"{indent}            continue",
        f"{indent}        c{d} -= nc[{d}]",
        f"{indent}        sh{d} = box[{d}]",
    ]


def _prelude(p: Pass, dim: int, mode: str) -> tuple[list, list]:
    """The generated module's imports and the body of ``run`` before the loop over i
    (parameters unpacked, output arrays bound); also the State fields it writes."""
    params = p.param_names()
    idx = {name: k for k, name in enumerate(params)}
    kernels = p.kernel_names()
    accs = p.accumulators()
    lines = [
        f"# generated by sph.loops for pass {p.name!r}, dim={dim}, mode={mode}; do not edit",
        f"# sources: {_sources_digest(p)}",
        "import numpy as np",
        "from numba import njit, prange",
    ]
    for k, kname in enumerate(kernels):
        mod = get_kernel(kname).module
        lines.append(f"from {mod} import w as k{k}_w, f as k{k}_f, lap as k{k}_lap")
    for t, term in enumerate(p.terms):
        lines.append(f"from {term.module} import {term.func} as t{t}")
    if p.finisher:
        lines.append(f"from {p.finisher.module} import {p.finisher.func} as fin")
    lines += [
        "",
        "",
        f"@njit(cache=True, parallel=True, fastmath={_fast_literal(p.fastmath)})",
        ("def run(s, start, order, cc, nc, periodic, box, nf, prm, nbr, cnt, near, n_near, "
         "wl, xr, code, offs, cell, acc, nt):"),
        "    x = s.x",
        "    v = s.v",
        "    vt = s.vt",
        "    x_f = x.reshape(-1)",
        "    v_f = v.reshape(-1)",
        "    vt_f = vt.reshape(-1)",
        "    xr_f = xr.reshape(-1)",
        "    n = x.shape[0]",
        f"    rc2 = prm[{idx['cutoff']}] * prm[{idx['cutoff']}]",
    ]
    if p.skin:
        lines.append(f"    rs2 = rc2 * {p.reach_factor ** 2!r}")
    for k, kname in enumerate(kernels):
        lines.append(f"    kh{k} = prm[{idx['h:' + kname]}]")
        lines.append(f"    kn{k} = prm[{idx['norm:' + kname]}]")
    for name in params:
        if ":" not in name and name != "cutoff":
            lines.append(f"    P_{name} = prm[{idx[name]}]")
    if p.finisher:
        written = list(p.finisher.outputs)
    else:
        written = [name for _, name in accs]
    lines += [f"    w_{name} = s.{name}" for name in written]
    return lines, written


def generate_source(p: Pass, dim: int, mode: str = "scan", periodic=None) -> str:
    """Python source of the compiled pass ``run(s, start, order, cc, nc, periodic, box, nf,
    prm, nbr, cnt, near, n_near, wl, ...)``. ``mode``: "scan" visits the cells around each
    target; "record" does the same and stores each target's neighbours (j != i, within
    the cut-off, any source) in ``nbr[i, :cnt[i]]`` (up to its width; ``cnt`` says how
    many there were) and marks the walls among them in ``near``; "read" visits the stored
    neighbours only. A wall-target pass scans the walls ``wl[:n_near]`` and gives the
    rest of ``wl`` zero sums (after a record, ``wl`` lists the marked walls first).
    ``periodic`` (read mode): which axes are periodic, fixed in the source, so that a
    pair on a closed axis skips the nearest-image test (measured: 12% of the force
    pass); None tests the cells' flags at run time."""
    if mode not in MODES:
        raise ValueError(f"mode must be one of {MODES}, got {mode!r}")
    kernels = p.kernel_names()
    accs = p.accumulators()
    D = range(dim)
    lines, written = _prelude(p, dim, mode)
    if mode == "symmetric":
        from sph.loops_symmetric import generate

        return generate(p, dim, lines, written, _store)
    if p.targets == "fluid":
        lines.append("    for i in prange(0, nf):")
    else:
        lines += ["    for ii in prange(n_near):", "        i = wl[ii]"]
    ind = "        "
    lines += [f"{ind}{z}" for z in _zero_lines(accs, dim)]
    lines += [f"{ind}xi{d} = {'xr' if p.relative else 'x'}[i, {d}]" for d in D]
    lines += [f"{ind}vi{d} = v[i, {d}]" for d in D]
    if mode == "read":
        first = "-1" if p.include_self else "0"
        lines.append(f"{ind}for k in range({first}, cnt[i]):")
        lines += [f"{ind}    {line}" for line in _pair_body(p, dim, kernels, mode,
                                                         periodic=periodic)]
        lines += _store(p, accs, written, dim) + _far_walls(p, accs, written, dim, mode)
        return "\n".join(lines) + "\n"
    if mode == "record":
        lines += [f"{ind}cap = nbr.shape[1]", f"{ind}m_i = 0"]
    for d in reversed(D[1:]):
        lines += _axis_block(d, ind)
        ind += "    "
    strides = [" * ".join(f"nc[{e}]" for e in range(d)) for d in D[1:]]
    row = " + ".join(f"c{d + 1} * {st}" for d, st in enumerate(strides)) or "0"
    body = _pair_body(p, dim, kernels, mode)
    fast = _pair_body(p, dim, kernels, mode, run_of_cells=True)
    lines += [
        f"{ind}row = {row}",
        f"{ind}if periodic[0] == 0 or (cc[i, 0] >= {SPLIT} and cc[i, 0] <= nc[0] - {SPLIT + 1}):",
        f"{ind}    sh0 = 0.0",
        f"{ind}    k0 = start[row + max(cc[i, 0] - {SPLIT}, 0)]",
        f"{ind}    k1 = start[row + min(cc[i, 0] + {SPLIT}, nc[0] - 1) + 1]",
        f"{ind}    for k in range(k0, k1):",
        *[f"{ind}        {line}" for line in fast],
        f"{ind}else:",
    ]
    lines += _axis_block(0, ind + "    ")
    lines += [f"{ind}        key = c0 + row",
              f"{ind}        for k in range(start[key], start[key + 1]):",
              *[f"{ind}            {line}" for line in body]]
    if mode == "record":
        lines.append("        cnt[i] = m_i")
    lines += _store(p, accs, written, dim) + _far_walls(p, accs, written, dim, mode)
    return "\n".join(lines) + "\n"


def _far_walls(p: Pass, accs, written, dim: int, mode: str) -> list[str]:
    """A wall pass's second loop: the walls no fluid particle recorded have no fluid
    within the cut-off, so their sums are 0 (and their rows of a record are empty). They
    run apart from the near walls so that each thread gets as many near walls to sum
    over."""
    if p.targets != "wall":
        return []
    lines = ["    if n_near < n - nf:", "        for ii in prange(n_near, n - nf):",
             "            i = wl[ii]"]
    if mode == "record":
        lines.append("            cnt[i] = 0")
    lines += [f"            {z}" for z in _zero_lines(accs, dim)]
    return lines + [f"    {line}" for line in _store(p, accs, written, dim)]



def components(shape: str, name: str, dim: int) -> list[str]:
    """The local sums a_* that hold accumulator ``name`` of ``shape``: one for a scalar,
    dim for a vector, dim^2 for a tensor (row by row)."""
    D = range(dim)
    if shape == "scalar":
        return [f"a_{name}"]
    if shape == "vector":
        return [f"a_{name}_{d}" for d in D]
    return [f"a_{name}_{a}{b}" for a in D for b in D]


def _zero_lines(accs, dim: int) -> list[str]:
    """The local sums a_* of one target, set to 0."""
    return [f"{c} = 0.0" for shape, name in accs for c in components(shape, name, dim)]


def _store(p: Pass, accs, written, dim: int) -> list[str]:
    """The end of the loop over i: accumulators into their State fields, or the finisher."""
    D = range(dim)
    lines = []
    ind = "        "
    if p.finisher:
        args = []
        for shape, name in accs:
            if shape == "scalar":
                args.append(f"a_{name}")
            elif shape == "vector":
                args.append("(" + ", ".join(f"a_{name}_{d}" for d in D) + ",)")
            else:
                rows = ["(" + ", ".join(f"a_{name}_{a}{b}" for b in D) + ",)" for a in D]
                args.append("(" + ", ".join(rows) + ",)")
        outs = "".join(f"w_{name}, " for name in written)
        extra = "".join(f", P_{name}" for name in p.finisher_params())
        lines.append(f"{ind}fin(i, s, {outs}{', '.join(args)}{extra})")
    else:
        for shape, name in accs:
            index = {"scalar": ["i"], "vector": [f"i, {d}" for d in D]}.get(
                shape, [f"i, {a}, {b}" for a in D for b in D])
            lines += [f"{ind}w_{name}[{k}] = {c}"
                      for k, c in zip(index, components(shape, name, dim), strict=True)]
    return lines


def _relative_lines(p: Pass, dim: int, mode: str, run_of_cells: bool) -> list[str]:
    """Pair vectors from float32 offsets to the cells: x_i - x_j = (xr_i - xr_j) - o e,
    with o the integer cell offset of j from i (its periodic image's, across a periodic
    face) and e the cell edge. A scan knows o from its loops (along axis 0 in a run of
    cells, from the cells' coordinates); the record stores it as one code per neighbour,
    and a read takes o e from the table ``offs[code]``."""
    D = range(dim)
    if mode == "read":
        return [f"dx{d} = (xi{d} - {_of_j('xr', d, dim)}) - offs[cd, {d}]" for d in D]
    lines = ["o0 = cc[j, 0] - cc[i, 0]"] if run_of_cells else []
    return lines + [f"dx{d} = (xi{d} - {_of_j('xr', d, dim)}) - o{d} * cell[{d}]" for d in D]


def _offset_code(dim: int) -> str:
    """The record's code of a cell offset: sum over axes of (o_d + SPLIT) (2 SPLIT + 1)^d."""
    width = 2 * SPLIT + 1
    return " + ".join(f"(o{d} + {SPLIT}) * {width ** d}" for d in range(dim))


def _of_j(arr: str, d: int, dim: int) -> str:
    """Component d of neighbour j in the (n, dim) array ``arr``, read through its flat view
    ``<arr>_f``: the row stride is then the constant dim, not a run-time value that
    Numba multiplies by (measured: 7 to 17% of a pair pass)."""
    return f"{arr}_f[{dim} * j + {d}]"


def _index(expr: str) -> str:
    """A neighbour's index as an unsigned integer: Numba then indexes the arrays without
    its test for a negative (wrapped-around) index, one compare and select per array a
    pair reads (measured: about 15% of the force pass)."""
    return f"np.uint32({expr})"


def _neighbour_lines(p: Pass, dim: int, mode: str, run_of_cells: bool = False,
                     periodic=None) -> list[str]:
    """The first lines of the loop body: which j, its separation and the distance test.
    In "record" mode every neighbour j != i is stored before the pass's own source
    filter; in "read" mode slot k = -1 is the particle itself (passes that include it)
    and a periodic axis takes the nearest image (its period is at least three cut-offs,
    so that image is the one)."""
    D = range(dim)
    fluid_only = ["if j >= nf:", "    continue"] if p.sources == "fluid" else []
    if mode == "read":
        lines = [f"j = {_index('i')} if k < 0 else {_index('nbr[i, k]')}" if p.include_self
                 else f"j = {_index('nbr[i, k]')}"]
        lines += fluid_only if p.targets == "fluid" else []  # a wall recorded fluid only
        if p.relative:
            centre = sum(SPLIT * (2 * SPLIT + 1) ** d for d in D)
            lines.append(f"cd = {centre} if k < 0 else code[i, k]" if p.include_self
                         else "cd = code[i, k]")
            lines += _relative_lines(p, dim, mode, run_of_cells)
        for d in (() if p.relative else D):
            lines.append(f"dx{d} = xi{d} - {_of_j('x', d, dim)}")
            if periodic is not None and not periodic[d]:
                continue
            test = [] if periodic is not None else [f"if periodic[{d}] != 0:"]
            pad = "    " if test else ""
            lines += test + [f"{pad}if dx{d} > 0.5 * box[{d}]:",
                             f"{pad}    dx{d} -= box[{d}]",
                             f"{pad}elif dx{d} < -0.5 * box[{d}]:",
                             f"{pad}    dx{d} += box[{d}]"]
        lines.append("r2 = " + " + ".join(f"dx{d} * dx{d}" for d in D))
        return lines + (["if r2 >= rc2:", "    continue"] if p.distance_test else [])
    lines = [f"j = {_index('order[k]')}"]
    if not p.include_self:
        lines += ["if j == i:", "    continue"]
    if mode == "scan":
        lines += fluid_only
    if p.relative:
        lines += _relative_lines(p, dim, mode, run_of_cells)
    else:
        lines += [f"dx{d} = xi{d} - {_of_j('x', d, dim)} - sh{d}" for d in D]
    reach = "rs2" if p.skin and mode == "record" else "rc2"
    lines += ["r2 = " + " + ".join(f"dx{d} * dx{d}" for d in D), f"if r2 >= {reach}:",
              "    continue"]
    if mode == "record":
        store = ["if m_i < cap:", "    nbr[i, m_i] = j",
                 *([f"    code[i, m_i] = {_offset_code(dim)}"] if p.relative else []),
                 "m_i += 1"]
        if p.targets == "wall":  # a wall records its fluid neighbours only
            lines += fluid_only + store
        else:  # a fluid particle records every neighbour and marks the walls
            store += ["if j >= nf:", "    near[j] = 1"]
            lines += (["if j != i:"] + [f"    {x}" for x in store]) if p.include_self \
                else store
            lines += fluid_only
        if p.distance_test:
            lines += ["if r2 >= rc2:", "    continue"]
    return lines


def _accumulate(kind: str, name: str, val: str, dim: int) -> list[str]:
    """``val`` summed into accumulator ``name`` as its slot ``kind`` says."""
    D = range(dim)
    if kind == SCALAR:
        return [f"a_{name} += {val}"]
    if kind == TIMES_XIJ:
        return [f"a_{name}_{d} += {val} * dx{d}" for d in D]
    if kind == TIMES_VIJ:
        return [f"a_{name}_{d} += {val} * (vi{d} - vtj{d})" for d in D]
    if kind == TIMES_VJ:
        return [f"a_{name}_{d} += {val} * {_of_j('v', d, dim)}" for d in D]
    return [f"a_{name}_{a}{b} += {val} * dx{a} * dx{b}" for a in D for b in D]


def _pair_body(p: Pass, dim: int, kernels: list, mode: str = "scan",
               run_of_cells: bool = False, periodic=None) -> list[str]:
    """The loop body for one candidate slot ``k``: the neighbour and distance test
    (:func:`_neighbour_lines`), the kernel values the terms need, the pair functions and
    the accumulation into their slots. ``run_of_cells``: the body of the loop over one
    row's run of cells, where j's cell offset along axis 0 is not a loop variable."""
    D = range(dim)
    lines = _neighbour_lines(p, dim, mode, run_of_cells, periodic)
    lines += [
        "r = np.sqrt(r2)",
        "xv = " + " + ".join(f"dx{d} * (vi{d} - {_of_j('v', d, dim)})" for d in D),
    ]
    wall_xv = any(term.wall_velocity for term in p.terms)
    if wall_xv or any(kind == TIMES_VIJ for term in p.terms for kind, _ in term.slots):
        lines += [
            "if j < nf:",
            *[f"    vtj{d} = {_of_j('v', d, dim)}" for d in D],
            "else:",
            *[f"    vtj{d} = {_of_j('vt', d, dim)}" for d in D],
        ]
    if wall_xv:
        lines.append("xvt = " + " + ".join(f"dx{d} * (vi{d} - vtj{d})" for d in D))
    lines += kernel_lines(p, dim, kernels)
    for t, term in enumerate(p.terms):
        lines.append(term_call(t, term, kernels, xv="xvt" if term.wall_velocity else "xv"))
        for slot, (kind, name) in enumerate(term.slots):
            lines += _accumulate(kind, name, f"out{t}[{slot}]", dim)
    return lines


def kernel_lines(p: Pass, dim: int, kernels: list, r: str = "r") -> list[str]:
    """Each kernel value a term of the pass needs, once: q<k>_<w|f|lap> at distance r."""
    lines, computed = [], set()
    for term in p.terms:
        k = kernels.index(term.kernel) if term.needs else None
        for q in term.needs:
            if (k, q) not in computed:
                lines.append(f"q{k}_{q} = k{k}_{q}({r}, kh{k}, kn{k}, {dim})")
                computed.add((k, q))
    return lines


def term_call(t: int, term: Term, kernels: list, i: str = "i", j: str = "j",
              r: str = "r", xv: str = "xv") -> str:
    """``out<t> = t<t>(i, j, r, xv, w, f, lap, s, *params)``: term t's pair function."""
    k = kernels.index(term.kernel) if term.needs else None
    qs = [f"q{k}_{q}" if q in term.needs else "0.0" for q in ("w", "f", "lap")]
    extra = "".join(f", P_{name}" for name in term.params)
    return f"out{t} = t{t}({i}, {j}, {r}, {xv}, {', '.join(qs)}, s{extra})"


def cache_dir() -> Path:
    """Where generated passes live: ``$SPH_CACHE_DIR`` or ``~/.cache/sph-suite``."""
    root = os.environ.get("SPH_CACHE_DIR") or os.path.join(
        os.path.expanduser("~"), ".cache", "sph-suite"
    )
    path = Path(root) / "passes"
    path.mkdir(parents=True, exist_ok=True)
    return path


_LOADED: dict[str, object] = {}


def compile_pass(p: Pass, dim: int, mode: str = "scan", periodic=None):
    """The compiled ``run`` function of pass ``p`` in ``dim`` dimensions (memoised);
    ``periodic`` as for :func:`generate_source`."""
    src = generate_source(p, dim, mode, periodic)
    digest = hashlib.sha1(src.encode()).hexdigest()[:16]
    if digest in _LOADED:
        return _LOADED[digest]
    modname = f"sph_pass_{p.name}_{digest}"
    path = cache_dir() / f"{modname}.py"
    if not path.exists() or path.read_text() != src:
        tmp = path.with_suffix(f".{os.getpid()}.tmp")
        tmp.write_text(src)
        os.replace(tmp, path)
    spec = importlib.util.spec_from_file_location(modname, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[modname] = module
    spec.loader.exec_module(module)
    _LOADED[digest] = module.run
    return module.run


class CompiledPass:
    """A pass bound to its parameter values, ready to call on a state and a cell list.

    A pass over fluid targets reuses the neighbours found by the first such pass after
    each cell-list build: the first one scans the cells and records (mode "record"), the
    later ones visit the record (mode "read"), so one evaluation scans the cells once for
    the fluid however many passes it makes. If a record overflows its width, the list is
    widened and the pass run again (every pass writes its outputs afresh).
    """

    def __init__(self, p: Pass, dim: int, consts: dict[str, float]):
        import numpy as np

        self.spec = p
        self.dim = dim
        # walls record their neighbours where a skin lets later evaluations read them and
        # the fluid's record marks the walls within its reach (symmetric pairs mark those
        # within the cut-off at each evaluation, which a wall record may not hold)
        self.listed = p.record and (p.targets == "fluid" or (p.skin > 0 and not p.symmetric))
        self.symmetric = p.targets == "fluid" and p.symmetric
        self.acc = np.zeros((1, 1))
        self._runs = {}
        if self.symmetric:
            self._runs["symmetric"] = compile_pass(p, dim, "symmetric")
        elif not self.listed:
            self._runs["scan"] = compile_pass(p, dim, "scan")
        missing = [name for name in p.param_names() if name not in consts]
        if missing:
            raise KeyError(f"pass {p.name}: no value for parameters {missing}")
        self.prm = np.array([float(consts[name]) for name in p.param_names()])
        self.cutoff = float(consts["cutoff"])
        self.reach = self.cutoff * p.reach_factor  # the radius of the record it reads
        if p.skin and not p.distance_test:
            for kname in p.kernel_names():
                support = get_kernel(kname).support * float(consts[f"h:{kname}"])
                if support > self.cutoff * (1.0 + 1e-12):
                    raise ValueError(f"pass {p.name}: kernel {kname} reaches {support:g}, "
                                     f"beyond the cut-off {self.cutoff:g}")

    def _run(self, mode: str, periodic=None):
        key = (mode, periodic) if periodic is not None else mode
        if key not in self._runs:
            self._runs[key] = compile_pass(self.spec, self.dim, mode, periodic)
        return self._runs[key]

    def __call__(self, state, cells, n_fluid: int):
        if self.symmetric:
            self._scratch(cells, len(state.x))
            self._call("symmetric", state, cells, n_fluid)
            cells.near_for = self.reach
            return None
        if not self.listed:
            return self._call("scan", state, cells, n_fluid, cells.near_for == self.reach)
        if self.spec.targets == "wall":
            return self._walls(state, cells, n_fluid)
        if cells.listed_for == self.reach:
            return self._call("read", state, cells, n_fluid)
        cells.ensure_list()
        cells.near[:] = 0
        self._call("record", state, cells, n_fluid)
        need = int(cells.cnt[:n_fluid].max(initial=0))
        if need > cells.nbr.shape[1]:
            cells.ensure_list(need + need // 4 + 4)
            self._call("record", state, cells, n_fluid)
        cells.listed_for = cells.near_for = self.reach
        return None

    def _walls(self, state, cells, n_fluid: int) -> None:
        """A wall pass with a record: the first one after a build scans the cells around
        the walls some fluid particle marked and records their fluid neighbours in the
        walls' rows of the record; the later ones read them."""
        if cells.walls_listed_for == self.reach:  # the marks, and so wl, are the record's
            return self._call("read", state, cells, n_fluid, n_near=cells.walls_near)
        cells.ensure_list()
        n_near = cells.walls_near_first(n_fluid, cells.near_for == self.reach)
        self._call("record", state, cells, n_fluid, n_near=n_near)
        need = int(cells.cnt[n_fluid:].max(initial=0))
        if need > cells.nbr.shape[1]:
            cells.ensure_list(need + need // 4 + 4)
            self._call("record", state, cells, n_fluid, n_near=n_near)
        cells.walls_listed_for, cells.walls_near = self.reach, n_near
        return None

    def _scratch(self, cells, n: int) -> None:
        """The symmetric pass's sums, one column per accumulator component."""
        import numpy as np

        from sph.loops_symmetric import columns

        width = columns(self.spec, self.dim)[""]
        if self.acc.shape != (n, width):
            self.acc = np.zeros((n, width))

    def _call(self, mode, state, cells, n_fluid, use_near=False, n_near=None):
        """Run ``mode``'s compiled loop; a wall pass scans ``cells.wl[:n_near]``, which
        it orders now unless given ``n_near`` (``use_near``: the marks are current)."""
        if cells.nbr is None:
            cells.ensure_list()
        if n_near is None:
            n_near = cells.walls_near_first(n_fluid, use_near) if self.spec.targets == "wall" \
                else 0
        run = self._run(mode, cells.periodic_axes if mode == "read" else None)
        run(state, cells.start, cells.order, cells.cc, cells.nc, cells.periodic, cells.box,
            n_fluid, self.prm, cells.nbr, cells.cnt, cells.near, n_near, cells.wl, cells.xr,
            cells.code, cells.offs, cells.cell, self.acc, get_num_threads())
