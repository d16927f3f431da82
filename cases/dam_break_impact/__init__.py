"""Dam break against a downstream wall: the Lobovsky et al. (2014) H = 300 mm geometry.

Physics: a column 0.6 m wide and H = 0.3 m high collapses in a tank 1.61 m long; the
surge hits the far wall near t sqrt(g / H) = 2.4 and runs up it.
Reference: wall pressure at sensor P1, centred 3 mm above the floor on the downstream wall
(sensors at 3, 15, 30 and 80 mm), ``lobovsky_2014_h300_p1.csv``. Its header labels time
t sqrt(2 g / H), but the impact at t* ~ 2.4 only matches t sqrt(g / H) (with
t sqrt(2 g / H) the surge would have to cross 1.01 m at 3.4 m/s on average, faster than
its 2 sqrt(g H) = 3.4 m/s peak); t* = t sqrt(g / H) is used here.
Probe: the mean pressure over the sensor's circular face, flush with the wall
(``sensor_pressure``), sampled at 20 kHz (every time step at H/60). The face is taken
6 mm across, the most that a face centred 3 mm above the floor can span; the paper's
sensor diameter and acquisition rate are not in the reference data.
Modelled: as ``dam_break`` (gravity, pressure, free-slip walls, artificial viscosity
alpha = 0.02). The impact is resolved at dx = H/60 = 5 mm, close to the sensor's size.
Found (the figures are on the case page and in the known-failure ledger): the surge
arrives at P1 on time, but the mean load after the run-up (3.5 <= t* <= 5.5) is too
high with free-slip walls, and near the experiment's with no-slip walls: it depends on
how much energy the run-up jet loses on the wall before it falls back, which in the
experiment goes into spray and air that a 2D single-phase model does not have. The peak
at P1 is the acoustic spike of a weakly-compressible impact, which scales with c0.
Runtime: about 3 minutes with wcsph at the default dx = H/60 on 2 cores.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from validation.case import Gate, Metrics, Setup, scheme_options
from validation.geometry import water_column
from validation.params import require_non_negative, require_positive, require_resolution
from validation.probes import Series, probe_series, sensor_pressure
from validation.references import load_table

NAME = "dam_break_impact"

# wcsph's own choices for the surge, those of the dam break without an obstacle: Monaghan's
# artificial viscosity (alpha), Fourtakas et al.'s diffusion, free-slip walls
WCSPH = dict(viscosity="artificial", diffusion="fourtakas", wall_velocity="free_slip")
ORDER = 50  # place in lists and the report's navigation
FREE_SURFACE = True  # the page shows particle snapshots
TABLE = Path(__file__).resolve().with_name("lobovsky_2014_h300_p1.csv")
REFERENCES = (TABLE,)  # the tables the case page cites
PLATEAU = (3.5, 5.5)  # t* window after the impact peak
TANK_HEIGHT = 4.0  # in H: open at the top, tall enough to hold the run-up jet on the wall
IMPACT_LEVEL = 1.0  # p* whose first crossing marks the impact, a third of the measured peak
SCALE = "H"  # the length resolutions are counted across
# resolutions of make validate, dx0 x factor: up to the default, which resolves the
# sensor (H/15 to H/60); a finer level would cost eight times the default's 3 minutes
SWEEP = (4.0, 2.0, 1.0)
SWEEP_QUICK = (6.0, 4.0, 3.0)  # H/10 to H/20
PRIMARY = "p1_plateau_error"  # the error the convergence and cost charts use
METRICS = {
    "p1_impact_time_error": f"|t*_impact - t*_impact,exp| / t*_impact,exp, t*_impact the "
                            f"first time p* reaches {IMPACT_LEVEL}",
    "p1_peak_error": "|p*_peak - p*_peak,exp| / p*_peak,exp at P1",
    "p1_peak_time_error": "|t*_peak - t*_peak,exp| / t*_peak,exp",
    "p1_plateau_error": f"|mean p* - mean p*_exp| / mean p*_exp over t* in {PLATEAU}",
}
GATES = [
    Gate("p1_impact_time_error", 0.03,
         "3% of the impact time at P1 (Lobovsky et al. 2014): the arrival of the surge at "
         "the far wall, which the front speed sets; 3% is 13 ms, in which the front, at "
         "about 2 sqrt(g H) = 3.4 m/s, moves 4.5 cm"),
    Gate("p1_plateau_error", 0.10,
         "10% of the mean pressure at P1 over 3.5 <= t* <= 5.5 (Lobovsky et al. 2014): the "
         "quasi-static load of the run-up, nearly hydrostatic, which a method that moves "
         "the right amount of water against the wall gets right"),
    Gate("unfinished", 0.0,
         "Müller's method at its default rule (support 3 dx, k = (3 U)^2 = 18 g H) must "
         "finish the scene at every resolution; the surge meets the far wall at about "
         "2 sqrt(g H), a Mach number near 1/2; a reflecting wall stops particles but "
         "pushes no pressure back, so the surge piles up in the far wall's floor corner "
         "until it is compressed by half, and the linear law's tension at the surface "
         "pairs particles up before that; the variant gated has Akinci et al. (2012) wall "
         "particles and the clamped law",
         schemes=("muller",), variant="clamped+akinci", every_level=True),
]


@dataclass(frozen=True)
class Params:
    H: float = 0.3
    width: float = 0.6
    tank_length: float = 1.61
    rho0: float = 997.0
    g: float = 9.81
    dx: float = 0.3 / 60
    alpha: float = 0.02
    sensor_z: float = 0.003  # centre of the P1 face above the floor
    sensor_d: float = 0.006  # diameter of the face
    sample_hz: float = 20000.0  # probe rate, above the time-step rate at H/60
    t_end: float = 5.6 * math.sqrt(0.3 / 9.81)

    def check(self):
        require_positive(self, "H", "width", "tank_length", "rho0", "g", "dx", "t_end")
        require_non_negative(self, "alpha", "sensor_z")
        require_positive(self, "sensor_d", "sample_hz")
        require_resolution("H", self.H, self.dx, 6)


def setup(p: Params, scheme: str, options: dict | None = None) -> Setup:
    parts, domain = water_column(scheme, options, p.dx, p.rho0, p.width, p.H, p.tank_length,
                                 TANK_HEIGHT * p.H)
    probe = Series("p1", lambda s: sensor_pressure(s, p.tank_length, p.sensor_z, p.sensor_d,
                                                   2 * p.dx), 1.0 / p.sample_hz)
    opts = scheme_options(scheme, dict(rho0=p.rho0, gravity=(0.0, -p.g),
                                       U=math.sqrt(2 * p.g * p.H), nu=0.0),
                          {"wcsph": dict(WCSPH, alpha=p.alpha)})
    return Setup(particles=parts, domain=domain, scheme_options=opts, probes=[probe],
                 notes={"sensor": (p.tank_length, p.sensor_z, p.sensor_d),
                        "time_scale": "t* = t sqrt(g / H)"})


def first_crossing(t, y, level: float) -> float:
    """The first time ``y`` reaches ``level`` (linear between samples); NaN if never."""
    above = np.nonzero(y >= level)[0]
    if not above.size:
        return math.nan
    k = int(above[0])
    if k == 0:
        return float(t[0])
    return float(t[k - 1] + (level - y[k - 1]) / (y[k] - y[k - 1]) * (t[k] - t[k - 1]))


def score_series(p: Params, series: dict, grid: dict | None = None) -> dict:
    """P1 impact time, peak and plateau metrics from the pressure series (any solver)."""
    t = np.asarray(series["p1"]["t"], dtype=float) * math.sqrt(p.g / p.H)
    ps = np.asarray(series["p1"]["y"], dtype=float) / (p.rho0 * p.g * p.H)
    ref, _ = load_table(TABLE)
    k, kr = int(np.argmax(ps)), int(np.argmax(ref["p_star"]))
    hit, hit_ref = first_crossing(t, ps, IMPACT_LEVEL), first_crossing(
        ref["t_star"], ref["p_star"], IMPACT_LEVEL)
    win = (t >= PLATEAU[0]) & (t <= PLATEAU[1])
    wref = (ref["t_star"] >= PLATEAU[0]) & (ref["t_star"] <= PLATEAU[1])
    plateau = float(ps[win].mean()) if np.any(win) else math.nan
    plateau_ref = float(ref["p_star"][wref].mean())
    out = {
        "p1_impact_time": hit,
        "p1_impact_time_error": abs(hit - hit_ref) / hit_ref,
        "p1_peak": float(ps[k]),
        "p1_peak_error": float(abs(ps[k] - ref["p_star"][kr]) / ref["p_star"][kr]),
        "p1_peak_time": float(t[k]),
        "p1_peak_time_error": float(abs(t[k] - ref["t_star"][kr]) / ref["t_star"][kr]),
        "p1_plateau": plateau,
        "p1_plateau_error": abs(plateau - plateau_ref) / plateau_ref,
    }
    why = {}
    if t[-1] < ref["t_star"][kr]:
        why.update(dict.fromkeys(("p1_peak", "p1_peak_error", "p1_peak_time",
                                  "p1_peak_time_error"),
                                 f"the series ends at t* = {t[-1]:.3g}, before the "
                                 f"measured peak at t* = {ref['t_star'][kr]:.3g}"))
    if hit != hit:
        why.update(dict.fromkeys(("p1_impact_time", "p1_impact_time_error"),
                                 f"p* never reaches {IMPACT_LEVEL} before t* = {t[-1]:.3g}"))
    if not np.any(win):
        why.update(dict.fromkeys(("p1_plateau", "p1_plateau_error"),
                                 f"no sample in the plateau window t* = {PLATEAU}"))
    for key in why:
        out[key] = math.nan
    return Metrics(out, why)


def metrics(p: Params, sim, setup: Setup) -> dict:
    return score_series(p, probe_series(setup.probes))
