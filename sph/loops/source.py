"""Source-text pieces shared by the one-sided and the symmetric generators of the neighbour
loops: the cell-offset loops, the local sums, the kernel values, a term's call and its
accumulation, and the reads of a neighbour's row."""

from __future__ import annotations

from sph.loops.model import SCALAR, TIMES_VIJ, TIMES_VIJ_XIJ, TIMES_VJ, TIMES_XIJ, Pass, Term
from sph.neighbours import SPLIT


def axis_block(d: int, indent: str, stop: str = str(SPLIT + 1), first: str = str(-SPLIT),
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


def components(shape: str, name: str, dim: int) -> list[str]:
    """The local sums a_* that hold accumulator ``name`` of ``shape``: one for a scalar,
    dim for a vector, dim^2 for a tensor (row by row)."""
    D = range(dim)
    if shape == "scalar":
        return [f"a_{name}"]
    if shape == "vector":
        return [f"a_{name}_{d}" for d in D]
    return [f"a_{name}_{a}{b}" for a in D for b in D]


def zero_lines(accs, dim: int) -> list[str]:
    """The local sums a_* of one target, set to 0."""
    return [f"{c} = 0.0" for shape, name in accs for c in components(shape, name, dim)]



def of_j(arr: str, d: int, dim: int) -> str:
    """Component d of neighbour j in the (n, dim) array ``arr``, read through its flat view
    ``<arr>_f``: the row stride is then the constant dim, not a run-time value that
    Numba multiplies by in every read of a pair."""
    return f"{arr}_f[{dim} * j + {d}]"


def as_index(expr: str) -> str:
    """A neighbour's index as an unsigned integer: Numba then indexes the arrays without
    its test for a negative (wrapped-around) index, one compare and select per array a
    pair reads."""
    return f"np.uint32({expr})"



def accumulate(kind: str, name: str, val: str, dim: int) -> list[str]:
    """``val`` summed into accumulator ``name`` as its slot ``kind`` says."""
    D = range(dim)
    if kind == SCALAR:
        return [f"a_{name} += {val}"]
    if kind == TIMES_XIJ:
        return [f"a_{name}_{d} += {val} * dx{d}" for d in D]
    if kind == TIMES_VIJ:
        return [f"a_{name}_{d} += {val} * (vi{d} - vtj{d})" for d in D]
    if kind == TIMES_VJ:
        return [f"a_{name}_{d} += {val} * {of_j('v', d, dim)}" for d in D]
    if kind == TIMES_VIJ_XIJ:
        return [f"a_{name}_{a}{b} += {val} * (vi{a} - vtj{a}) * dx{b}" for a in D for b in D]
    return [f"a_{name}_{a}{b} += {val} * dx{a} * dx{b}" for a in D for b in D]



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


def store(p: Pass, accs, written, dim: int) -> list[str]:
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
