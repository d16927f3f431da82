"""A scheme's options: :class:`SchemeConfig`, every option with its default, meaning,
allowed values and bound, the options the parts declare in their own modules, and
:func:`make_config`, which checks each value and names the field in its one-line error."""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields

from sph.registry import UnknownName, closest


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


def part_owners() -> dict:
    """{name: the module that declares it} of the options of :func:`part_options`."""
    from sph.terms import OWNERS

    out = dict(OWNERS)
    for registry in registries().values():
        out.update(registry.owners())
    return out


def unread_options(scheme: str, options: dict, parts: list) -> None:
    """A ``ValueError`` naming the first part option of ``options`` set away from its
    default whose part the built scheme does not use (``parts``: its ``kind:name``
    list), so that an option no part of the scheme reads is refused, not ignored."""
    from sph.terms import TERMS

    kinds = {"term": TERMS, **{k: r for k, r in registries().items() if k != "kernel"}}
    used = set()
    for part in parts:
        kind, _, name = part.partition(":")
        if kind in kinds:
            used.add(kinds[kind].module_of(name.split(" ")[0]))
    owners = part_owners()
    fields_of = part_options()
    for key, value in options.items():
        if key in owners and owners[key] not in used and value != fields_of[key].default:
            read = sorted(k for k, m in owners.items() if m in used)
            raise ValueError(f"option '{key}' belongs to the part {owners[key]}, which "
                             f"scheme {scheme} does not use with these options; the part "
                             f"options it reads here: {', '.join(read) or 'none'}")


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
