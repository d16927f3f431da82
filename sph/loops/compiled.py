"""A pass bound to its constants and run on a state and a cell list: which compiled loop
serves each call (scan, record, read, symmetric), and the neighbour record it shares."""

from __future__ import annotations

from numba import get_num_threads

from sph.kernels import get_kernel
from sph.loops.cache import compile_pass
from sph.loops.model import Pass
from sph.loops.symmetric import columns


def keeps_record(p: Pass) -> bool:
    """Whether pass ``p`` works from a neighbour record: a fluid pass does (unless
    ``record`` is off), and a wall pass where a skin lets later evaluations read it and
    the pairs are not symmetric (symmetric pairs mark the walls within the cut-off at each
    evaluation, which a wall record may not hold)."""
    return p.record and (p.targets == "fluid" or (p.skin > 0 and not p.symmetric))


def loop_modes(passes: list, solver_passes: list = ()) -> list:
    """[(pass, mode)] of the compiled loops a run of ``passes`` (in phase order) and
    ``solver_passes`` uses, as :class:`CompiledPass` picks them: the first listed fluid
    pass records the neighbours (and reads them between rebuilds, where a skin keeps the
    record), later ones read them; a listed wall pass records and reads its own; a pass
    that keeps no record scans."""
    out, recorded = [], False
    for p in [*passes, *solver_passes]:
        if p.targets == "fluid" and p.symmetric:
            out.append((p, "symmetric"))
        elif not keeps_record(p):
            out.append((p, "scan"))
        elif p.targets == "wall" or not recorded:
            out += [(p, "record")] + ([(p, "read")] if p.skin > 0 else [])
            recorded = recorded or p.targets == "fluid"
        else:
            out.append((p, "read"))
    return out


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
        self.listed = keeps_record(p)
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
