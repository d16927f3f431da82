"""Oscillation of a 2D drop (mode n = 2) under surface tension, in vacuum, no gravity.

Physics: capillary oscillation of a cylinder of liquid of radius R started as an
area-preserving ellipse of small amplitude eps (semi-axes R (1 + eps), R / (1 + eps)),
at rest, at the Laplace pressure sigma / R of the circle.
Reference: the 2D Rayleigh/Lamb frequency omega^2 = n (n^2 - 1) sigma / ((rho_in +
rho_out) R^3) with rho_out = 0, and the decay rate of the viscous normal mode
(:func:`.analytic.drop_normal_mode_2d`), 4.6% below Lamb's irrotational 2 n (n - 1) nu /
R^2 at this viscosity (nu / (omega R^2) = 0.004): the vorticity layer at the surface that
the irrotational estimate leaves out. The surface-tension coefficient is the physical sigma; no
model constant is fitted. A second, circular drop at rest measures the Laplace jump and
the spurious currents, the standard first check of a surface-tension model.
Units: R = rho = sigma = 1, so omega = sqrt(6) and the period is 2.565.
Set-up: the particles lie on concentric rings (:func:`sph.particles.disc_rings`) mapped
onto the ellipse by (x (1 + eps), y / (1 + eps)), which keeps each particle's area. A
lattice cut to an ellipse has a rim of steps one spacing high; their curvature noise is
of order 1/dx, which the CSF model turns into a force of order sigma / dx^2 on the rim;
the rings have no steps.
The drop at rest is a companion run (:func:`companions`), which every particle solver
runs with the main run's scheme. A peer whose surface tension is written for two phases
runs the drop in a surrounding fluid on the rings that continue the drop's
(:func:`surrounded`), scored against Lamb's period for that outer density.
Modelled: pressure, laminar viscosity, surface tension; no gravity, no walls, and no
density diffusion for wcsph: with Molteni's term the finest drops of the sweep diverge
within two periods, whatever its coefficient (the mechanism is not established).
Müller's scheme runs the drop with three choices of graphics practice, each needed
(measured at R/20; without any one of them it is compressed past the health bound
within 0.5 time units): CSF for the surface force (the colour field's eq. 19 pulls the
rim by 10.5 sigma / R at R/20, growing as 1 / h), continuity density (the summation
density's deficit reaches a support of 3 dx into the drop, 15% of R at R/20, where the
pressure then falls short of the Laplace jump) and the summed pressure pair (the
paper's mean (p_i + p_j) / 2 gives half the pressure gradient, so the Laplace jump would
need twice the pressure; :mod:`sph.terms.mean_pressure`).
The drop has no hydrostatic gradient and its flow Mach number is about 0.02.
Runtime: about 5 s with wcsph at the default dx = R/20 on 2 cores (both drops).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from cases.droplet_oscillation.analytic import drop_normal_mode_2d, drop_period_2d
from sph import Domain
from sph.particles import FLUID, OUTER, WALL, Particles, disc_rings
from validation import metrics as M
from validation.case import Companion, Gate, Metrics, Setup, scheme_options, split_metrics
from validation.params import require_non_negative, require_positive, require_resolution
from validation.probes import Series

NAME = "droplet_oscillation"
ORDER = 30  # place in lists and the report's navigation
FREE_SURFACE = True  # the page shows particle snapshots
SCALE = "R"  # the length resolutions are counted across
PRIMARY = "period_error"  # the error the convergence and cost charts use
METRICS = {
    "period_error": "|T_fit - T_ref| / T_ref from a damped-cosine fit of the x semi-axis",
    "decay_error": "|gamma_fit - gamma_ref| / gamma_ref, gamma_ref the viscous normal "
                   "mode's decay rate",
    "area_drift": "(sum m/rho at t_end - at t = 0) / at t = 0",
    "laplace_jump_error": "|dp - sigma / R| / (sigma / R) of a circular drop at rest, dp the "
                          "mean pressure inside r < R/2 minus outside r > 3R/2 (0 in "
                          "vacuum) at the end of its run",
    "spurious_speed": "the largest speed in that drop over its run, over sigma / mu",
    "fit_residual": "rms residual of the fit / fitted amplitude",
    "amplitude_error": "|fitted initial displacement A cos(phi) - eps R| / (eps R)",
}


PERIODS = 4  # inviscid periods run: a decay rate fitted to a few per cent (see score)


@dataclass(frozen=True)
class Params:
    R: float = 1.0
    rho0: float = 1.0
    sigma: float = 1.0
    nu: float = 0.01
    eps: float = 0.05
    dx: float = 0.05
    t_end: float = PERIODS * 2 * math.pi / math.sqrt(6.0)

    def check(self):
        require_positive(self, "R", "rho0", "sigma", "dx", "t_end")
        require_non_negative(self, "nu", "eps")
        require_resolution("R", self.R, self.dx, 8)


GATES = [
    Gate("period_error", 0.05,
         "period within 5% of the linear value of Rayleigh and Lamb (1932): the initial "
         "amplitude eps brings an O(eps^2) nonlinear shift of under 1%, and the fit over "
         "four periods resolves the period to better than 0.5%"),
    Gate("decay_error", 0.10,
         "the viscous damping of the mode within 10% of the normal mode's rate (Lamb's "
         "problem solved without the irrotational approximation): the drop starts at rest "
         "and the vorticity layer at its surface forms over the first periods (Prosperetti "
         "1980), which moves a rate fitted over four periods by a few per cent; a drop with "
         "no damping is 100% off, one with ten times the viscosity 900%"),
    Gate("fit_residual", 0.15,
         "the series must be a damped oscillation for its period to mean anything: the "
         "higher modes and rim noise of a drop that oscillates leave a residual well "
         "under 15% of the amplitude, a still or noisy series one of order 1"),
    Gate("amplitude_error", 0.2,
         "the fitted initial displacement must be the eps R the drop started with: "
         "20% allows for the faster modes the start also excites and for the decay the "
         "fit may misplace (Lamb's rate takes about 10% a period at this viscosity)"),
]


# Müller's method, graphics-grade: the period is what a viewer sees of a drop
GATES.append(Gate(
    "period_error", 0.10,
    "period within 10% of Rayleigh and Lamb's, graphics-grade: Müller's k = (3 U)^2 lets "
    "the density vary by about (U / c)^2 = 11%, ten times wcsph's, whose engineering "
    "gate is 5%", schemes=("muller",)))
MULLER = dict(surface_tension="csf", density="continuity", pressure_pair="sum")  # see above

WALL_RINGS = 3  # wall rings around a surrounding phase: a kernel support of 2.6 dx


def ellipse(p: Params, eps: float, rho_out: float = 0.0) -> Particles:
    """The drop at rest at the Laplace pressure sigma / R (its density is set from that
    pressure once the scheme is built, :func:`sph.eos.start_at_pressure`); each particle
    keeps its area, so the drop's is pi R^2. With ``rho_out`` > 0 the rings continue
    outside the drop as a surrounding fluid of that density at rest at p = 0, out to the
    box, the last ``WALL_RINGS`` of them wall particles; the same map makes them
    elliptic."""
    drop, _ = disc_rings(p.R, p.dx)
    rings = np.unique(np.round(np.hypot(drop[:, 0], drop[:, 1]), 9)).size  # the centre too
    dr = p.R / (rings - 0.5)  # the outer ring lies dr / 2 inside the rim
    last = int(3 * p.R / dr - 0.5) if rho_out > 0 else rings - 1  # the box's edge
    x, area = disc_rings(p.R, p.dx, last + 1 - rings)
    ring = np.rint(np.hypot(x[:, 0], x[:, 1]) / dr)
    x[:, 0] *= 1 + eps
    x[:, 1] /= 1 + eps
    kind = np.where(ring < rings, FLUID, np.where(ring > last - WALL_RINGS, WALL, OUTER))
    rho = np.where(kind == FLUID, p.rho0, rho_out)
    pressure = np.where(kind == FLUID, p.sigma / p.R, 0.0)
    return Particles(x=x, v=0.0, mass=rho * area, rho=rho, p=pressure, kind=kind)


def semi_axis(sim):
    """x semi-axis of the equivalent uniform ellipse, 2 sqrt(<(x - x_mean)^2>)."""
    x = sim.state.x[: sim.nf, 0]
    return float(2 * np.sqrt(np.mean((x - x.mean()) ** 2)))


def _opts(p: Params, scheme: str):
    common = dict(rho0=p.rho0, nu=p.nu, sigma=p.sigma, U=math.sqrt(p.sigma / (p.rho0 * p.R)),
                  walls="none")
    return scheme_options(scheme, common, {"wcsph": {"diffusion": "none"},  # see above
                                           "muller": MULLER})


def _domain(p: Params) -> Domain:
    L = 3 * p.R
    return Domain(lo=(-L, -L), hi=(L, L))


def surrounded(p: Params, scheme: str, rho_out: float, options: dict | None = None) -> Setup:
    """The set-up of :func:`setup` with the drop in a surrounding fluid of density
    ``rho_out`` (:func:`ellipse`), for a solver whose surface tension needs a second
    phase: the metrics then take Lamb's period with that density outside."""
    out = setup(p, scheme, options)
    out.particles = ellipse(p, p.eps, rho_out)
    out.notes["rho_out"] = rho_out
    return out


def probe_interval(p: Params) -> float:
    """A hundredth of the reference period."""
    return drop_period_2d(p.sigma, p.R, p.rho0, p.nu) / 100


def setup(p: Params, scheme: str, options: dict | None = None) -> Setup:
    period = drop_period_2d(p.sigma, p.R, p.rho0, p.nu)
    probe = Series("semi_axis", semi_axis, probe_interval(p))
    return Setup(particles=ellipse(p, p.eps), domain=_domain(p),
                 scheme_options=_opts(p, scheme), probes=[probe], start_at_pressure=True,
                 notes={"period_ref": period, "start": "concentric rings, Laplace pressure"})


STATIC_TIME = 1 / PERIODS  # the drop at rest runs for this fraction of t_end: one period


def pressure_jump(pressure, weights, r, R: float) -> float:
    """Mean pressure inside r < R/2 minus the mean outside r > 3R/2 (0 where nothing is
    outside: a drop in vacuum), each weighted by ``weights``: the Laplace jump, away from
    the interface."""
    pressure, weights, r = (np.asarray(v, float) for v in (pressure, weights, r))
    inside, outside = r < 0.5 * R, r > 1.5 * R
    mean_in = np.sum((weights * pressure)[inside]) / np.sum(weights[inside])
    mean_out = (np.sum((weights * pressure)[outside]) / np.sum(weights[outside])
                if np.any(outside) else 0.0)
    return float(mean_in - mean_out)


def static_metrics(p: Params, jump: float, max_speed: float) -> dict:
    """The standard first check of a surface-tension model (Popinet 2009): the Laplace
    jump against sigma / R, and the spurious speed as a capillary number, u mu / sigma."""
    laplace = p.sigma / p.R
    mu = p.rho0 * p.nu
    return {"laplace_jump_error": abs(jump - laplace) / laplace,
            "spurious_speed": max_speed * mu / p.sigma if mu > 0 else math.nan}


def companions(p: Params) -> dict:
    """The circular drop (eps = 0), built as any run of the case, run for
    ``STATIC_TIME`` of t_end with its largest speed sampled ten times a probe interval."""
    from dataclasses import replace

    fastest = Series("speed", lambda s: np.linalg.norm(s.state.v[: s.nf], axis=1).max(),
                     probe_interval(p) / 10)
    return {"at_rest": Companion(replace(p, eps=0.0), STATIC_TIME * p.t_end, [fastest])}


def _static_drop(p: Params, still) -> dict:
    """The Laplace jump and the spurious speed of the drop at rest (its companion run)."""
    if still.status != "ok":
        why = f"the drop at rest {still.status}: {still.reason}"
        return Metrics({"laplace_jump_error": math.nan, "spurious_speed": math.nan},
                       {"laplace_jump_error": why, "spurious_speed": why})
    state, nf = still.sim.state, still.sim.nf  # rows past nf: a surrounding phase
    r = np.linalg.norm(state.x - state.x[:nf].mean(axis=0), axis=1)
    jump = pressure_jump(state.p, state.m / state.rho, r, p.R)
    return static_metrics(p, jump, float(np.max(still.probes[0].as_arrays()[1])))


# an outer phase at most this fraction of the drop's density, with its kinematic viscosity,
# damps the mode by about that fraction of the drop's own damping: the decay is scored
# against the drop in vacuum
LIGHT_OUTSIDE = 0.01


def score(p: Params, t, a, area_drift: float, rho_out: float = 0.0) -> dict:
    """Period, decay and the fit's own quality of the semi-axis series, against the Lamb
    values (any solver). The fit starts from the series, not from the expected period."""
    fit = M.fit_damped_cosine(t, a)
    period_ref = drop_period_2d(p.sigma, p.R, p.rho0, p.nu, rho_out)
    light = rho_out <= LIGHT_OUTSIDE * p.rho0
    gamma_ref = (-drop_normal_mode_2d(p.sigma, p.R, p.rho0, p.nu).real
                 if light and p.nu > 0 else math.nan)
    eps_r = p.eps * p.R
    out = {
        "period": fit["period"],
        "period_ref": period_ref,
        "period_error": abs(fit["period"] - period_ref) / period_ref,
        "decay_rate": fit["decay_rate"],
        "decay_error": abs(fit["decay_rate"] - gamma_ref) / gamma_ref,
        "area_drift": float(area_drift),
        "fit_residual": fit["residual"],
        "amplitude_error": (abs(fit["initial_amplitude"] - eps_r) / eps_r if eps_r > 0
                            else math.nan),
    }
    fitted = ("period", "period_error", "decay_rate", "decay_error", "fit_residual",
              "amplitude_error")
    why = dict.fromkeys(fitted, fit["reason"]) if fit["reason"] else {}
    if gamma_ref != gamma_ref:
        why.setdefault("decay_error", "the reference decay is that of a viscous drop in "
                       f"vacuum, not in a fluid of {rho_out / p.rho0:g} times its density"
                       if p.nu > 0 else "an inviscid drop has no decay to compare")
    return Metrics(out, why)


def metrics(p: Params, sim, setup: Setup, companions: dict) -> dict:
    t, a = setup.probes[0].as_arrays()
    fluid = setup.particles.kind == FLUID
    area0 = float(np.sum(setup.particles.mass[fluid] / setup.particles.rho[fluid]))
    area = float(np.sum(sim.state.m[: sim.nf] / sim.state.rho[: sim.nf]))
    out = score(p, t, a, (area - area0) / area0, setup.notes.get("rho_out", 0.0))
    still = _static_drop(p, companions["at_rest"])
    (values, why), (more, more_why) = split_metrics(out), split_metrics(still)
    return Metrics({**values, **more}, {**why, **more_why})
