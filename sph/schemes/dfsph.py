"""``dfsph`` — divergence-free SPH (Bender & Koschier 2015, "Divergence-free smoothed
particle hydrodynamics", SCA; 2017, IEEE TVCG 23(3)), built from registered parts:

* summation density with the factor alpha_i (``dfsph_factor``), cubic spline kernel at
  h = dx (support 2 dx), the set-up of SPlisHSPlasH (Bender et al.);
* boundary particles of Akinci et al. (2012) (``walls:akinci``, shared with Müller's
  variants), their force eq. 10, with the volume of their lattice cell by default
  (``wall_volume=lattice``): the walls here are two layers on the fluid's own lattice,
  where eq. 4's volume 1 / sum_k W_bk (``wall_volume=akinci``) over-weights the layer
  next to the fluid. With it the fluid beside a flat wall starts above rho0, which an
  incompressible solver removes in one step as a push off the wall, and the dam break's
  residual height comes out too low (``--option wall_volume=akinci`` shows it);
* a divergence-free and a constant-density solver, each a Jacobi iteration to its
  tolerance (``density_tolerance``, default 0.01% of rho0 as in SPlisHSPlasH;
  ``divergence_tolerance``, 0.1%) over two solver passes, D rho / Dt (``continuity``) and
  the stiffness's acceleration (``dfsph_pressure``), the divergence solve without the
  particles of fewer than 20 neighbours in 3D (7 in 2D), as SPlisHSPlasH's; see
  :mod:`sph.integrators.dfsph`;
* Morris laminar viscosity, or artificial viscosity, chosen per case; CSF surface tension
  where sigma > 0; gravity;
* an adaptive step dt = cfl h / max(v_max, U) with cfl in (0, 1] (0.4 by default, on the
  flow speed, not on a speed of sound: there is none), capped by the viscous, force and
  capillary limits of the other schemes.

The pressure written for output is p_i = kappa_i rho_i, kappa_i the density solver's
total stiffness.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from sph.builder import SchemeBuilder
from sph.kernels import get_kernel, lattice_sum
from sph.scheme_parts import (
    common_consts,
    dt_limits,
    gravity,
    integrator,
    surface_tension,
    viscosity,
)
from sph.schemes import add_scheme
from sph.terms import TERMS, dfsph_factor
from sph.walls import WALLS

DFSPH_DEFAULTS = dict(kernel="cubic_spline", hdx=1.0, density="summation",
                      viscosity="laminar", walls="akinci", surface_tension="csf",
                      normal_threshold=0.3, integrator="dfsph", cfl=0.4,
                      wall_volume="lattice")
DEFICIENT_BELOW = {2: 7.0, 3: 20.0}  # SPlisHSPlasH's neighbour counts at a support of 2 dx
LOG_COLUMNS = ("density_iterations", "divergence_iterations")


def calibrate_lattice(sim) -> None:
    """Scale the fluid masses by the lattice sum (:func:`lattice_sum`), so that a particle
    inside the start lattice has its initial density under summation: an incompressible
    solver holds every particle at rho0, so the masses must give rho0 at the lattice the
    case set up. (The largest ratio of summed to given density, which the compressible
    schemes use, is set by the denser particles beside a wall and would let the column
    settle low.)"""
    cfg, nf = sim.scheme.cfg, sim.nf
    factor = lattice_sum(cfg.kernel, cfg.h, cfg.dx, cfg.dim)
    sim.state.m[:nf] /= factor
    sim.build_neighbours()
    sim.stage_of("density")(sim)


def warm_from_pressure(sim) -> None:
    """Start the density solver from the initial pressure: kappa = (p + p_b) / rho, p_b the
    background pressure (``background_pressure`` rho0 U^2) of a two-sided solve; where
    the solver keeps each stiffness >= 0 (``solver_clamp``), kappa = max(p, 0) / rho."""
    s, nf, cfg = sim.state, sim.nf, sim.scheme.cfg
    if cfg.value("solver_clamp"):
        p = np.maximum(s.p[:nf], 0.0)
    else:
        p = s.p[:nf] + cfg.value("background_pressure") * cfg.rho0 * cfg.U ** 2
    s.kappa_d[:nf] = p / s.rho[:nf]


@add_scheme("dfsph", DFSPH_DEFAULTS, engineering=True)
def dfsph(cfg):
    """Divergence-free SPH: summation density and alpha, Akinci boundary particles, a
    divergence-free and a constant-density Jacobi solver, CSF, step on the flow speed."""
    if not 0 < cfg.cfl <= 1:
        raise ValueError(f"cfl must lie in (0, 1] for dfsph, got {cfg.cfl!r}")
    if cfg.density != "summation":
        raise ValueError(f"density must be summation for dfsph, got {cfg.density!r}")
    if cfg.value("background_pressure") and cfg.value("solver_clamp"):
        raise ValueError("background_pressure needs solver_clamp=false for dfsph: a free "
                         "surface stays at zero pressure")
    cfg = replace(cfg, density_kernel=cfg.kernel, pressure_kernel=cfg.kernel,
                  viscosity_kernel=cfg.kernel)
    b = SchemeBuilder(cfg)
    h = cfg.h
    common_consts(b, 0.0, 1.0, h)
    # a two-sided solve's fluid fills its domain: it has no free surface to be deficient at
    deficient = cfg.value("divergence_deficiency") and cfg.value("solver_clamp")
    b.consts["min_neighbours"] = DEFICIENT_BELOW[cfg.dim] if deficient else 0.0
    b.add_kernel_consts(cfg.kernel, h)
    b.add_term("density", TERMS.get("dfsph_factor")(cfg))
    b.include_self("density")
    b.finisher("density", dfsph_factor.finisher(cfg))
    b.inits += [calibrate_lattice, warm_from_pressure]
    WALLS.get(cfg.walls)(b)
    surface_tension(b, h)
    viscous = viscosity(b)
    gravity(b)
    b.add_solver_term("drho", TERMS.get("continuity")(cfg))
    b.add_solver_term("pressure", TERMS.get("dfsph_pressure")(cfg))
    b.fields |= {"kappa", "kappa_d", "kappa_v"}
    integrator(b, solver=True)
    b.log_columns = LOG_COLUMNS
    U = cfg.U
    dt_limits(b, h, viscous, lambda vmax: max(vmax, U))
    return b.build(cutoff=get_kernel(cfg.kernel).support * h, h_eff=h)
