"""The two schemes, each a list of registered parts (``@add_scheme``, after Dedalus).

* ``wcsph``  — weakly-compressible SPH: Wendland C2, continuity density with delta-SPH
  diffusion, Tait EOS, momentum-conserving pressure gradient, Morris laminar viscosity,
  Adami dummy walls, free-surface CSF surface tension, kick-drift-kick with adaptive dt;
  its neighbour record has a Verlet skin of 0.1 cut-offs, which ``make bench`` finds
  faster at every thread count on the dam break, with the same sums to round-off.
* ``muller`` — Müller, Charypar & Gross (2003), as in the seed: poly6 summation density,
  p = k (rho - rho0), mean pressure with the spiky gradient, viscosity-kernel Laplacian,
  colour-field surface tension, reflecting walls, symplectic Euler with the adaptive
  step of the limits below (a fixed step when the option ``dt`` is set). Its defaults
  follow one rule, the same for every case: a support radius of 3 dx (about 28
  neighbours in 2D, pi 3^2, against about 21 in wcsph's Wendland support of 2.6 dx) and
  k = (3 U)^2, U the scene's velocity scale (sqrt(2 g H) for a collapsing column of
  height H, so k = 18 g H; sqrt(g H) for a column at rest; sqrt(sigma / (rho R)) for a
  drop of radius R): a Mach number of 1/3 and density variations of about
  (U / c)^2 = 11% (Monaghan 1994), a soft fluid that buys the large steps interactive
  use wants; wcsph's c0 = 10 U keeps them near 1%.

A term the physics does not need is not added: no viscosity when nu = 0, no surface
tension when sigma = 0, no body force when g = 0.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from sph.builder import SchemeBuilder, make_config
from sph.eos import EOS
from sph.integrators import INTEGRATORS
from sph.kernels import get_kernel
from sph.registry import Registry, UnknownName, closest
from sph.terms import TERMS, curvature_band
from sph.terms import curvature as curvature_term
from sph.updates import (
    add_body_force,
    colour_tension,
    correct_density,
    integrate_density,
    predict_density,
)
from sph.walls import WALLS

SCHEMES = Registry("scheme")

WCSPH_DEFAULTS = dict(kernel="wendland_c2", hdx=1.3, eos="tait", gamma=7.0,
                      density="continuity", diffusion="molteni", viscosity="laminar",
                      walls="adami", surface_tension="csf", normal_threshold=0.3,
                      integrator="kdk", neighbour_skin=0.1)
MULLER_DEFAULTS = dict(kernel="poly6", density_kernel="poly6", pressure_kernel="spiky",
                       viscosity_kernel="viscosity", hdx=3.0, c0_factor=3.0, eos="linear",
                       gamma=1.0,
                       density="summation", viscosity="muller", walls="reflect",
                       surface_tension="colour", integrator="symplectic_euler",
                       normal_threshold=1.0)
# the fixes graphics implementations apply to Müller's method, each a scheme option
MULLER_VARIANTS = {
    "plain": {},
    "clamped": {"eos": "clamped"},  # p = max(0, k (rho - rho0))
    "akinci": {"walls": "akinci"},  # Akinci et al. (2012) boundary particles
    "clamped+akinci": {"eos": "clamped", "walls": "akinci"},
}


def add_scheme(name: str, defaults: dict, variants: dict | None = None):
    """Register a scheme factory with its default options and its named variants (sets
    of options over the defaults; ``plain`` is the scheme as defined)."""
    def deco(fn):
        fn.defaults = defaults
        fn.variants = variants or {"plain": {}}
        return SCHEMES.add(name)(fn)

    return deco


def variant_options(scheme: str, name: str) -> dict:
    """The options of variant ``name`` of ``scheme``; a one-line error naming the allowed
    variants otherwise."""
    variants = SCHEMES.get(scheme).variants
    if name not in variants:
        raise UnknownName(f"variant of {scheme} must be one of {', '.join(variants)}; got "
                          f"{name!r}{closest(name, variants)}")
    return dict(variants[name])


def variant_of(scheme: str, options: dict | None) -> str:
    """The named variant of ``scheme`` that ``options`` select: the one whose options are
    exactly those of ``options`` among the keys any variant sets; ``plain`` when those
    keys are absent or at the scheme's defaults, ``custom`` otherwise."""
    variants = SCHEMES.get(scheme).variants
    options = options or {}
    keys = {k for v in variants.values() for k in v}
    chosen = {k: options[k] for k in keys if k in options}
    for name, opts in variants.items():
        if opts == chosen:
            return name
    defaults = SCHEMES.get(scheme).defaults
    if all(defaults.get(k) == v for k, v in chosen.items()):
        return "plain"
    return "custom"


def make_scheme(name: str, *, dim: int, dx: float, **options):
    """Build scheme ``name`` for a ``dim``-dimensional scene with spacing ``dx``."""
    factory = SCHEMES.get(name)
    cfg = make_config(name, {**factory.defaults, "dim": dim, "dx": dx}, options)
    return factory(cfg)


def common_consts(b: SchemeBuilder, b_tait: float, gamma: float, h: float) -> None:
    cfg = b.cfg
    g = tuple(cfg.gravity) + (0.0,) * (3 - cfg.dim)
    b.consts.update(
        rho0=cfg.rho0, b_tait=b_tait, gamma=gamma, inv_gamma=1.0 / gamma,
        gx=g[0], gy=g[1], gz=g[2], mu=cfg.nu * cfg.rho0, h=h, eta2=0.01 * h * h,
        sigma=cfg.sigma, normal_threshold=cfg.normal_threshold / h,
        free_slip=1.0 if cfg.wall_velocity == "free_slip" else 0.0,
        divide_by_rho_i=1.0 if cfg.pressure_form == "rho_i" else 0.0,
        mirror_walls=1.0 if cfg.walls == "akinci" else 0.0,
    )


def _summation(b: SchemeBuilder) -> None:
    b.add_term("density", TERMS.get("summation_density")(b.cfg))
    b.include_self("density")
    b.inits.append(calibrate_mass)


def _continuity(b: SchemeBuilder, cfg, phase: str = "density") -> None:
    """Continuity density: the pass of ``phase`` sums drho, then rho advances by the
    step's dt (in ``density`` right after it; after the fused pass, in ``post``)."""
    b.add_term(phase, TERMS.get("continuity")(cfg))
    if phase != "density":
        _predicted_density(b)
        return

    def advance(sim):
        integrate_density(sim.state.rho, sim.state.drho, sim.nf, sim.dt)

    b.add_update("density", advance)


def _predicted_density(b: SchemeBuilder) -> None:
    """For the fused pass, which sums drho and the forces in one traversal: before the EOS
    the density is predicted with the last rate, rho* = rho^n + dt drho^(n-1), so that the
    pressure of the pass is within O(dt^2) of the one of the new density; after the pass it
    is corrected to rho^(n+1) = rho^n + dt drho^n."""
    b.fields.add("drho_prev")

    def predict(sim):
        s = sim.state
        predict_density(s.rho, s.drho, s.drho_prev, sim.nf, sim.dt)

    def correct(sim):
        s = sim.state
        correct_density(s.rho, s.drho, s.drho_prev, sim.nf, sim.dt)

    b.add_update("eos", predict)
    b.add_update("post", correct)
    b.parts.append("update:predicted_density")


def calibrate_mass(sim) -> None:
    """Scale the masses so that summation density reproduces the initial densities where
    the kernel support is full: the kernel sum over a lattice is not exactly 1/dx^d. The
    factor is set by the particle whose summed density most exceeds its initial value."""
    s = sim.state
    given = s.rho[: sim.nf].copy()
    sim.build_neighbours()
    sim.stage_of("density")(sim)
    factor = float(np.max(s.rho[: sim.nf] / given))
    s.m[:] /= factor
    s.rho[:] /= factor


def _colour_pass(b: SchemeBuilder) -> None:
    b.add_term("interface", TERMS.get("colour_field")(b.cfg))
    b.include_self("interface")


def gravity(b: SchemeBuilder) -> None:
    import numpy as np

    g = np.array(b.cfg.gravity, dtype=float)
    if not np.any(g):
        return

    def body_force(sim):
        add_body_force(sim.state.acc, sim.nf, g)

    b.add_update("post", body_force)
    b.parts.append("force:gravity")


def dt_limits(b: SchemeBuilder, h: float, viscous: bool, speed) -> None:
    """The step's limits: ``cfl h / speed(v_max)`` (the signal speed: c0 + v_max for the
    compressible schemes, the flow speed for an incompressible one), and where they
    apply the viscous h^2 / nu, body-force sqrt(h / a_max) and capillary limits
    (Monaghan 1992; Morris et al. 1997; Brackbill et al. 1992)."""
    cfg = b.cfg
    b.dt_limits.append(("cfl", lambda vmax, amax: cfg.cfl * h / speed(vmax)))
    if viscous and cfg.nu > 0:
        b.dt_limits.append(("viscous", lambda vmax, amax: cfg.visc_coef * h * h / cfg.nu))
    b.dt_limits.append(
        ("force", lambda vmax, amax: cfg.force_coef * math.sqrt(h / amax) if amax > 0 else math.inf)
    )
    if cfg.sigma > 0:
        cap = cfg.cap_coef * math.sqrt(cfg.rho0 * h**3 / (2 * math.pi * cfg.sigma))
        b.dt_limits.append(("capillary", lambda vmax, amax: cap))


def viscosity(b: SchemeBuilder) -> bool:
    cfg = b.cfg
    if cfg.viscosity == "artificial":
        b.consts.update(alpha=cfg.alpha, c0=cfg.c0)
        b.add_term("forces", TERMS.get("artificial_viscosity")(cfg))
        return False
    if cfg.viscosity == "none" or cfg.nu <= 0:
        return False
    name = "laminar_viscosity" if cfg.viscosity == "laminar" else "muller_viscosity"
    b.add_term("forces", TERMS.get(name)(cfg))
    return True


@add_scheme("wcsph", WCSPH_DEFAULTS)
def wcsph(cfg):
    """Weakly-compressible SPH: Wendland C2, continuity density with delta-SPH diffusion,
    Tait EOS, Adami dummy walls, CSF surface tension, kick-drift-kick, adaptive step."""
    cfg = replace(cfg, density_kernel=cfg.kernel, pressure_kernel=cfg.kernel,
                  viscosity_kernel=cfg.kernel)
    b = SchemeBuilder(cfg)
    h, c0 = cfg.h, cfg.c0
    common_consts(b, cfg.rho0 * c0 * c0 / cfg.gamma, cfg.gamma, h)
    b.add_kernel_consts(cfg.kernel, h)
    if cfg.density == "continuity":
        phase = "forces" if cfg.fused_pass else "density"
        _continuity(b, cfg, phase)
        if cfg.diffusion != "none" and cfg.delta > 0:
            b.consts["delta_coef"] = cfg.delta * h * c0
            b.consts["hydrostatic"] = 1.0 if cfg.diffusion == "fourtakas" else 0.0
            b.add_term(phase, TERMS.get("density_diffusion")(cfg))
    else:
        _summation(b)
    EOS.get(cfg.eos)(b)
    WALLS.get(cfg.walls)(b)
    surface_tension(b, h)
    b.add_term("forces", TERMS.get("pressure_gradient")(cfg))
    viscous = viscosity(b)
    gravity(b)
    _integrator(b)
    dt_limits(b, h, viscous, lambda vmax: c0 + vmax)
    support = get_kernel(cfg.kernel).support * h
    return b.build(cutoff=support, h_eff=h)


def _integrator(b: SchemeBuilder) -> None:
    name = b.cfg.integrator
    if name == "dfsph":
        raise ValueError(f"integrator dfsph is the dfsph scheme's own; {b.cfg.scheme} "
                         "allows kdk or symplectic_euler")
    b.integrator = INTEGRATORS.get(name)()
    b.parts.append(f"integrator:{name}")


def surface_tension(b: SchemeBuilder, h: float) -> None:
    """Surface tension where sigma > 0: CSF from the colour-field normals, their
    divergence and its free-surface band (Brackbill et al. 1992; Morris 2000), or
    Müller's colour-field force."""
    cfg = b.cfg
    if not (cfg.sigma > 0 and cfg.surface_tension != "none"):
        return
    _colour_pass(b)
    if cfg.surface_tension != "csf":
        _colour_update(b, h)
        return
    b.add_term("curvature", TERMS.get("curvature")(cfg))
    b.finisher("curvature", curvature_term.finisher(cfg))
    b.add_term("band", TERMS.get("curvature_band")(cfg))
    b.include_self("band")
    b.finisher("band", curvature_band.finisher(cfg))
    b.add_term("forces", TERMS.get("surface_tension_csf")(cfg))


def _colour_update(b: SchemeBuilder, h: float) -> None:
    sigma, thr = b.cfg.sigma, b.cfg.normal_threshold / h

    def tension(sim):
        s = sim.state
        colour_tension(s.acc, s.nrm, s.curv, s.rho, sim.nf, sigma, thr)

    b.add_update("post", tension)
    b.parts.append("force:colour_tension")


@add_scheme("muller", MULLER_DEFAULTS, MULLER_VARIANTS)
def muller(cfg):
    """Mueller, Charypar & Gross (2003): poly6 summation density, p = k (rho - rho0), spiky
    mean pressure, viscosity-kernel Laplacian, colour-field tension, reflecting walls."""
    b = SchemeBuilder(cfg)
    h = cfg.h  # support radius, as in Müller et al. (2003)
    k = cfg.stiffness if cfg.stiffness > 0 else cfg.c0**2
    common_consts(b, k * cfg.rho0, 1.0, h)
    for name in {cfg.density_kernel, cfg.pressure_kernel, cfg.viscosity_kernel}:
        b.add_kernel_consts(name, h)
    if cfg.density == "summation":
        _summation(b)
    else:
        _continuity(b, replace(cfg, kernel=cfg.pressure_kernel))
    EOS.get(cfg.eos)(b)
    WALLS.get(cfg.walls)(b)
    if cfg.sigma > 0 and cfg.surface_tension != "none":
        _colour_pass(b)
        _colour_update(b, h)
    b.add_term("forces", TERMS.get("mean_pressure")(cfg))
    viscous = viscosity(b)
    gravity(b)
    _integrator(b)
    c = math.sqrt(k)
    dt_limits(b, 0.5 * h, viscous, lambda vmax: c + vmax)
    return b.build(cutoff=h, h_eff=0.5 * h)


def _register_more() -> None:
    from sph import scheme_dfsph  # noqa: F401


_register_more()
