"""Collapse of a water column of width a and height 2a onto a dry floor (n^2 = 2).

Physics: inertia-gravity surge over a dry bed, Martin & Moyce (1952). The column stands
against the left wall of a tank 6a long, long enough that the front does not reach the
far wall before T = t sqrt(2 g / a) = 3.3. Released at t = 0 (no gate).
References: Martin & Moyce (1952) surge front Z = x / a against T, and residual height
h / (2a) at the back wall against t sqrt(g / a) (``validation/reference``); Koshizuka &
Oka (1996) as an extra front series. The experiment's gate makes T < 1 unreliable, so
the front metrics use T >= 1.
Modelled: gravity, pressure, walls, Monaghan artificial viscosity (alpha = 0.02, the
usual dam-break value, standing in for the unresolved turbulent and wall-friction
dissipation); water's molecular viscosity and surface tension are negligible at this
scale (Re ~ 10^5, We ~ 10^3) and are not computed.
Runtime: about 25 s with wcsph at the default dx = a/25 on 2 cores.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sph import Domain
from sph.particles import block
from validation import metrics as M
from validation.case import Gate, Setup
from validation.geometry import with_walls
from validation.params import require_non_negative, require_positive, require_resolution
from validation.probes import Series
from validation.references import load_table

NAME = "dam_break"
ORDER = 40  # place in lists and the report's navigation
FREE_SURFACE = True  # the page shows particle snapshots
FRONT_TABLE = "martin_moyce_1952_front_n2-2_table"
HEIGHT_TABLE = "martin_moyce_1952_height_n2-2_table"
REFERENCES = (FRONT_TABLE, HEIGHT_TABLE,)  # the tables the case page cites
SCALE = "a"  # the length resolutions are counted across
PRIMARY = "front_mean_error"  # the error the convergence and cost charts use
METRICS = {
    "front_mean_error": "mean |Z - Z_MM| / Z_MM over Martin & Moyce points with T >= 1",
    "front_max_error": "max of the same",
    "height_mean_error": "mean |eta - eta_MM| / eta_MM of the residual height",
}


@dataclass(frozen=True)
class Params:
    a: float = 0.05715  # 2.25 in, the Martin & Moyce column of the tables
    rho0: float = 1000.0
    g: float = 9.81
    dx: float = 0.05715 / 25
    tank_length: float = 6.0  # in units of a
    alpha: float = 0.02
    T_end: float = 3.3
    t_end: float = 3.3 / math.sqrt(2 * 9.81 / 0.05715)

    def check(self):
        require_positive(self, "a", "rho0", "g", "dx", "t_end", "tank_length")
        require_non_negative(self, "alpha")
        require_resolution("a", self.a, self.dx, 6)


GATES = [
    Gate("front_mean_error", 0.05,
         "5% mean front error for T >= 1 against Martin & Moyce (1952): the scatter of "
         "the digitised data between their two columns is about 3%"),
]


def front(sim, dx):
    """Surge front: the largest x of fluid within two spacings of the floor, plus dx/2."""
    x = sim.state.x[: sim.nf]
    low = x[:, 1] < 2 * dx
    return float(x[low, 0].max() + 0.5 * dx) if np.any(low) else math.nan


def back_height(sim, dx):
    """Residual height: the highest fluid within two spacings of the back wall, plus dx/2."""
    x = sim.state.x[: sim.nf]
    back = x[:, 0] < 2 * dx
    return float(x[back, 1].max() + 0.5 * dx) if np.any(back) else 0.0


def column(scheme: str, dx: float, rho0: float, width: float, height: float, length: float,
           tank_h: float):
    """A water column against the left wall of an open tank."""
    lo, hi = (0.0, 0.0), (length, tank_h)
    water = block((0.0, 0.0), (width, height), dx, rho0)
    parts = with_walls(water, scheme, lo, hi, dx, rho0, [(0, -1), (0, 1), (1, -1)])
    return parts, Domain(lo=lo, hi=hi)


def setup(p: Params, scheme: str) -> Setup:
    parts, domain = column(scheme, p.dx, p.rho0, p.a, 2 * p.a, p.tank_length * p.a, 4 * p.a)
    U = math.sqrt(2 * p.g * 2 * p.a)
    dt_probe = 0.02 * math.sqrt(p.a / p.g)
    probes = [Series("front", lambda s: front(s, p.dx), dt_probe),
              Series("height", lambda s: back_height(s, p.dx), dt_probe)]
    opts = dict(rho0=p.rho0, gravity=(0.0, -p.g), U=U, nu=0.0)
    if scheme == "wcsph":
        opts.update(viscosity="artificial", alpha=p.alpha, diffusion="fourtakas")
    return Setup(particles=parts, domain=domain, scheme_options=opts, probes=probes,
                 notes={"U": U, "front_probe": "max x of fluid within 2 dx of the floor"})


def score(p: Params, t, xf, hb) -> dict:
    """Front and residual-height metrics from the probe series (any solver)."""
    t, xf, hb = (np.asarray(v, dtype=float) for v in (t, xf, hb))
    ref, _ = load_table(FRONT_TABLE)
    T = t * math.sqrt(2 * p.g / p.a)
    errors = M.compare_series(T, xf / p.a, ref["T"], ref["Z"], t_min=1.0)
    href, _ = load_table(HEIGHT_TABLE)
    herr = M.compare_series(t * math.sqrt(p.g / p.a), hb / (2 * p.a), href["tau"], href["eta"])
    nan = math.nan
    out = {
        "front_mean_error": float(errors.mean()) if errors.size else nan,
        "front_max_error": float(errors.max()) if errors.size else nan,
        "height_mean_error": float(herr.mean()) if herr.size else nan,
        "front_points": int(errors.size),
    }
    why = {}
    if not errors.size:
        why.update(dict.fromkeys(("front_mean_error", "front_max_error"),
                                 f"the series ends at T = {T[-1]:.3g}, before the first "
                                 "Martin & Moyce point with T >= 1"))
    if not herr.size:
        why["height_mean_error"] = "the series ends before the first Martin & Moyce point"
    return {**out, "_why": why} if why else out


def metrics(p: Params, sim, setup: Setup) -> dict:
    t, xf = setup.probes[0].as_arrays()
    _, hb = setup.probes[1].as_arrays()
    return score(p, t, xf, hb)
