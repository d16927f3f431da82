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
from dataclasses import dataclass, field, fields

from sph.loops import CompiledPass, Pass
from sph.registry import UnknownName, closest

PHASES = ("density", "eos", "walls", "interface", "curvature", "band", "forces", "post")
TARGETS = {"walls": ("wall", "fluid")}


def option(default, doc: str, choices=None, lower: str = ""):
    """A scheme option: its default, a one-line meaning, the allowed values (``choices``:
    a tuple, or the name of a registry of parts, :data:`REGISTRIES`, whose names are then
    the values) and a bound (``lower``: ">0", ">=0" or "(0,1]")."""
    return field(default=default, metadata={"doc": doc, "choices": choices, "lower": lower})


@dataclass(frozen=True)
class SchemeConfig:
    """Every option of a scheme, with the physics it needs. Built by :func:`make_config`;
    a part's own options (``OPTIONS`` in its module, see :func:`part_options`) are in
    ``extra``."""

    scheme: str
    dim: int
    dx: float
    rho0: float = option(1000.0, "reference density", lower=">0")
    nu: float = option(0.0, "kinematic viscosity", lower=">=0")
    sigma: float = option(0.0, "surface tension coefficient", lower=">=0")
    gravity: tuple = option((), "body acceleration, one component per axis")
    U: float = option(1.0, "velocity scale of the scene; sets c0 = c0_factor U", lower=">0")
    kernel: str = option("wendland_c2", "smoothing kernel", "kernel")
    density_kernel: str = option("wendland_c2", "kernel of the density sum", "kernel")
    pressure_kernel: str = option("wendland_c2", "kernel of the pressure force", "kernel")
    viscosity_kernel: str = option("wendland_c2", "kernel of the viscous force", "kernel")
    hdx: float = option(1.3, "h / dx (for Mueller's kernels h is the support radius)",
                        lower=">0")
    c0_factor: float = option(10.0, "speed of sound over U", lower=">0")
    eos: str = option("tait", "equation of state (clamped: the linear law, p >= 0)", "eos")
    gamma: float = option(7.0, "Tait exponent", lower=">0")
    stiffness: float = option(0.0, "Mueller's k in p = k (rho - rho0); 0 means c0^2",
                              lower=">=0")
    density: str = option("continuity", "how density evolves", ("continuity", "summation"))
    diffusion: str = option("fourtakas", "delta-SPH density diffusion",
                            ("fourtakas", "molteni", "none"))
    delta: float = option(0.1, "delta-SPH coefficient", lower=">=0")
    viscosity: str = option("laminar", "viscous term",
                            ("laminar", "artificial", "muller", "none"))
    alpha: float = option(0.02, "artificial viscosity coefficient", lower=">=0")
    pressure_form: str = option("rho_j", "Mueller's pressure force divides by rho_j (the "
                                "paper) or by rho_i", ("rho_j", "rho_i"))
    walls: str = option("adami", "wall treatment", "walls")
    wall_velocity: str = option("no_slip", "wall condition on the tangential velocity",
                                ("no_slip", "free_slip"))
    wall_volume: str = option("akinci", "volume of a boundary particle: Akinci et al. "
                              "(2012), eq. 4, or its lattice cell's", ("akinci", "lattice"))
    wall_layers: int = option(0, "wall particle layers; 0 covers the kernel support",
                              lower=">=0")
    restitution: float = option(0.0, "normal restitution of reflecting walls", lower=">=0")
    wall_offset: float = option(0.5, "reflecting walls keep particles this many dx from a "
                                "face", lower=">=0")
    surface_tension: str = option("csf", "surface tension model, used where sigma > 0",
                                  ("csf", "colour", "none"))
    normal_threshold: float = option(0.1, "|n| h that marks an interface particle",
                                     lower=">=0")
    integrator: str = option("kdk", "time integrator", "integrator")
    dt: float = option(0.0, "fixed step; 0 means adaptive", lower=">=0")
    cfl: float = option(0.25, "acoustic CFL coefficient", lower=">0")
    visc_coef: float = option(0.125, "viscous step coefficient", lower=">0")
    force_coef: float = option(0.25, "force step coefficient", lower=">0")
    cap_coef: float = option(0.25, "capillary step coefficient", lower=">0")
    density_tolerance: float = option(1e-4, "implicit solvers: mean density error "
                                      "(rho* - rho0) / rho0 to iterate to", lower="(0,1]")
    divergence_tolerance: float = option(1e-3, "implicit solvers: mean density change "
                                         "dt |D rho / Dt| / rho0 to iterate to",
                                         lower="(0,1]")
    max_iterations: int = option(100, "implicit solvers: iteration cap per step",
                                 lower=">0")
    unconverged_fraction: float = option(0.1, "implicit solvers: share of steps that may "
                                         "end at the cap before the run is diverged",
                                         lower="(0,1]")
    fused_pass: bool = option(False, "continuity density: sum the density rate in the "
                              "force pass, from the pressure of the density before it")
    fastmath: bool = option(True, "LLVM fast-math without nnan/ninf in the pair loops")
    neighbour_record: bool = option(True, "one cell scan per evaluation for the fluid "
                                    "passes")
    neighbour_skin: float = option(0.0, "Verlet skin of the neighbour record, in cut-offs: "
                                   "the record reaches (1 + skin) cut-offs and is rebuilt "
                                   "once a particle has moved half the skin; 0 rebuilds it "
                                   "at every evaluation", lower=">=0")
    reorder_every: int = option(25, "steps between permutations of the particles into "
                                "cell order, for sets of 20,000 or more and for symmetric "
                                "pairs (0: never)", lower=">=0")
    reorder_tile: int = option(16, "at a reorder, order the particles by square tiles of "
                               "this many cells a side, tile by tile (0: cell row by cell "
                               "row)", lower=">=0")
    pair_evaluation: str = option("one_sided", "fluid passes: each target sums over all its "
                                  "neighbours, or each pair is evaluated once for both "
                                  "(cells coloured in slabs)", ("one_sided", "symmetric"))
    position_precision: str = option("float64", "positions the pair loops read: float64, "
                                     "or float32 offsets from each particle's cell",
                                     ("float64", "float32"))
    extra: dict = field(default_factory=dict)

    @property
    def h(self) -> float:
        return self.hdx * self.dx

    @property
    def c0(self) -> float:
        return self.c0_factor * self.U

    def value(self, name: str):
        """The option ``name``: a field, or a part's own option from ``extra``."""
        return self.extra[name] if name in self.extra else getattr(self, name)


FIXED = ("scheme", "dim", "dx", "extra")


def part_options() -> dict:
    """{name: dataclasses.Field} of the options that parts declare in their own module
    (``OPTIONS = {"name": option(...)}`` in a file of ``sph/terms``, or of a registry of
    :func:`registries`)."""
    from sph.terms import OPTIONS

    out = dict(OPTIONS)
    for registry in registries().values():
        for key, value in registry.options().items():
            if key in out:
                raise ValueError(f"option '{key}' is declared by two parts")
            out[key] = value
    return out


def all_options() -> dict:
    """{name: (default, metadata)} of every scheme option, the parts' own included."""
    out = {f.name: (f.default, f.metadata) for f in fields(SchemeConfig)
           if f.name not in FIXED}
    out.update({k: (f.default, f.metadata) for k, f in part_options().items()})
    return out


def registries() -> dict:
    """{name: registry} of the parts an option may name: its values are the registry's."""
    from sph.eos import EOS
    from sph.integrators import INTEGRATORS
    from sph.kernels import KERNELS
    from sph.walls import WALLS

    return {"kernel": KERNELS, "eos": EOS, "walls": WALLS, "integrator": INTEGRATORS}


def allowed_values(meta) -> tuple:
    """The values an option of metadata ``meta`` allows; () for any value."""
    allowed = meta.get("choices")
    if isinstance(allowed, str):
        return tuple(registries()[allowed].names())
    return tuple(allowed or ())


def _check_value(key: str, value, meta) -> None:
    allowed = allowed_values(meta)
    if allowed and value not in allowed:
        raise ValueError(f"{key} must be one of {', '.join(allowed)}; got {value!r}"
                         f"{closest(value, allowed)}")
    lower = meta.get("lower")
    if lower and isinstance(value, int | float):
        if not math.isfinite(value):
            raise ValueError(f"{key} must be a finite number, got {value!r}")
        if lower == "(0,1]" and not 0 < value <= 1:
            raise ValueError(f"{key} must lie in (0, 1], got {value!r}")
        if (lower == ">0" and not value > 0) or (lower == ">=0" and not value >= 0):
            raise ValueError(f"{key} must be {lower[:-1]} {lower[-1]}, got {value!r}")


def make_config(scheme: str, defaults: dict, options: dict) -> SchemeConfig:
    """Merge ``options`` over ``defaults`` and check every value; errors are one line and
    name the field, the value and what is allowed."""
    known = all_options()
    for key in options:
        if key not in known:
            raise UnknownName(f"unknown scheme option '{key}'{closest(key, known)}; "
                              f"allowed: {', '.join(sorted(known))}")
    values = {**defaults, **options, "scheme": scheme}
    for key, value in values.items():
        if key in known:
            _check_value(key, value, known[key][1])
    dim = int(values["dim"])
    g = tuple(float(a) for a in values.get("gravity") or (0.0,) * dim)
    if len(g) != dim:
        raise ValueError(f"gravity must have {dim} components, got {len(g)}")
    values["gravity"] = g
    parts = part_options()
    extra = {k: values.pop(k, f.default) for k, f in parts.items()}
    return SchemeConfig(**values, extra=extra)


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
