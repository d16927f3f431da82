"""A scheme is a list of registered parts. :class:`SchemeBuilder` asks each part to
contribute its pair terms, per-particle updates and constants, and yields a
:class:`Scheme`: the passes and updates in phase order, ready to bind to a simulation.

Phases run in this order on every evaluation:
density -> eos -> walls -> interface -> curvature -> band -> forces -> post.
Each phase is one neighbour pass (if any part put a term in it) followed by its updates.
Nothing here branches on a scheme's name; a term no part asked for is never compiled.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from sph.config import SchemeConfig
from sph.loops import CompiledPass, Pass

PHASES = ("density", "eos", "walls", "interface", "curvature", "band", "forces", "post")
TARGETS = {"walls": ("wall", "fluid")}


@dataclass
class SchemeBuilder:
    cfg: SchemeConfig
    consts: dict = field(default_factory=dict)
    terms: dict = field(default_factory=lambda: {ph: [] for ph in PHASES})
    finishers: dict = field(default_factory=dict)
    self_terms: set = field(default_factory=set)
    updates: dict = field(default_factory=lambda: {ph: [] for ph in PHASES})
    constraints: list = field(default_factory=list)
    inits: list = field(default_factory=list)
    dt_limits: list = field(default_factory=list)
    parts: list = field(default_factory=list)
    fields: set = field(default_factory=set)
    integrator: object = None
    solver_terms: dict = field(default_factory=dict)
    log_columns: tuple = ()

    def add_term(self, phase: str, term) -> None:
        self.terms[phase].append(term)
        self.fields |= {name for _, name in term.slots}
        if not any(p.endswith(term.name) for p in self.parts):
            self.parts.append(f"term:{term.name}")

    def add_solver_term(self, name: str, term, finisher: tuple | None = None,
                        include_self: bool = False) -> None:
        """Put ``term`` in the solver pass ``name``: a neighbour pass over the fluid that
        no evaluation runs, which the integrator calls itself (``sim.solve(name)``), as
        often as its iteration needs; ``finisher`` and ``include_self`` as for a phase."""
        terms, fin, own = self.solver_terms.get(name, ([], None, False))
        self.solver_terms[name] = (terms + [term], finisher or fin, include_self or own)
        self.fields |= {slot for _, slot in term.slots}
        if finisher:
            self.fields |= set(finisher.outputs)
        if not any(p.endswith(term.name) for p in self.parts):
            self.parts.append(f"term:{term.name}")

    def finisher(self, phase: str, fin: tuple) -> None:
        if phase in self.finishers:
            raise ValueError(f"phase {phase} already has a finisher")
        self.finishers[phase] = fin
        self.fields |= set(fin.outputs)

    def include_self(self, phase: str) -> None:
        """Let the pass of ``phase`` visit j = i as well."""
        self.self_terms.add(phase)

    def add_update(self, phase: str, fn) -> None:
        self.updates[phase].append(fn)

    def add_kernel_consts(self, name: str, h: float) -> None:
        from sph.kernels import get_kernel

        self.consts[f"h:{name}"] = h
        self.consts[f"norm:{name}"] = get_kernel(name).norm(self.cfg.dim, h)

    def _bind_options(self, passes) -> None:
        """A pass parameter that no part set as a constant takes the scheme option of the
        same name (a part's own option included), so that a term's constants are bound by
        the names in its pair function's signature."""
        for _, p in passes:
            for name in p.param_names():
                if name not in self.consts and ":" not in name:
                    try:
                        value = self.cfg.value(name)
                    except AttributeError:
                        continue  # CompiledPass names what is missing
                    if isinstance(value, bool | int | float):
                        self.consts[name] = float(value)

    def _solver_passes(self) -> list:
        return [(name, Pass(name=f"solver_{name}", terms=tuple(terms), finisher=fin,
                            include_self=own, **self._loop_options()))
                for name, (terms, fin, own) in self.solver_terms.items()]

    def _loop_options(self) -> dict:
        """The scheme options that shape every pass's loop (not its sums' terms)."""
        c = self.cfg
        return dict(fastmath=c.fastmath, record=c.neighbour_record, skin=c.neighbour_skin,
                    relative=c.position_precision == "float32",
                    symmetric=c.pair_evaluation == "symmetric")

    def _fresh_acceleration(self) -> None:
        """The forces phase leaves a fresh acceleration for the post updates (gravity,
        colour tension) to add to: its pass writes it, and without a term in that pass
        (no viscosity, no surface tension, no pressure term) an update zeroes it."""
        if not self.terms["forces"]:
            self.updates["forces"].insert(0, lambda sim: sim.state.acc.fill(0.0))

    def build(self, cutoff: float, h_eff: float) -> Scheme:
        self._fresh_acceleration()
        passes = []
        for phase in PHASES:
            if self.terms[phase]:
                targets, sources = TARGETS.get(phase, ("fluid", "all"))
                p = Pass(
                    name=phase,
                    terms=tuple(self.terms[phase]),
                    targets=targets,
                    sources=sources,
                    finisher=self.finishers.get(phase),
                    include_self=phase in self.self_terms,
                    **self._loop_options(),
                )
                passes.append((phase, p))
        self.consts["cutoff"] = cutoff
        solvers = self._solver_passes()
        self._bind_options(passes + solvers)
        return Scheme(
            cfg=self.cfg,
            parts=list(self.parts),
            consts=dict(self.consts),
            passes=passes,
            updates={ph: list(fns) for ph, fns in self.updates.items()},
            constraints=list(self.constraints),
            inits=list(self.inits),
            dt_limits=list(self.dt_limits),
            fields=set(self.fields),
            integrator=self.integrator,
            cutoff=cutoff,
            h_eff=h_eff,
            solver_passes=solvers,
            log_columns=tuple(self.log_columns),
        )


@dataclass
class Scheme:
    """The parts of a built scheme, in the order one evaluation runs them."""

    cfg: SchemeConfig
    parts: list
    consts: dict
    passes: list
    updates: dict
    constraints: list
    inits: list
    dt_limits: list
    fields: set
    integrator: object
    cutoff: float
    h_eff: float
    solver_passes: list = field(default_factory=list)
    log_columns: tuple = ()  # the integrator's own per-step figures, after LOG_COLUMNS

    @property
    def name(self) -> str:
        return self.cfg.scheme

    @property
    def cell_ordered(self) -> bool:
        """Whether the passes need the particles in cell order whatever their number:
        symmetric pairs write into both particles, and out of cell order two threads'
        writes share cache lines."""
        return any(p.symmetric for _, p in self.passes + self.solver_passes)

    @property
    def reach(self) -> float:
        """The neighbour record's radius: the cut-off plus the Verlet skin."""
        return self.cutoff * (1.0 + self.cfg.neighbour_skin)

    def stages(self, dim: int) -> dict:
        """Callables ``stage(sim)`` for one evaluation, by phase, in phase order."""
        compiled = {ph: CompiledPass(p, dim, self.consts) for ph, p in self.passes}
        out = {}
        for phase in PHASES:
            fns = []
            if phase in compiled:
                cp = compiled[phase]
                fns.append(lambda sim, cp=cp: cp(sim.state, sim.cells, sim.nf))
            fns.extend(self.updates[phase])
            if fns:
                out[phase] = fns
        return out

    def solver_stages(self, dim: int) -> dict:
        """The compiled solver passes, by name: ``stage(state, cells, nf)``."""
        return {name: CompiledPass(p, dim, self.consts) for name, p in self.solver_passes}

    def describe(self) -> dict:
        c = self.cfg
        return {
            "scheme": c.scheme,
            "parts": self.parts,
            "h": self.h_eff,
            "cutoff": self.cutoff,
            "c0": math.sqrt(self.consts["b_tait"] * self.consts["gamma"] / self.consts["rho0"]),
            "dt_limits": [name for name, _ in self.dt_limits],
        }
