"""Collapse of a water column of width a and height 2a onto a dry floor (n^2 = 2).

Physics: inertia-gravity surge over a dry bed, Martin & Moyce (1952). The column stands
against the left wall of a tank 6a long, long enough that the front does not reach the
far wall before T = t sqrt(2 g / a) = 3.3. Released at t = 0 (no gate).
References: Martin & Moyce (1952) surge front Z = x / a against T, and residual height
h / (2a) at the back wall against t sqrt(g / a) (tables in this folder); Koshizuka &
Oka (1996) as a second front experiment; interFoam's finest mesh as the grid reference
of the same instant release. Both experiments opened a gate, which takes a few tens of
milliseconds: the measured fronts lag an instant release by a time offset (the page's
front_lag metrics), so the gates compare the front speed after the release, not the
position.
Front: one definition for every solver (:func:`band_front`), the largest x at which the
water fraction of the floor band 0 <= y <= a/10, averaged over its height, falls through
1/2: from the cells' volume fraction in a grid solver, from a kernel-summed colour field
of the particles in a particle solver. A tongue thinner than a/20 ahead of the surge, which
a finer mesh resolves and a coarser one smears, does not carry the front with it.
Modelled: gravity, pressure, walls, Monaghan artificial viscosity (alpha = 0.02, the
usual dam-break value, standing in for the unresolved turbulent dissipation); water's
molecular viscosity and surface tension are negligible at this scale (Re ~ 10^5,
We ~ 10^3) and are not computed. The walls are free-slip, for every solver: the wall
boundary layer, sqrt(nu t) ~ 0.3 mm at t = 0.1 s, is far thinner than any particle
spacing or cell here (the finest: 1.1 mm), so a no-slip condition would put the wall's
friction into one spacing, an artefact of the resolution. Measured: with no-slip walls
wcsph's artificial viscosity brakes the water sliding down the back wall and the residual
height errs far beyond its gate, and Gerris's front runs faster the finer its mesh.
Walls that never pull (wcsph): the back wall rises above the water that drains down
it, and the dummy walls' extrapolated pressure, p_w = (sum p_f W + g . sum rho_f x_wf W)
/ sum W (Adami et al. 2012), is negative on its particles above the surface. Left so, the
wall holds the last particles at its face against gravity: at a/50 they cross the face
and slide down at a fraction of the bulk's speed, and the highest-particle probe reads
them. A free surface at zero pressure cannot pull on a wall, so wcsph runs with
``wall_suction`` off, p_w = max(p_w, 0) (the clamp PySPH applies to these walls).
Runtime: about 25 s with wcsph at the default dx = a/25 on 2 cores.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from validation import metrics as M
from validation.case import Gate, Metrics, Setup, scheme_options
from validation.foam.read import grid_series, last_crossing
from validation.geometry import water_column
from validation.params import require_non_negative, require_positive, require_resolution
from validation.probes import Series, floor_band_fraction, probe_series
from validation.references import load_table

NAME = "dam_break"
ORDER = 40  # place in lists and the report's navigation
FREE_SURFACE = True  # the page shows particle snapshots
HERE = Path(__file__).resolve().parent
FRONT_TABLE = HERE / "martin_moyce_1952_front_n2-2_table.csv"
HEIGHT_TABLE = HERE / "martin_moyce_1952_height_n2-2_table.csv"
KO_TABLE = HERE / "koshizuka_oka_1996_front_experiment.csv"
REFERENCES = (FRONT_TABLE, HEIGHT_TABLE, KO_TABLE)  # the tables the case page cites
SCALE = "a"  # the length resolutions are counted across
PRIMARY = "front_vs_reference"  # the error the convergence and cost charts use
SPEED_WINDOW = (1.5, 3.0)  # T range of the fitted front speed
GRID_WINDOW = (0.5, 3.0)  # T range of the comparison with interFoam
METRICS = {
    "front_speed_error": "|dZ/dT - dZ/dT_MM| / dZ/dT_MM, both slopes fitted by least "
                         f"squares over {SPEED_WINDOW[0]} <= T <= {SPEED_WINDOW[1]}",
    "front_vs_reference": "mean |Z - Z_foam| / Z_foam over "
                          f"{GRID_WINDOW[0]} <= T <= {GRID_WINDOW[1]} against interFoam's "
                          "finest mesh",
    "front_mean_error": "mean |Z - Z_MM| / Z_MM over Martin & Moyce points with T >= 1",
    "front_lag_mm": "how much later Martin & Moyce reach each front position with T >= 1 "
                    "(mean, in T)",
    "front_ko_mean_error": "mean |Z - Z_KO| / Z_KO over Koshizuka & Oka points with T >= 1",
    "front_lag_ko": "the same lag against Koshizuka & Oka",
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
    t_end: float = 3.3 / math.sqrt(2 * 9.81 / 0.05715)

    def check(self):
        require_positive(self, "a", "rho0", "g", "dx", "t_end", "tank_length")
        require_non_negative(self, "alpha")
        require_resolution("a", self.a, self.dx, 6)


GATES = [
    Gate("front_speed_error", 0.05,
         "the front speed after the release, fitted over 1.5 <= T <= 3, which the opening "
         "of the experiment's gate shifts in time but does not change: Martin & Moyce's "
         "two columns (a = 2.25 in and 1.125 in) give speeds 3.3% apart"),
    Gate("front_vs_reference", 0.03,
         "the same instant release solved on a grid, interFoam's finest mesh "
         "(Navier-Stokes with VOF) over 0.5 <= T <= 3: a front that a converged grid "
         "solution and an SPH run place within 3% of the distance travelled agree to "
         "the spacing of the finest SPH run"),
    Gate("height_mean_error", 0.05,
         "5% mean error of the residual height against Martin & Moyce (1952), about the "
         "spread of their table"),
    # Müller's method, graphics-grade, in the variant it needs to run at every resolution
    Gate("unfinished", 0.0,
         "a graphics method is judged first on finishing the scene: Müller's method at its "
         "default rule (support 3 dx, k = (3 U)^2 = 18 g H) must reach the end at every "
         "resolution; with the linear law the deficit of summation density at the free "
         "surface is a tension that pairs particles up, so the clamped law "
         "p = max(0, k (rho - rho0)) of graphics implementations is the variant gated",
         schemes=("muller",), variant="clamped", every_level=True),
    Gate("front_speed_error", 0.10,
         "10% of Martin & Moyce's front speed, graphics-grade: k = 18 g H lets the density "
         "vary by about (U / c)^2 = 11%, ten times wcsph's, whose engineering gate is 5%",
         schemes=("muller",), variant="clamped"),
]


# wcsph's own choices for a surge over a dry floor: Monaghan's artificial viscosity
# (alpha), Fourtakas et al.'s hydrostatic-corrected diffusion, free-slip walls that never
# pull on the water (see the docstring)
WCSPH = dict(viscosity="artificial", diffusion="fourtakas", wall_velocity="free_slip",
             wall_suction=False)


FRONT_BAND = 0.1  # in a: the floor band whose water fraction marks the front
FRONT_ROWS = 8  # heights the band's fraction is averaged over, at (k + 1/2) band / rows


def band_heights(p: Params) -> np.ndarray:
    """The heights at which every solver samples the floor band's water fraction."""
    return (np.arange(FRONT_ROWS) + 0.5) * FRONT_BAND * p.a / FRONT_ROWS


def band_front(x, fraction) -> float:
    """The surge front, the same for every solver: the largest x at which the water
    fraction of the floor band 0 <= y <= a/10, averaged over its height, falls through
    1/2 (linear between samples). A tongue thinner than a/20 running ahead of the surge
    moves it by under a particle spacing; a lone particle or droplet does not move it."""
    return last_crossing(x, fraction)


def front(sim, p: Params) -> float:
    """The particles' front: :func:`band_front` of the kernel-summed water fraction of
    the band (:func:`validation.probes.floor_band_fraction`) every quarter spacing."""
    xs = np.arange(0.0, p.tank_length * p.a, 0.25 * p.dx)
    return band_front(xs, floor_band_fraction(sim, xs, FRONT_BAND * p.a, p.dx, FRONT_ROWS))


def back_height(sim, dx):
    """Residual height: the highest fluid within two spacings of the back wall, plus dx/2."""
    x = sim.state.x[: sim.nf]
    back = x[:, 0] < 2 * dx
    return float(x[back, 1].max() + 0.5 * dx) if np.any(back) else 0.0


def setup(p: Params, scheme: str, options: dict | None = None) -> Setup:
    parts, domain = water_column(scheme, options, p.dx, p.rho0, p.a, 2 * p.a,
                                 p.tank_length * p.a, 4 * p.a)
    U = math.sqrt(2 * p.g * 2 * p.a)
    dt_probe = 0.02 * math.sqrt(p.a / p.g)
    probes = [Series("front", lambda s: front(s, p), dt_probe),
              Series("height", lambda s: back_height(s, p.dx), dt_probe)]
    opts = scheme_options(scheme, dict(rho0=p.rho0, gravity=(0.0, -p.g), U=U, nu=0.0),
                          {"wcsph": dict(WCSPH, alpha=p.alpha)})
    return Setup(particles=parts, domain=domain, scheme_options=opts, probes=probes,
                 notes={"U": U, "front_probe": "where the water fraction of the floor band "
                                               "0 <= y <= a/10 falls through 1/2"})


def _lag_and_error(T, Z, table: str) -> tuple:
    ref, _ = load_table(table)
    errors = M.compare_series(T, Z, ref["T"], ref["Z"], t_min=1.0)
    mean = float(errors.mean()) if errors.size else math.nan
    return mean, M.time_lag(T, Z, ref["T"], ref["Z"], t_min=1.0), errors


def score_series(p: Params, series: dict, grid: dict | None = None) -> dict:
    """Front and residual-height metrics from the probe series of any solver; ``grid`` is
    the series of the grid reference (default: interFoam's finest committed mesh)."""
    t = np.asarray(series["front"]["t"], dtype=float)
    xf = np.asarray(series["front"]["y"], dtype=float)
    hb = np.asarray(series["height"]["y"], dtype=float)
    T, Z = t * math.sqrt(2 * p.g / p.a), xf / p.a
    mm, _ = load_table(FRONT_TABLE)
    speed_mm = M.window_slope(mm["T"], mm["Z"], *SPEED_WINDOW)
    mean_mm, lag_mm, errors = _lag_and_error(T, Z, FRONT_TABLE)
    mean_ko, lag_ko, _ = _lag_and_error(T, Z, KO_TABLE)
    href, _ = load_table(HEIGHT_TABLE)
    herr = M.compare_series(t * math.sqrt(p.g / p.a), hb / (2 * p.a), href["tau"], href["eta"])
    out = {
        "front_speed": M.window_slope(T, Z, *SPEED_WINDOW),
        "front_mean_error": mean_mm,
        "front_max_error": float(errors.max()) if errors.size else math.nan,
        "front_lag_mm": lag_mm,
        "front_ko_mean_error": mean_ko,
        "front_lag_ko": lag_ko,
        "height_mean_error": float(herr.mean()) if herr.size else math.nan,
        "front_points": int(errors.size),
    }
    out["front_speed_error"] = abs(out["front_speed"] - speed_mm) / speed_mm
    why = {}
    grid = grid if grid is not None else grid_series(NAME)
    if grid is None:
        out["front_vs_reference"] = math.nan
        why["front_vs_reference"] = "no interFoam result to compare with"
    else:
        tg = np.asarray(grid["front"]["t"], dtype=float) * math.sqrt(2 * p.g / p.a)
        zg = np.asarray(grid["front"]["y"], dtype=float) / p.a
        out["front_vs_reference"] = M.mean_gap(T, Z, tg, zg, *GRID_WINDOW)
    if T[-1] < SPEED_WINDOW[1]:
        out["front_speed"] = out["front_speed_error"] = math.nan
    if not errors.size:
        why.update(dict.fromkeys(("front_mean_error", "front_max_error"),
                                 f"the series ends at T = {T[-1]:.3g}, before the first "
                                 "Martin & Moyce point with T >= 1"))
    if not herr.size:
        why["height_mean_error"] = "the series ends before the first Martin & Moyce point"
    for key, value in out.items():
        if value != value and key not in why:
            why[key] = f"the series ends at T = {T[-1]:.3g}, before the window of this metric"
    return Metrics(out, why)


def metrics(p: Params, sim, setup: Setup) -> dict:
    return score_series(p, probe_series(setup.probes))
