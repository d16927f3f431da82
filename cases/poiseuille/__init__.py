"""Body-force-driven flow between two plates, periodic along the flow, started from rest.

Physics: viscous start-up of plane Poiseuille flow with the parameters of Morris, Fox &
Zhu (1997): plate gap L = 1e-3 m, nu = 1e-6 m^2/s, rho = 1000 kg/m^3, F = 1e-4 m/s^2, so
u_max = F L^2 / (8 nu) = 1.25e-5 m/s and Re = u_max L / nu = 0.0125.
Reference: the transient series solution (:func:`.analytic.poiseuille_velocity`).
Sound speed: c0 = 10 sqrt(F L), the body-force bound c^2 >= F L / delta with delta = 0.01
of Morris et al. (1997), sec. 2.3 (c0 = 10 u_max would let the density vary by far more
than 1%). Modelled: pressure, laminar viscosity, no-slip walls, periodic x, the body force;
no gravity across the channel and no free surface, so no surface tension.
Runtime: about 10 s with wcsph at the default dx = L/30 on 2 cores.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from cases.poiseuille.analytic import poiseuille_umax, poiseuille_velocity
from sph import Domain
from sph.particles import block
from validation import metrics as M
from validation.case import Gate, Metrics, Setup
from validation.geometry import lattice_smoothing, with_walls
from validation.params import InputError, require_positive, require_resolution
from validation.probes import AtTimes, fluid

NAME = "poiseuille"
ORDER = 20  # place in lists and the report's navigation
TIMES = (0.0225, 0.1125, 0.225, 1.0)
SCALE = "L"  # the length resolutions are counted across
PRIMARY = "u_l2_steady"  # the error the convergence and cost charts use
METRICS = {f"u_l2_t{t:g}": f"L2 velocity error / u_max at t = {t:g} s" for t in TIMES}
METRICS["u_l2_steady"] = "L2 error / u_max against the steady parabola at t_end"
METRICS["v_max_cross"] = "max |v_y| / u_max at t_end (should be 0)"


@dataclass(frozen=True)
class Params:
    L: float = 1e-3
    nu: float = 1e-6
    rho0: float = 1000.0
    F: float = 1e-4
    dx: float = 1e-3 / 30
    length_cells: int = 12  # periodic length in particle spacings
    hdx: float = 1.5  # wcsph h/dx: at 1.3 the lattice makes the viscous term 2.6% weak
    t_end: float = 1.5

    def check(self):
        require_positive(self, "L", "nu", "rho0", "F", "dx", "t_end")
        require_resolution("L", self.L, self.dx, 8)
        if self.length_cells < 8:
            raise InputError(f"length_cells must be >= 8, got {self.length_cells}")


GATES = [
    Gate("u_l2_steady", 0.02,
         "2% of u_max at steady state: Morris et al. (1997) report agreement within "
         "0.7% at a similar resolution, and the lattice's kernel moments add about 1%"),
]


def setup(p: Params, scheme: str, options: dict | None = None) -> Setup:
    length = p.length_cells * p.dx
    lo, hi = (0.0, 0.0), (length, p.L)
    fluid_block = block(lo, hi, p.dx, p.rho0)
    parts = with_walls(fluid_block, scheme, options, lo, hi, p.dx, p.rho0, [(1, -1), (1, 1)])
    umax = poiseuille_umax(p.F, p.nu, p.L)
    times = [t for t in TIMES if t <= p.t_end] + [p.t_end]
    return Setup(
        particles=parts,
        domain=Domain(lo=lo, hi=hi, periodic=(True, False)),
        scheme_options=dict(rho0=p.rho0, nu=p.nu, gravity=(p.F, 0.0), U=math.sqrt(p.F * p.L),
                            **lattice_smoothing(scheme, p.hdx)),
        probes=[AtTimes("profiles", fluid, times)],
        notes={"u_max": umax, "Re": umax * p.L / p.nu},
    )


def profiles(p: Params, sim, setup: Setup) -> dict:
    """u / u_max against y / L at each profile time and at the end, per particle row."""
    umax = poiseuille_umax(p.F, p.nu, p.L)
    out = {}
    for t, (t_hit, data) in sorted(setup.probes[0].samples.items()):
        prof = M.binned_profile(data["x"][:, 1] / p.L, data["v"][:, 0] / umax, 0.0, 1.0,
                                p.dx / p.L)
        out[f"u_t{t:g}"] = {"t": t_hit, **prof}
    return out


def metrics(p: Params, sim, setup: Setup) -> dict:
    umax = poiseuille_umax(p.F, p.nu, p.L)
    profiles = setup.probes[0].samples
    out = {}
    for t in TIMES:
        if t in profiles:
            t_hit, data = profiles[t]
            y, u = data["x"][:, 1], data["v"][:, 0]
            out[f"u_l2_t{t:g}"] = M.rel_l2(u, poiseuille_velocity(y, t_hit, p.F, p.nu, p.L), umax)
    why = {}
    left = start_up_left(p)
    if left > STEADY_SHARE * GATES[0].limit:
        out["u_l2_steady"] = math.nan
        why["u_l2_steady"] = (f"not steady at t_end = {p.t_end:g} s: the start-up's slowest "
                              f"mode still holds {left:.2g} of u_max")
    elif p.t_end in profiles:
        _, data = profiles[p.t_end]
        y, u = data["x"][:, 1], data["v"][:, 0]
        out["u_l2_steady"] = M.rel_l2(u, poiseuille_velocity(y, math.inf, p.F, p.nu, p.L), umax)
    else:
        out["u_l2_steady"] = math.nan
        why["u_l2_steady"] = "no profile at t_end"
    out["v_max_cross"] = float(np.abs(sim.state.v[: sim.nf, 1]).max() / umax)
    return Metrics(out, why)


STEADY_SHARE = 0.1  # the steady-state gate is judged where the start-up left is a tenth of it


def start_up_left(p: Params) -> float:
    """The slowest start-up mode's share of u_max at t_end, (32 / pi^3)
    exp(-pi^2 nu t_end / L^2) (Morris et al. 1997, eq. 21, its n = 0 term)."""
    return 32 / math.pi**3 * math.exp(-(math.pi**2) * p.nu * p.t_end / p.L**2)

