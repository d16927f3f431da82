"""Still water of depth H in a tank under gravity, held until it settles.

Physics: hydrostatics, p = rho0 g (H - y). Nothing moves in the exact solution, so every
velocity is spurious and every pressure error is the method's.
Reference: the analytic hydrostatic pressure (:func:`.analytic.hydrostatic_pressure`).
Start: particles on a lattice with the hydrostatic density of the scheme's EOS, each with
the mass of its lattice cell at that density (rho dx^2), and a velocity damping
a_damp = -v / tau applied for t < t_damp (documented in ``notes``), then free evolution
to t_end. With ``start = "uniform"`` every particle starts at rho0 and zero pressure,
with mass rho0 dx^2: the column must then compress itself into the hydrostatic state by
the end of the damping, so that the pressure is the scheme's, not the start's. Every
particle solver runs that start too, beside the main run (a companion run), and both
are gated: a scheme that left the start's pressure in place would pass the hydrostatic
start alone. A grid solver solves for its pressure each step, so its start carries none.
Smoothing: wcsph at h/dx = 1.5 (:func:`validation.geometry.lattice_smoothing`). At the
scheme's default 1.3 the lattice's kernel-gradient moment is 0.974, so the pressure
gradient holding the water up must be 2.7% steeper, and once released the square lattice
rearranges; at 1.5 the moment is 0.997. Masses of rho0 dx^2 instead of rho dx^2 would
leave the column holding the density of the top at every depth, a steady pressure error.
Implicit solve: dfsph's Jacobi iteration needs more sweeps the deeper the column is in
particles (its slowest mode spans the depth). At H/60 the constant-density solve takes
123 iterations a step on average after the first 200 steps and up to 205 (828 in the
first steps from the start); at the cap of 100 that dfsph takes from SPlisHSPlasH the
run ends unconverged in 79% of its steps. The column runs dfsph with a cap of
``DFSPH_MAX_ITERATIONS``, which no level reaches after the start; the tolerance is
dfsph's own.
Modelled: gravity, pressure, walls, laminar viscosity of water; no surface tension.
Runtime: about 5 s with wcsph at the default dx on 2 cores (1,278 particles, 5,800 steps).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from cases.hydrostatic_column.analytic import hydrostatic_pressure
from sph import Domain
from sph.particles import block
from validation import metrics as M
from validation.case import Companion, Gate, Metrics, Setup, scheme_options
from validation.geometry import lattice_smoothing, with_walls
from validation.params import (
    InputError,
    require_non_negative,
    require_positive,
    require_resolution,
)
from validation.probes import AtTimes, Damping
from validation.probes import fluid as fluid_state

NAME = "hydrostatic_column"
STARTS = ("hydrostatic", "uniform")
ORDER = 10  # place in lists and the report's navigation
FREE_SURFACE = True  # the page shows particle snapshots
SCALE = "H"  # the length resolutions are counted across
PRIMARY = "pressure_l2"  # the error the convergence and cost charts use
METRICS = {
    "pressure_l2": "L2 pressure error / (rho0 g H), fluid below the free-surface band",
    "pressure_linf": "L-infinity pressure error / (rho0 g H), same particles",
    "max_speed": "max |v| / sqrt(g H) at t_end",
    "surface_drift": "(free-surface height at t_end - H) / H",
    "pressure_l2_damped": "pressure_l2 at the end of the damping, t = t_damp",
    "pressure_l2_uniform": "pressure_l2 at t_end of the same column started at rho0 and "
                           "zero pressure everywhere (start = uniform)",
}


@dataclass(frozen=True)
class Params:
    H: float = 1.0
    width: float = 1.0
    rho0: float = 1000.0
    g: float = 9.81
    nu: float = 1e-6
    dx: float = 1.0 / 30
    t_end: float = 2.0
    t_damp: float = 0.5
    damp_tau: float = 0.02
    hdx: float = 1.5  # wcsph h/dx (see the module docstring)
    start: str = "hydrostatic"  # or "uniform": rho0 everywhere, the scheme must settle it

    def check(self):
        if self.start not in STARTS:
            raise InputError(f"start must be one of {', '.join(STARTS)}; got {self.start!r}")
        require_positive(self, "H", "width", "rho0", "g", "dx", "t_end", "damp_tau", "hdx")
        require_non_negative(self, "nu", "t_damp")
        require_resolution("H", self.H, self.dx, 8)
        require_resolution("width", self.width, self.dx, 8)


GATES = [
    Gate("pressure_l2", 0.01,
         "1% of rho0 g H once settled: above the 0.3% kernel-moment error of the "
         "square lattice at h/dx = 1.5, and the accuracy an engineer expects of the "
         "pressure at rest before trusting a loads computation"),
    Gate("pressure_l2_uniform", 0.01,
         "the same 1% of rho0 g H from a start at rho0 and zero pressure: the scheme "
         "itself must build the hydrostatic pressure, as a tank filled in a scene must"),
    Gate("max_speed", 0.03,
         "a current u in still water of depth H is that of a long gravity wave of height "
         "u H / sqrt(g H) (linear shallow-water theory): 3% of sqrt(g H) allows no slosh "
         "or wave above 3% of the depth, under one particle spacing at H/30: water at "
         "rest must look at rest before a sloshing or impact scene is trusted to it"),
]


DFSPH_MAX_ITERATIONS = 1000  # above the 828 of H/60's start (see the docstring)


def setup(p: Params, scheme: str, options: dict | None = None) -> Setup:
    lo, hi = (0.0, 0.0), (p.width, p.H * 1.5)
    fluid = block((0.0, 0.0), (p.width, p.H), p.dx, p.rho0)
    U = math.sqrt(p.g * p.H)
    opts = scheme_options(scheme, dict(rho0=p.rho0, nu=p.nu, gravity=(0.0, -p.g), U=U,
                                       **lattice_smoothing(scheme, p.hdx)),
                          {"dfsph": {"max_iterations": DFSPH_MAX_ITERATIONS}})
    # the runner turns this pressure into each particle's density with the built scheme's
    # EOS, keeping its volume dx^2: its mass becomes rho dx^2, that of its lattice cell
    if p.start == "hydrostatic":
        fluid.p[:] = hydrostatic_pressure(fluid.x[:, 1], p.rho0, p.g, p.H)
    parts = with_walls(fluid, scheme, options, lo, hi, p.dx, p.rho0,
                       [(0, -1), (0, 1), (1, -1)])
    return Setup(
        particles=parts,
        domain=Domain(lo=lo, hi=hi),
        scheme_options=opts,
        start_at_pressure=True,
        probes=[Damping(p.damp_tau, p.t_damp),
                AtTimes("damped", fluid_state, [min(p.t_damp, p.t_end)])],
        notes={"start": f"{p.start} density; velocity damping tau = {p.damp_tau:g} s "
                        f"for t < {p.t_damp:g} s"},
    )


def surface_height(x, dx):
    """Mean over lattice columns of the highest particle, plus half a spacing."""
    cols = np.floor(x[:, 0] / dx).astype(int)
    tops = [x[cols == c, 1].max() for c in np.unique(cols)]
    return float(np.mean(tops) + 0.5 * dx)


def profiles(p: Params, sim, setup: Setup) -> dict:
    """Pressure p / (rho0 g H) against y / H at the end, averaged over each particle row."""
    s, nf = sim.state, sim.nf
    prof = M.binned_profile(s.x[:nf, 1] / p.H, s.p[:nf] / (p.rho0 * p.g * p.H), 0.0,
                            1.0 + p.dx / p.H, p.dx / p.H)
    return {"pressure": {"t": sim.t, **prof}}


def _pressure_errors(p: Params, x, pres, band: float) -> tuple:
    """(L2, L-infinity) of the pressure / (rho0 g H) below the free-surface band."""
    below = x[:, 1] < p.H - band
    exact = hydrostatic_pressure(x[below, 1], p.rho0, p.g, p.H)
    scale = p.rho0 * p.g * p.H
    return M.rel_l2(pres[below], exact, scale), M.rel_linf(pres[below], exact, scale)


def companions(p: Params) -> dict:
    """The column started at rho0 and zero pressure, run as the main run is (with its
    damping) to t_end."""
    return {"uniform": Companion(replace(p, start="uniform"), p.t_end)}


def _uniform(p: Params, run) -> Metrics:
    """pressure_l2 at the end of the uniform start's companion run."""
    if run.status != "ok":
        why = f"the column from the uniform start {run.status}: {run.reason}"
        return Metrics({"pressure_l2_uniform": math.nan}, {"pressure_l2_uniform": why})
    s, nf = run.sim.state, run.sim.nf
    return Metrics({"pressure_l2_uniform": _pressure_errors(p, s.x[:nf], s.p[:nf],
                                                            run.sim.scheme.cutoff)[0]})


def metrics(p: Params, sim, setup: Setup, companions: dict) -> dict:
    s, nf = sim.state, sim.nf
    x, pres = s.x[:nf], s.p[:nf]
    l2, linf = _pressure_errors(p, x, pres, sim.scheme.cutoff)
    damped = setup.probes[1].samples
    held = next(iter(damped.values()))[1] if damped else None
    uniform = _uniform(p, companions["uniform"])
    return Metrics({
        "pressure_l2": l2,
        "pressure_linf": linf,
        "pressure_l2_damped": (_pressure_errors(p, held["x"], held["p"], sim.scheme.cutoff)[0]
                               if held else math.nan),
        "max_speed": float(np.linalg.norm(s.v[:nf], axis=1).max() / math.sqrt(p.g * p.H)),
        "surface_drift": (surface_height(x, p.dx) - p.H) / p.H,
        **uniform,
    }, uniform.reasons)

