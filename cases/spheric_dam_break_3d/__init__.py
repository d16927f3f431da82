"""SPHERIC benchmark Test 2: a dam break onto a box, in three dimensions (the MARIN
experiment of Kleefsman et al. 2005).

Physics: 0.55 m of water, 1.228 m long, fills the far end of a tank 3.22 x 1 x 1 m and
is released at t = 0 when its door is pulled up. The surge crosses the dry floor at about
2 sqrt(g d), hits a box 0.161 x 0.403 x 0.161 m near the downstream wall at 0.4 s, runs
up that wall, and returns as a wave that reaches the reservoir again near 2.7 s.
Reference: the experiment's series (``spheric_test2_kleefsman_2005.csv``, as
distributed with the SPHERIC test-case description): the water-column height at four
gauges, H1-H3 in the tank and H4 in the reservoir, and the pressure at eight sensors on
the box, P1-P4 up its face towards the water and P5-P8 along its top, about every 1 ms.
Probes: a gauge reads the wet length of its vertical line (the particles' kernel-summed
water fraction, :mod:`validation.probes3d`); a sensor reads the mean pressure over its
face. The description gives no face size: a 9 mm disc is assumed, and at these spacings
the Shepard average within 2 dx sets the probe's reach, not the face. Every probe is
sampled at the experiment's 1 kHz.
Walls: the tank's five faces and the box are walls for every solver; the SPH tank is
1.5 m high (the experiment's is 1 m with an open roof), so that the run-up on the
downstream wall, which spills over nothing here, stays in the domain. The SPH schemes
lay wall particles in the box (Müller's method takes Akinci et al.'s boundary particles:
its reflecting walls are the domain's faces only).
Modelled: gravity, pressure, walls, Monaghan artificial viscosity (alpha = 0.02) for
wcsph, as the two-dimensional dam break; water's viscosity and surface tension are
negligible at this scale (Re ~ 10^6) and are not computed; the door's lift is not
modelled (an instant release), nor the air.
Gauges H1 and H3: the distributed series labelled H1 and H3 are read as each other's
gauge (``scene.COLUMNS``): at the description's positions the one labelled H3 stays dry
until 0.9 s, after the surge has passed it and hit the box, in interFoam and in every SPH
scheme here alike.
Levels: the SPH sweep is dx = 0.1, 0.075, 0.05 and 0.025 m (5.5 to 22 particles over the
depth, a factor of 4); a run at 0.025 m (125,000 particles, 43,000 of them water) costs 16
times one at 0.05 m or more (8 times the water, twice the steps), so it is beyond the main
job (``validation.budget``) and runs in ``make validate FULL=1
CASES=spheric_dam_break_3d``. interFoam's 6, 8 and 12 cells over the depth (its impact
time errs 16%, 6.3% and 3.0% at 4, 8 and 12 cells), Gerris's levels 3 and 4 (4.4 and 8.8
cells over the depth; level 5 would take about two hours, see ``gerris.py``).
Runtime: about 30 s with wcsph at the default dx = 0.1 m (5.5 particles over the depth,
6,900 particles with the walls, 3,600 steps) on 2 cores; dx = 0.05 m is 27,000 particles
and 7,100 steps; interFoam takes 7 minutes at 12 cells over the depth on one core,
Gerris 6 minutes at level 4.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from sph import Domain
from sph.particles import Particles
from validation.case import Gate, Metrics, Setup, scheme_options
from validation.geometry import support_layers, wall_particles
from validation.metrics import first_crossing
from validation.params import require_positive, require_resolution
from validation.probes import probe_series
from validation.references import load_table

from . import scene

NAME = "spheric_dam_break_3d"
ORDER = 60  # after the two-dimensional dam breaks in lists
TABLE = Path(__file__).resolve().with_name("spheric_test2_kleefsman_2005.csv")
REFERENCES = (TABLE,)
SCALE = "depth"  # resolutions are counted over the water's depth
SWEEP = (1.0, 0.75, 0.5, 0.25)  # dx = 0.1 (gated), 0.075, 0.05, 0.025 m
SWEEP_QUICK = (1.0,)  # one coarse level, dx = 0.1 m
PRIMARY = "h4_error"
TANK_TOP = 1.5  # m: the SPH tank's walls (see above)
# wcsph's choices, as for the two-dimensional dam break: Monaghan's artificial viscosity,
# Fourtakas et al.'s diffusion, free-slip walls that never pull on the water
WCSPH = dict(viscosity="artificial", diffusion="fourtakas", wall_velocity="free_slip",
             wall_suction=False)
MULLER = dict(walls="akinci")  # the box needs wall particles
FACES = [(0, -1), (0, 1), (1, -1), (1, 1), (2, -1)]  # the walls: all but the roof
EARLY = (0.0, 2.0)  # s: the gauges' window before the flow turns chaotic
LOAD = (0.5, 1.5)  # s: P1's window after the impact, while the run-up loads the box
IMPACT_PA = 2000.0  # the P1 pressure whose first crossing marks the impact
FIRST_PEAK = (0.0, 0.6)  # s: the window of the impact peak at P1
RETURN = (1.5, 3.2)  # s: the window in which the return wave reaches H4
RETURN_RISE = 0.05  # m: H4's rise above its lowest level in RETURN that marks the wave
# the first peaks of a dam-break surge scatter between identical repetitions from 0.82 to
# 1.43 times their median (2.5% and 97.5% percentiles over 100 runs at P1, Lobovsky et
# al. 2014, Table 2); the same relative band is put about this experiment's single peak
PEAK_BAND = (0.82, 1.43)
GAUGE_NAMES = tuple(scene.GAUGES)
SENSOR_NAMES = tuple(scene.sensors())

METRICS = {
    **{f"{g.lower()}_error": f"mean |{g} - {g}_exp| over {EARLY[0]:g} <= t <= {EARLY[1]:g} s, "
                             "over the initial depth" for g in GAUGE_NAMES},
    "h4_return_time_error": f"|t_ret - t_ret,exp| / t_ret,exp, t_ret the first time H4 rises "
                            f"{RETURN_RISE:g} m above its lowest level in {RETURN} s",
    "p1_impact_time_error": f"|t_imp - t_imp,exp| / t_imp,exp, t_imp the first time P1 "
                            f"reaches {IMPACT_PA:g} Pa",
    "p1_peak_in_band": f"|P1 peak - measured peak| over the distance to the edge of the band "
                       f"{PEAK_BAND} times the measured peak, on the peak's side, for t in "
                       f"{FIRST_PEAK} s: at most 1 inside",
    "p1_load_error": f"|mean P1 - mean P1_exp| / mean P1_exp over {LOAD[0]:g} <= t <= "
                     f"{LOAD[1]:g} s",
}
GATES = [
    Gate("h4_error", 0.05,
         "5% of the depth, 27 mm, over the first 2 s: the reservoir's level falls by 0.4 m "
         "in that time as the water drains at the shallow-water speed; an error of the "
         "front speed of 5% moves the level by about that much"),
    Gate("h2_error", 0.05,
         "5% of the depth, 27 mm, over the first 2 s: the surge's depth at H2, 0.1 to "
         "0.3 m, set by the mass flux through the door's section"),
    Gate("p1_impact_time_error", 0.05,
         "5% of the impact time, 20 ms: the front crosses the 1.17 m to the box at about "
         "3 m/s, so a front 5% slow or fast arrives that much late or early"),
    Gate("h4_return_time_error", 0.05,
         "5% of the return wave's arrival, 0.13 s: the wave reflected from the downstream "
         "wall crosses the tank twice at the shallow-water speed sqrt(g h)"),
]


@dataclass(frozen=True)
class Params:
    depth: float = 0.55
    rho0: float = 1000.0
    g: float = 9.81
    dx: float = 0.1
    alpha: float = 0.02
    sensor_d: float = 0.009  # assumed (see above)
    sample_hz: float = 1000.0  # the experiment's rate
    t_end: float = 3.2

    def check(self):
        require_positive(self, "depth", "rho0", "g", "dx", "sensor_d", "sample_hz", "t_end")
        require_resolution("depth", self.depth, self.dx, 4)


def setup(p: Params, scheme: str, options: dict | None = None) -> Setup:
    lo, hi = (0.0, 0.0, 0.0), (*scene.TANK[:2], TANK_TOP)
    wlo, whi = scene.WATER
    water = scene.filled(wlo, (*whi[:2], p.depth), p.dx, p.rho0)
    opts = scheme_options(scheme, dict(rho0=p.rho0, gravity=(0.0, 0.0, -p.g),
                                       U=math.sqrt(2 * p.g * p.depth), nu=0.0),
                          {"wcsph": dict(WCSPH, alpha=p.alpha), "muller": MULLER})
    walled = {**opts, **(options or {})}
    parts = [water, scene.box_particles(p.dx, p.rho0)]
    if wall_particles(scheme, walled):
        parts.insert(1, scene.tank_walls(lo, hi, p.dx, support_layers(scheme, walled),
                                         p.rho0, FACES))
    parts = Particles.concat(*parts)
    return Setup(particles=parts, domain=Domain(lo=lo, hi=hi), scheme_options=opts,
                 probes=scene.probes(p.dx, TANK_TOP, p.sensor_d, 1.0 / p.sample_hz),
                 notes={"box": scene.BOX, "gauges": scene.GAUGES, "sensors": scene.sensors()})


def reference() -> dict:
    """{probe: (t, values)} of the experiment (its gauges' columns as
    :data:`scene.COLUMNS` reads them)."""
    table, _ = load_table(TABLE)
    t = np.asarray(table["t_s"], float)
    return {**{g: (t, np.asarray(table[scene.COLUMNS[g]], float)) for g in GAUGE_NAMES},
            **{s: (t, np.asarray(table[f"{s}_Pa"], float)) for s in SENSOR_NAMES}}


def window_error(t, y, t_ref, y_ref, window) -> float:
    """mean |y - y_ref| over the reference's samples in ``window``, the series
    interpolated to them; NaN when the series does not cover the window."""
    t, y = np.asarray(t, float), np.asarray(y, float)
    if not t.size or t[-1] < window[1] - 1e-9:
        return math.nan
    inside = (t_ref >= window[0]) & (t_ref <= window[1])
    return float(np.mean(np.abs(np.interp(t_ref[inside], t, y) - y_ref[inside])))


def window_mean(t, y, window) -> float:
    """The mean of the samples in ``window``; NaN when the series does not cover it."""
    t, y = np.asarray(t, float), np.asarray(y, float)
    if not t.size or t[-1] < window[1] - 1e-9:
        return math.nan
    return float(np.mean(y[(t >= window[0]) & (t <= window[1])]))


def return_time(t, h) -> float:
    """The first time in ``RETURN`` that H4 rises ``RETURN_RISE`` above its lowest level
    before then (NaN if it does not, or the series ends before the window's end)."""
    t, h = np.asarray(t, float), np.asarray(h, float)
    if not t.size or t[-1] < RETURN[1] - 1e-9:
        return math.nan
    win = (t >= RETURN[0]) & (t <= RETURN[1])
    tw, hw = t[win], h[win]
    lowest = np.minimum.accumulate(hw)
    return first_crossing(tw, hw - lowest, RETURN_RISE)


def score_series(p: Params, series: dict, grid: dict | None = None) -> Metrics:
    """The gauges' and P1's metrics from the probe series of any solver."""
    ref = reference()
    out, why = {}, {}
    for g in GAUGE_NAMES:
        t, h = (np.asarray(series[g][k], float) for k in ("t", "y"))
        out[f"{g.lower()}_error"] = window_error(t, h, *ref[g], EARLY) / p.depth
    t4, h4 = (np.asarray(series["H4"][k], float) for k in ("t", "y"))
    t_ret, t_ret_exp = return_time(t4, h4), return_time(*ref["H4"])
    out["h4_return_time_error"] = abs(t_ret - t_ret_exp) / t_ret_exp
    t1, p1 = (np.asarray(series["P1"][k], float) for k in ("t", "y"))
    t_imp, t_imp_exp = first_crossing(t1, p1, IMPACT_PA), first_crossing(*ref["P1"],
                                                                         IMPACT_PA)
    out["p1_impact_time_error"] = abs(t_imp - t_imp_exp) / t_imp_exp
    out["p1_peak_in_band"] = _in_band(t1, p1, *ref["P1"])
    load = window_mean(*ref["P1"], LOAD)
    out["p1_load_error"] = abs(window_mean(t1, p1, LOAD) - load) / load
    ends = float(t1[-1]) if t1.size else 0.0
    for key, value in out.items():
        if value != value:
            why[key] = _unscored(key, ends, t_imp)
    return Metrics(out, why)


def _in_band(t, y, t_ref, y_ref) -> float:
    """|peak - measured peak| over the distance to the band's edge on the peak's side."""
    if not t.size or t[-1] < FIRST_PEAK[1] - 1e-9:
        return math.nan
    peak = float(np.max(y[(t >= FIRST_PEAK[0]) & (t <= FIRST_PEAK[1])]))
    measured = float(np.max(y_ref[(t_ref >= FIRST_PEAK[0]) & (t_ref <= FIRST_PEAK[1])]))
    edge = PEAK_BAND[1] if peak >= measured else PEAK_BAND[0]
    return abs(peak - measured) / abs(edge - 1.0) / measured


def _unscored(key: str, ends: float, t_imp: float) -> str:
    if key == "p1_impact_time_error" and ends >= LOAD[1] and t_imp != t_imp:
        return f"P1 never reaches {IMPACT_PA:g} Pa before t = {ends:.3g} s"
    if key == "h4_return_time_error" and ends >= RETURN[1]:
        return f"H4 does not rise {RETURN_RISE:g} m above its lowest level in {RETURN} s"
    return f"the series ends at t = {ends:.3g} s, before its window does"


def metrics(p: Params, sim, setup: Setup) -> Metrics:
    return score_series(p, probe_series(setup.probes))
