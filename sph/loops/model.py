"""The term data model of the neighbour loops, the one thing a term imports.

A :class:`Term` is a pair function ``pair(i, j, r, xv, w, f, lap, s, *params)`` and the
slots it fills; a :class:`Finisher` ends a pass instead of storing its sums; a
:class:`Pass` is the terms summed over the neighbours in one loop. The slot kinds and what
they accumulate are described in :mod:`sph.loops`.
"""

from __future__ import annotations

import importlib
import inspect
from dataclasses import dataclass, field
from typing import NamedTuple

SCALAR, TIMES_XIJ, TIMES_VIJ, TIMES_VJ, TIMES_XIJ_XIJ, TIMES_VIJ_XIJ = (
    "scalar", "times_xij", "times_vij", "times_vj", "times_xij_xij", "times_vij_xij")
SLOT_KINDS = (SCALAR, TIMES_XIJ, TIMES_VIJ, TIMES_VJ, TIMES_XIJ_XIJ, TIMES_VIJ_XIJ)
TENSORS = (TIMES_XIJ_XIJ, TIMES_VIJ_XIJ)
PAIR_ARGS = ("i", "j", "r", "xv", "w", "f", "lap", "s")  # before a pair function's params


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
        pairs (``make bench`` times both)."""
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
                shape = ("scalar" if kind == SCALAR else "tensor" if kind in TENSORS
                         else "vector")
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

