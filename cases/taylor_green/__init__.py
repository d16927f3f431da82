"""The decaying Taylor-Green vortex in a periodic square (Taylor & Green 1937).

Physics: u = -U e^(b t) cos(2 pi x / L) sin(2 pi y / L), v = U e^(b t) sin(2 pi x / L)
cos(2 pi y / L), b = -8 pi^2 nu / L^2, an exact solution of the Navier-Stokes equations
whose pressure, -rho U^2 e^(2 b t) (cos(4 pi x / L) + cos(4 pi y / L)) / 4, holds the
vortices' rotation (``analytic.py``). Re = U L / nu = 100 by default (``--set Re=...``):
the speed falls to e^(2 b) = 21% of U by t = 2 L / U. The particles start on a square
lattice with the exact velocity and pressure (the density from the pressure through the
scheme's equation of state).
Reference: the exact decay rate b of the largest speed and 2 b of the kinetic energy,
fitted over 0 <= t <= t_end, and the exact field at t_end.
Modelled: pressure and laminar viscosity (Morris et al. 1997 in wcsph and dfsph), no
walls, gravity or free surface; nothing in the flow needs artificial viscosity, and the
delta-SPH diffusion of wcsph acts on the density alone. dfsph holds its density
constraint two-sided (``solver_clamp`` off): the fluid fills the square, so an expanded
particle must be pulled back as a compressed one is pushed, at no background pressure
(with rho0 U^2 the kinetic energy decays 3.0 times the exact rate at L/50, 1.44 times
without). The same vortex is the first test of PySPH's ``taylor_green`` example and of
Adami et al. (2013).
Disorder: the vortex stretches the lattice along its stagnation lines; where the
pressure is negative (the vortex cores, at zero background pressure) a compressible
scheme's particles may cluster (the tensile instability). The spread of the nearest-
neighbour distance at the end measures how far the lattice has come apart.
Mach number: wcsph runs at c0 = ``C0_FACTOR`` U = 14 U (Ma = 0.07) here, not the 10 U of
the free-surface cases. Its ``shifting`` variant keeps the lattice ordered, and what is
left of its error in the kinetic energy's decay rate has two parts of opposite sign,
measured at L/25, L/50 and L/100: the weak compressibility slows the decay, by a
shortfall that grows as the spacing falls and shrinks with the Mach number (0.976, 0.984
and 0.998 of the exact rate at L/100 with c0 = 10, 14 and 20 U; not with the step, cfl
halved: 0.977, the kernel's reach, h/dx = 2: 0.978, or the density diffusion, off:
0.979), while the acoustic noise, which grows with c0 and with the spacing, speeds it
(at L/50: 0.987, 1.012 and 1.050 of the exact rate at c0 = 10, 14 and 20 U; 1.087 at 20
U without the density diffusion). At 14 U both stay under 2% from L/50 down: 1.040,
1.012 and 0.984 at L/25, L/50 and L/100 (at 10 U: 1.009, 0.987, 0.976). Plain wcsph
decays its kinetic energy 2.2 times too fast at L/50 (2.3 at 10 U), its particles
clustered.
PySPH's WCSPH with Lind's Fickian shifting and its velocity correction (its
``taylor_green`` example, c0 = 10 U) decays 2.0 times too fast at L/50.
Runtime: about 10 s with wcsph at the default dx = L/50 on 2 cores.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from sph import Domain
from sph.particles import block
from validation.case import Gate, Metrics, Setup, scheme_options
from validation.geometry import lattice_smoothing
from validation.params import require_positive, require_resolution
from validation.probes import Series, probe_series

from .analytic import decay_rate, pressure, velocity

NAME = "taylor_green"
ORDER = 25  # place in lists and the report's navigation
SCALE = "L"  # the length resolutions are counted across
PRIMARY = "decay_error"  # the error the convergence and cost charts use
FREE_SURFACE = False  # nothing to see in particle snapshots of a full square
SWEEP = (2.0, 1.0, 0.5)  # dx factors of the sweep: L/25, L/50 (gated), L/100
SWEEP_QUICK = (2.0, 1.5, 1.0)  # L/25 to L/50
C0_FACTOR = 14.0  # wcsph's c0 / U: the Mach number's two errors balanced (the docstring)
METRICS = {
    "decay_error": "|fitted decay rate of the largest speed - b| / |b|, b = -8 pi^2 / Re",
    "ke_decay_error": "|fitted decay rate of the kinetic energy - 2 b| / |2 b|",
    "decay_ratio": "fitted decay rate of the largest speed over b (1: exact; 2: twice as "
                   "fast)",
    "ke_decay_ratio": "fitted decay rate of the kinetic energy over 2 b",
    "velocity_l1": "sum |v - v_exact| / sum |v_exact| over the particles at t_end",
    "neighbour_spread": "standard deviation of the nearest-neighbour distance at t_end, "
                        "over dx (0 on the start lattice)",
}


@dataclass(frozen=True)
class Params:
    L: float = 1.0
    U: float = 1.0
    Re: float = 100.0
    rho0: float = 1.0
    dx: float = 1.0 / 50
    t_end: float = 2.0
    hdx: float = 1.5  # Wendland C2 h/dx: at 1.3 the lattice makes the Laplacian 2.6% weak

    @property
    def nu(self) -> float:
        return self.U * self.L / self.Re

    def check(self):
        require_positive(self, "L", "U", "Re", "rho0", "dx", "t_end", "hdx")
        require_resolution("L", self.L, self.dx, 8)


GATES = [
    Gate("decay_error", 0.05,
         "the exact rate b = -8 pi^2 / Re within 5%: the Morris Laplacian is second order "
         "on an ordered set of particles, and a vortex whose particles stay ordered decays "
         "at the viscous rate; a scheme that adds dissipation (artificial viscosity, "
         "particle noise) decays faster, one with none decays at zero"),
    Gate("ke_decay_error", 0.05,
         "the kinetic energy's exact rate 2 b within 5%, the same budget as the largest "
         "speed: the energy is the whole field's, not one particle's"),
    Gate("velocity_l1", 0.05,
         "the field at t_end within 5% of the exact one in L1: an error in the rate "
         "alone of 5% over b t_end = -1.6 leaves an amplitude error of 8%, so this bounds "
         "the shape of the vortices too"),
]


def max_speed(sim) -> float:
    v = sim.state.v[: sim.nf]
    return float(np.sqrt(np.max(np.sum(v * v, axis=1))))


def kinetic_energy(sim) -> float:
    s, nf = sim.state, sim.nf
    return float(0.5 * np.sum(s.m[:nf] * np.sum(s.v[:nf] ** 2, axis=1)))


def setup(p: Params, scheme: str, options: dict | None = None) -> Setup:
    fluid = block((0.0, 0.0), (p.L, p.L), p.dx, p.rho0)
    x, y = fluid.x[:, 0], fluid.x[:, 1]
    fluid.v[:] = velocity(x, y, 0.0, p.U, p.nu, p.L)
    fluid.p[:] = pressure(x, y, 0.0, p.U, p.nu, p.L, p.rho0)
    interval = p.t_end / 40
    opts = scheme_options(scheme, dict(rho0=p.rho0, nu=p.nu, U=p.U, walls="none"),
                          {"wcsph": dict(viscosity="laminar", c0_factor=C0_FACTOR,
                                         **lattice_smoothing(scheme, p.hdx)),
                           "dfsph": dict(solver_clamp=False)})
    return Setup(particles=fluid,
                 domain=Domain(lo=(0.0, 0.0), hi=(p.L, p.L), periodic=(True, True)),
                 scheme_options=opts,
                 probes=[Series("max_speed", max_speed, interval),
                         Series("kinetic_energy", kinetic_energy, interval)],
                 notes={"Re": p.Re, "b": decay_rate(p.nu, p.L)},
                 start_at_pressure=True)


def fitted_rate(t, y) -> float:
    """The slope of ln y against t, least squares over every sample with y > 0."""
    t, y = np.asarray(t, dtype=float), np.asarray(y, dtype=float)
    keep = np.isfinite(y) & (y > 0)
    return float(np.polyfit(t[keep], np.log(y[keep]), 1)[0]) if keep.sum() >= 3 else math.nan


def score_series(p: Params, series: dict, grid: dict | None = None) -> Metrics:
    """The decay-rate errors of the largest speed and of the kinetic energy, from the
    series of any solver, fitted over the whole run."""
    b = decay_rate(p.nu, p.L)
    out, why = {}, {}
    for key, name, exact in (("decay", "max_speed", b), ("ke_decay", "kinetic_energy", 2 * b)):
        s = series.get(name) or {}
        t, y = s.get("t", []), s.get("y", [])
        rate = fitted_rate(t, y) if len(t) >= 3 else math.nan
        if math.isfinite(rate) and t[-1] < 0.5 * p.t_end:
            rate, why[f"{key}_error"] = math.nan, (f"the series ends at t = {t[-1]:.3g}, "
                                                   "before half of t_end")
        elif not math.isfinite(rate):
            why[f"{key}_error"] = f"fewer than three positive samples of {name} to fit to"
        out[f"{key}_error"] = abs(rate - exact) / abs(exact)
        out[f"{key}_ratio"] = rate / exact
        if f"{key}_error" in why:
            why[f"{key}_ratio"] = why[f"{key}_error"]
    return Metrics(out, why)


def velocity_l1(p: Params, x, v, t: float) -> float:
    """sum |v - v_exact| / sum |v_exact| over the points x with velocities v at time t."""
    exact = velocity(x[:, 0], x[:, 1], t, p.U, p.nu, p.L)
    return float(np.sum(np.linalg.norm(v - exact, axis=1)) /
                 np.sum(np.linalg.norm(exact, axis=1)))


def neighbour_spread(p: Params, x, dx: float) -> float:
    """The standard deviation of each point's distance to its nearest neighbour in the
    periodic square, over dx."""
    tree = cKDTree(np.mod(x, p.L), boxsize=p.L)
    d, _ = tree.query(np.mod(x, p.L), k=2)
    return float(np.std(d[:, 1]) / dx)


def grid_metrics(p: Params, series: dict, xy, v, t: float) -> Metrics:
    """A grid solver's metrics: the decays from its series, the L1 error of its cell
    velocities v at the centres xy at t; a grid has no particles to spread."""
    out = score_series(p, series)
    out["velocity_l1"] = velocity_l1(p, xy, v, t)
    out["neighbour_spread"] = math.nan
    out.reasons["neighbour_spread"] = "a grid has no particles"
    return out


def metrics(p: Params, sim, setup: Setup) -> Metrics:
    out = score_series(p, probe_series(setup.probes))
    s, nf = sim.state, sim.nf
    out["velocity_l1"] = velocity_l1(p, s.x[:nf], s.v[:nf], sim.t)
    out["neighbour_spread"] = neighbour_spread(p, s.x[:nf], p.dx)
    return out
