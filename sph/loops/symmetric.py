"""The symmetric form of a fluid pass, part of the neighbour loops of :mod:`sph.loops`:
each pair within the cut-off is found and its kernel evaluated once, and both of its
fluid particles take their sums from it.

The pair function is called twice, as ``pair(i, j, ...)`` and ``pair(j, i, ...)`` with
x_ji = -x_ij (r, x_ij . v_ij and the kernel values are the same for both), so every
registered term serves unchanged. The sums go into a scratch array ``acc`` (one column
per component of each accumulator); a last loop over the fluid stores them, or hands
them to the pass's finisher, as the one-sided loop does.

The schedule is race-free by colouring (Ihmsen et al. 2011 survey the alternatives):
cells are numbered in slabs of SPLIT cells along the last axis, and a pair is visited
from its lower cell, through the half stencil (offsets with o_last > 0, or o_last = 0
and the other offsets lexicographically >= 0). A slab then writes only into itself and
the next slab, so the even slabs run in parallel, then the odd ones; a periodic last
axis with an odd number of slabs runs its last slab on its own, third.
"""

from __future__ import annotations

from sph.loops.model import SCALAR, TIMES_VIJ, TIMES_VIJ_XIJ, TIMES_VJ, TIMES_XIJ
from sph.loops.source import (
    accumulate,
    as_index,
    axis_block,
    components,
    kernel_lines,
    of_j,
    store,
    term_call,
    zero_lines,
)
from sph.neighbours import SPLIT


def columns(p, dim: int) -> dict:
    """{accumulator: first column of ``acc``}, and the key "" for the total width."""
    out, col = {}, 0
    for shape, name in p.accumulators():
        out[name] = col
        col += len(components(shape, name, dim))
    out[""] = col
    return out


def _sum_into(kind: str, name: str, val: str, dim: int, target: str, cols: dict) -> list:
    """``val`` summed into ``name`` for ``target`` ("i": the local sums; "j": ``acc``)."""
    D = range(dim)
    sign, me, other = ("", "i", "j") if target == "i" else ("-", "j", "i")
    vec = {TIMES_XIJ: [f"{sign}dx{d}" for d in D],
           TIMES_VIJ: [f"(v{me}{d} - vt{other}{d})" for d in D],
           TIMES_VJ: [f"v{other}{d}" for d in D]}
    c = cols[name]
    if kind == SCALAR:
        terms = [val]
    elif kind in vec:
        terms = [f"{val} * {e}" for e in vec[kind]]
    elif kind == TIMES_VIJ_XIJ:
        terms = [f"{val} * (v{me}{a} - vt{other}{a}) * {sign}dx{b}" for a in D for b in D]
    else:
        terms = [f"{val} * dx{a} * dx{b}" for a in D for b in D]
    if target == "i":
        shape = "scalar" if kind == SCALAR else "vector" if kind in vec else "tensor"
        names = components(shape, name, dim)
        return [f"{n} += {t}" for n, t in zip(names, terms, strict=True)]
    return [f"acc[j, {c + k}] += {t}" for k, t in enumerate(terms)]


def _pair_lines(p, dim: int, kernels: list, cols: dict) -> list:
    """The body for one candidate j of target i: distance, kernels, both pair calls."""
    D = range(dim)
    lines = [f"j = {as_index('order[kb]')}", "if i >= nf and j >= nf:", "    continue"]
    if p.sources == "fluid":
        lines += ["if j >= nf:", "    continue"]
    lines += [f"dx{d} = xi{d} - {of_j('x', d, dim)} - sh{d}" for d in D]
    lines += ["r2 = " + " + ".join(f"dx{d} * dx{d}" for d in D), "if r2 >= rc2:",
              "    continue", "if j >= nf:", "    near[j] = 1", "elif i >= nf:",
              "    near[i] = 1", "r = np.sqrt(r2)"]
    lines += [f"vj{d} = {of_j('v', d, dim)}" for d in D]
    lines.append("xv = " + " + ".join(f"dx{d} * (vi{d} - vj{d})" for d in D))
    lines += [f"vtj{d} = vj{d} if j < nf else {of_j('vt', d, dim)}" for d in D]
    if any(term.wall_velocity for term in p.terms):
        lines += ["xvt_i = " + " + ".join(f"dx{d} * (vi{d} - vtj{d})" for d in D),
                  "xvt_j = " + " + ".join(f"dx{d} * (vti{d} - vj{d})" for d in D)]
    lines += kernel_lines(p, dim, kernels)
    for who, a, b in (("i", "i", "j"), ("j", "j", "i")):
        lines.append(f"if {a} < nf:")
        for t, term in enumerate(p.terms):
            xv = f"xvt_{who}" if term.wall_velocity else "xv"
            lines.append(f"    {term_call(t, term, kernels, a, b, xv=xv)}")
            for slot, (kind, name) in enumerate(term.slots):
                lines += [f"    {x}" for x in
                          _sum_into(kind, name, f"out{t}[{slot}]", dim, who, cols)]
    return lines


def _stencil(dim: int, indent: str, body: list) -> list:
    """Loops over the half stencil's cells around cell (ca0, ...), with periodic wraps,
    around one copy of ``body``. Along axis 0 a row's cells are one run of sorted slots
    (from the slot after i's in i's own row), one segment; where axis 0 is periodic and
    the row wraps, each cell is a segment of its own."""
    lines, ind = [], indent
    for d in reversed(range(1, dim)):
        higher = [f"o{e} == 0" for e in range(d + 1, dim)]
        first = f"0 if {' and '.join(higher)} else {-SPLIT}" if higher else "0"
        lines += axis_block(d, ind, str(SPLIT + 1), first, f"ca{d}")
        ind += "    "
    strides = [" * ".join(f"nc[{e}]" for e in range(d)) for d in range(1, dim)]
    row = " + ".join(f"c{d} * {st}" for d, st in zip(range(1, dim), strides, strict=True))
    own = " and ".join(f"o{d} == 0" for d in range(1, dim))
    i2 = ind + "        "
    lines += [f"{ind}row = {row}",
              f"{ind}run = periodic[0] == 0 or (ca0 >= {SPLIT} and ca0 <= nc[0] - {SPLIT + 1})",
              f"{ind}first0 = 0 if {own} else {-SPLIT}",
              f"{ind}for o0 in range(first0, first0 + 1 if run else {SPLIT + 1}):",
              f"{ind}    sh0 = 0.0",
              f"{ind}    if run:",
              f"{ind}        k0 = ka + 1 if {own} else start[row + max(ca0 - {SPLIT}, 0)]",
              f"{ind}        k1 = start[row + min(ca0 + {SPLIT}, nc[0] - 1) + 1]",
              f"{ind}    else:",
              f"{i2}c0 = ca0 + o0",
              f"{i2}if c0 < 0:",
              f"{i2}    c0 += nc[0]",
              f"{i2}    sh0 = -box[0]",
              f"{i2}elif c0 >= nc[0]:",
              f"{i2}    c0 -= nc[0]",
              f"{i2}    sh0 = box[0]",
              f"{i2}k0 = ka + 1 if {own} and o0 == 0 else start[row + c0]",
              f"{i2}k1 = start[row + c0 + 1]",
              f"{ind}    for kb in range(k0, k1):",
              *[f"{ind}        {x}" for x in body]]
    return lines


def _layer_cell(dim: int, indent: str) -> list:
    """Cell coordinates (ca0, ..., ca_last) of layer cell ``cr`` in layer ``cl``."""
    lines = [f"{indent}rem = cr"]
    for d in range(dim - 1):
        lines += [f"{indent}ca{d} = rem % nc[{d}]", f"{indent}rem = rem // nc[{d}]"]
    return lines + [f"{indent}ca{dim - 1} = cl"]


def generate(p, dim: int, prelude: list, written: list) -> str:
    """The source of the symmetric ``run``, after the shared ``prelude`` (imports, the
    parameters unpacked; ``written``: the fields it writes, as
    :func:`sph.loops.onesided.generate_source` makes them).
    Each thread takes every T-th slab of a colour: the fluid often fills only some slabs,
    and contiguous chunks of slabs would leave threads idle."""
    D = range(dim)
    kernels = p.kernel_names()
    cols = columns(p, dim)
    last = dim - 1
    layer = " * ".join(f"nc[{d}]" for d in range(last)) or "1"
    lines = prelude + [
        "    for i in prange(n):",
        "        for c in range(acc.shape[1]):",
        "            acc[i, c] = 0.0",
        "        if i >= nf:",
        "            near[i] = 0",
        f"    layer = {layer}",
        f"    nslab = (nc[{last}] + {SPLIT - 1}) // {SPLIT}",
        f"    alone = 1 if periodic[{last}] != 0 and nslab % 2 == 1 and nslab > 1 else 0",
        "    for colour in range(2 + alone):",
        "        count = (nslab - alone - colour + 1) // 2 if colour < 2 else 1",
        "        for t in prange(nt):",
        "            for q in range(t, count, nt):",
        "                b = 2 * q + colour if colour < 2 else nslab - 1",
        f"                for cl in range(b * {SPLIT}, min(b * {SPLIT} + {SPLIT}, "
        f"nc[{last}])):",
        "                    for cr in range(layer):",
        "                        key = cl * layer + cr",
        "                        for ka in range(start[key], start[key + 1]):",
        f"                            i = {as_index('order[ka]')}",
    ]
    ind = " " * 28
    if p.sources == "fluid":
        lines += [f"{ind}if i >= nf:", f"{ind}    continue"]
    lines += _layer_cell(dim, ind)
    lines += [f"{ind}xi{d} = x[i, {d}]" for d in D]
    lines += [f"{ind}vi{d} = v[i, {d}]" for d in D]
    lines += [f"{ind}vti{d} = vi{d} if i < nf else vt[i, {d}]" for d in D]
    lines += [f"{ind}{z}" for z in zero_lines(p.accumulators(), dim)]
    lines += _stencil(dim, ind, _pair_lines(p, dim, kernels, cols))
    lines.append(f"{ind}if i < nf:")
    lines += [f"{ind}    acc[i, {c}] += {v}" for c, v in _local_columns(p, dim, cols)]
    lines += ["    for i in prange(nf):"]
    lines += [f"        {v} = acc[i, {c}]" for c, v in _local_columns(p, dim, cols)]
    if p.include_self:
        lines += _self_lines(p, dim, kernels)
    lines += store(p, p.accumulators(), written, dim)
    return "\n".join(lines) + "\n"


def _local_columns(p, dim: int, cols: dict) -> list:
    """(column, local sum name) for every component of every accumulator."""
    return [(cols[name] + k, c) for shape, name in p.accumulators()
            for k, c in enumerate(components(shape, name, dim))]


def _self_lines(p, dim: int, kernels: list) -> list:
    """The j = i term (r = 0, x_ii = 0, v_ii = 0) of a pass that includes it."""
    D, ind = range(dim), "        "
    lines = [f"{ind}dx{d} = 0.0" for d in D] + [f"{ind}vi{d} = v[i, {d}]" for d in D]
    lines += [f"{ind}vtj{d} = vi{d}" for d in D] + [f"{ind}j = i"]
    lines += [f"{ind}{x}" for x in kernel_lines(p, dim, kernels, "0.0")]
    for t, term in enumerate(p.terms):
        lines.append(f"{ind}{term_call(t, term, kernels, 'i', 'i', '0.0', '0.0')}")
        for slot, (kind, name) in enumerate(term.slots):
            lines += [f"{ind}{x}" for x in accumulate(kind, name, f"out{t}[{slot}]", dim)]
    return lines
