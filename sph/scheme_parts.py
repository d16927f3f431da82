"""The building blocks the schemes share: their constants, the density by summation or
continuity, the colour-field pass, gravity, viscosity, CSF surface tension, the
integrator, the step's limits and particle shifting. A scheme (a file of
:mod:`sph.schemes`) is a list of these and of registered parts."""

from __future__ import annotations

import math

import numpy as np

from sph.builder import SchemeBuilder
from sph.integrators import INTEGRATORS
from sph.kernels import get_kernel
from sph.terms import TERMS, curvature_band
from sph.terms import curvature as curvature_term
from sph.updates import (
    add_body_force,
    colour_tension,
    correct_density,
    drift,
    integrate_density,
    predict_density,
)


def common_consts(b: SchemeBuilder, b_tait: float, gamma: float, h: float) -> None:
    cfg = b.cfg
    g = tuple(cfg.gravity) + (0.0,) * (3 - cfg.dim)
    b.consts.update(
        rho0=cfg.rho0, b_tait=b_tait, gamma=gamma, inv_gamma=1.0 / gamma,
        gx=g[0], gy=g[1], gz=g[2], mu=cfg.nu * cfg.rho0, h=h, eta2=0.01 * h * h,
        sigma=cfg.sigma, normal_threshold=cfg.normal_threshold / h,
        free_slip=1.0 if cfg.wall_velocity == "free_slip" else 0.0,
        divide_by_rho_i=1.0 if cfg.pressure_form == "rho_i" else 0.0,
        mirror_walls=0.0,
    )


def summation(b: SchemeBuilder) -> None:
    b.add_term("density", TERMS.get("summation_density")(b.cfg))
    b.include_self("density")
    b.inits.append(calibrate_mass)


def continuity(b: SchemeBuilder, cfg, phase: str = "density") -> None:
    """Continuity density: the pass of ``phase`` sums drho, then rho advances by the
    step's dt (in ``density`` right after it; after the fused pass, in ``post``)."""
    b.add_term(phase, TERMS.get("continuity")(cfg))
    if phase != "density":
        predicted_density(b)
        return

    def advance(sim):
        integrate_density(sim.state.rho, sim.state.drho, sim.nf, sim.dt)

    b.add_update("density", advance)


def predicted_density(b: SchemeBuilder) -> None:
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


def colour_pass(b: SchemeBuilder) -> None:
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




def integrator(b: SchemeBuilder, solver: bool = False) -> None:
    """The scheme's integrator, from the option ``integrator``: one that iterates a
    pressure solve (``solves_pressure``) for a scheme that builds its solver passes
    (``solver``), one that does not otherwise."""
    name = b.cfg.integrator
    chosen = INTEGRATORS.get(name)
    if getattr(chosen, "solves_pressure", False) != solver:
        fits = [n for n in INTEGRATORS.names()
                if getattr(INTEGRATORS.get(n), "solves_pressure", False) == solver]
        raise ValueError(f"integrator must be one of {', '.join(fits)} for "
                         f"{b.cfg.scheme}, got {name!r}")
    b.integrator = chosen(b.cfg)
    b.parts.append(f"integrator:{name}")


def surface_tension(b: SchemeBuilder, h: float) -> None:
    """Surface tension where sigma > 0: CSF from the colour-field normals, their
    divergence and its free-surface band (Brackbill et al. 1992; Morris 2000), or
    Müller's colour-field force."""
    cfg = b.cfg
    if not (cfg.sigma > 0 and cfg.surface_tension != "none"):
        return
    colour_pass(b)
    if cfg.surface_tension != "csf":
        colour_update(b, h)
        return
    b.add_term("curvature", TERMS.get("curvature")(cfg))
    b.finisher("curvature", curvature_term.finisher(cfg))
    b.add_term("band", TERMS.get("curvature_band")(cfg))
    b.include_self("band")
    b.finisher("band", curvature_band.finisher(cfg))
    b.add_term("forces", TERMS.get("surface_tension_csf")(cfg))


def colour_update(b: SchemeBuilder, h: float) -> None:
    sigma, thr = b.cfg.sigma, b.cfg.normal_threshold / h

    def tension(sim):
        s = sim.state
        colour_tension(s.acc, s.nrm, s.curv, s.rho, sim.nf, sigma, thr)

    b.add_update("post", tension)
    b.parts.append("force:colour_tension")


def shifting(b: SchemeBuilder, h: float) -> None:
    """delta-plus-SPH particle shifting (:mod:`sph.terms.shifting`) after every drift,
    with C = CFL Ma (2h)^2 and W(dx) of the scheme's kernel: on the positions the drift
    left (the neighbours rebuilt when they are stale), each fluid particle moves by its
    shift and takes the velocity's correction and, with continuity density, the
    density's."""
    from sph.terms.shifting import FINISHER

    cfg, k = b.cfg, get_kernel(b.cfg.kernel)
    b.consts["shift_w0"] = float(k.impl.w(cfg.dx, h, k.norm(cfg.dim, h), cfg.dim))
    b.consts["shift_coef"] = cfg.cfl / cfg.c0_factor * (2.0 * h) ** 2
    b.add_solver_term("shifting", TERMS.get("shifting")(cfg), finisher=FINISHER,
                      include_self=True)
    continuity = cfg.density == "continuity"

    def shift(sim):
        s, nf = sim.state, sim.nf
        sim.update_neighbours()
        sim.solve("shifting")
        drift(s.x, s.shift, nf, 1.0, sim.cells.lo, sim.cells.box, sim.cells.periodic)
        s.v[:nf] += s.shift_v[:nf]
        if continuity:
            s.rho[:nf] += s.shift_rho[:nf]

    b.constraints.append(shift)

