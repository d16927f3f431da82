"""Dam break against a downstream wall: the Lobovsky et al. (2014) H = 300 mm geometry.

Physics: a column 0.6 m wide and H = 0.3 m high collapses in a tank 1.61 m long; the
surge hits the far wall near t sqrt(g / H) = 2.4 and runs up it.
Reference: wall pressure at sensor P1, centred 3 mm above the floor on the downstream wall
(sensors at 3, 15, 30 and 80 mm), ``lobovsky_2014_h300_p1.csv``, and the statistics of
the first peak there over 100 repetitions, ``lobovsky_2014_h300_peak_statistics.csv``
(median 3.12 rho g H, 2.5% to 97.5% percentiles 2.56 to 4.46). The series' header labels
time t sqrt(2 g / H), but the impact at t* ~ 2.4 only matches t sqrt(g / H) (with
t sqrt(2 g / H) the surge would have to cross 1.01 m at 3.4 m/s on average, faster than
its 2 sqrt(g H) = 3.4 m/s peak); t* = t sqrt(g / H) is used here.
Probe: the mean pressure over the sensor's circular face, 4.2 mm across, flush with the
wall (``sensor_pressure``), sampled at 20 kHz, as the experiment's sensor was.
Walls: no-slip, for every solver. Water wets the tank's walls, and the load after the
run-up is set by how much momentum the jet keeps on the wall: with free-slip walls the
mean load over 3.5 <= t* <= 5.5 was 0.93 rho g H in wcsph at H/30 and 0.92 in Gerris at
7.5 cells across H, with no-slip walls 0.61 and 0.64, against the measured 0.59. The
wall condition enters wcsph through its artificial viscosity, which acts against the wall
particles' velocity; dfsph and Müller's method run without viscosity (nu = 0), so no wall
condition enters them.
Plateau: the gated reference is the converged grid solution, interFoam's finest mesh,
where Gerris confirms it. Both grid solvers converge to a mean load 10.5% above the
measured series (interFoam 0.656 at 40 cells across H, Gerris 0.654 at 30; 0.606 and
0.638 on their coarsest meshes). Shifting the time origin by up to the gate's opening
(0.069 s, t* = 0.4) moves their mean by under 1.5%, and the impact times agree with the
experiment's to 1.3%, so neither the time origin nor the time scale explains the gap;
it is what the 2D model leaves out of the experiment (the tank's third dimension, the air
the plunging run-up entrains, the gate's withdrawal), and the paper gives no scatter of
the load after the peak. The measured plateau is still reported (p1_plateau_error).
Modelled: as ``dam_break`` (gravity, pressure, artificial viscosity alpha = 0.02), with
no-slip walls. The impact is resolved at dx = H/60 = 5 mm, close to the sensor's size.
Found (the figures are on the case page and in the known-failure ledger): wcsph's P1
series carries a spike of 10 to 16 rho g H, 0.1 to 0.2 in t* after the surge arrives, far
above the experiment's band of first peaks; it is not the acoustic spike of a weakly-
compressible impact, which would scale with c0 (10.8 and 10.5 at H/30 with c0 = 10 U and
20 U).
Runtime: about 3 minutes with wcsph at the default dx = H/60 on 2 cores.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from validation.case import Gate, Metrics, Setup, scheme_options
from validation.foam.read import grid_series
from validation.geometry import water_column
from validation.metrics import first_crossing
from validation.params import require_non_negative, require_positive, require_resolution
from validation.probes import Series, probe_series, sensor_pressure
from validation.references import load_table

NAME = "dam_break_impact"

# wcsph's own choices for the surge: Monaghan's artificial viscosity (alpha), Fourtakas et
# al.'s diffusion, no-slip walls (see above)
WCSPH = dict(viscosity="artificial", diffusion="fourtakas", wall_velocity="no_slip")
ORDER = 50  # place in lists and the report's navigation
FREE_SURFACE = True  # the page shows particle snapshots
TABLE = Path(__file__).resolve().with_name("lobovsky_2014_h300_p1.csv")
PEAKS = TABLE.with_name("lobovsky_2014_h300_peak_statistics.csv")
REFERENCES = (TABLE, PEAKS)  # the tables the case page cites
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
    "p1_peak_error": "|p*_peak - p*_peak,exp| / p*_peak,exp at P1, against the measured "
                     "series' peak",
    "p1_peak_in_band": "|p*_peak - median| over the distance from the median to the edge "
                       "of the experiment's 2.5-97.5% band of first peaks on that side: at "
                       "most 1 inside the band",
    "p1_peak_time_error": "|t*_peak - t*_peak,exp| / t*_peak,exp",
    "p1_plateau_error": f"|mean p* - mean p*_exp| / mean p*_exp over t* in {PLATEAU}",
    "p1_plateau_vs_grid": f"|mean p* - mean p*_grid| / mean p*_grid over t* in {PLATEAU}, "
                          "against interFoam's finest mesh",
}
GATES = [
    Gate("p1_impact_time_error", 0.03,
         "3% of the impact time at P1 is 13 ms, the scatter of the surge's arrival between "
         "repetitions of the experiment, about 12 ms (Lobovsky et al. 2014)"),
    Gate("p1_peak_in_band", 1.0,
         "the first peak at P1 inside the band of 95% of the experiment's first peaks, "
         "2.56 to 4.46 rho g H over 100 repetitions (Lobovsky et al. 2014, Table 2), read "
         "over the sensor's 4.2 mm face at its 20 kHz: an impact peak scatters this much "
         "between identical runs, so one run is judged against the band, not the median"),
    Gate("p1_plateau_vs_grid", 0.10,
         "10% of the mean pressure at P1 over 3.5 <= t* <= 5.5 of the converged grid "
         "solution (interFoam's finest mesh, confirmed by Gerris): the quasi-static load "
         "of the run-up, nearly hydrostatic, which a method that moves the right amount of "
         "water against the wall gets right; the measured mean lies below both converged "
         "grid solvers, a gap the 2D model leaves (see the case's description)"),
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
    sensor_d: float = 0.0042  # diameter of the face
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


def peak_band(p: Params) -> tuple:
    """(2.5% percentile, median, 97.5% percentile) of the first peak at P1 over the
    experiment's 100 repetitions, in p* = p / (rho g H) (1 mbar = 100 Pa)."""
    stats, _ = load_table(PEAKS)
    row = int(np.argmin(np.abs(stats["height_mm"] - 1000 * p.sensor_z)))
    scale = p.rho0 * p.g * p.H / 100.0
    return tuple(float(stats[c][row]) / scale for c in ("p2.5_mbar", "median_mbar",
                                                        "p97.5_mbar"))


def in_band(peak: float, band: tuple) -> float:
    """|peak - median| over the distance from the median to the band's edge on the
    peak's side: at most 1 inside the band."""
    lo, median, hi = band
    return abs(peak - median) / abs((hi if peak >= median else lo) - median)


def plateau_mean(t, ps) -> float:
    """The mean p* over the plateau window (NaN when no sample lies in it)."""
    t, ps = np.asarray(t, float), np.asarray(ps, float)
    win = (t >= PLATEAU[0]) & (t <= PLATEAU[1])
    return float(ps[win].mean()) if np.any(win) else math.nan


def _star(p: Params, series: dict) -> tuple:
    """(t*, p*) of a P1 series."""
    return (np.asarray(series["p1"]["t"], dtype=float) * math.sqrt(p.g / p.H),
            np.asarray(series["p1"]["y"], dtype=float) / (p.rho0 * p.g * p.H))


def score_series(p: Params, series: dict, grid: dict | None = None) -> dict:
    """P1 impact time, peak and plateau metrics from the pressure series (any solver);
    ``grid`` is the series of the grid reference (default: interFoam's finest committed
    mesh)."""
    t, ps = _star(p, series)
    ref, _ = load_table(TABLE)
    k, kr = int(np.argmax(ps)), int(np.argmax(ref["p_star"]))
    hit, hit_ref = first_crossing(t, ps, IMPACT_LEVEL), first_crossing(
        ref["t_star"], ref["p_star"], IMPACT_LEVEL)
    plateau, plateau_ref = plateau_mean(t, ps), plateau_mean(ref["t_star"], ref["p_star"])
    grid = grid if grid is not None else grid_series(NAME)
    plateau_grid = plateau_mean(*_star(p, grid)) if grid is not None else math.nan
    out = {
        "p1_impact_time": hit,
        "p1_impact_time_error": abs(hit - hit_ref) / hit_ref,
        "p1_peak": float(ps[k]),
        "p1_peak_error": float(abs(ps[k] - ref["p_star"][kr]) / ref["p_star"][kr]),
        "p1_peak_in_band": in_band(float(ps[k]), peak_band(p)),
        "p1_peak_time": float(t[k]),
        "p1_peak_time_error": float(abs(t[k] - ref["t_star"][kr]) / ref["t_star"][kr]),
        "p1_plateau": plateau,
        "p1_plateau_error": abs(plateau - plateau_ref) / plateau_ref,
        "p1_plateau_vs_grid": abs(plateau - plateau_grid) / plateau_grid,
    }
    return _unscored(out, t, ref["t_star"][kr], hit, grid is not None)


def _unscored(out: dict, t, peak_ref: float, hit: float, has_grid: bool) -> Metrics:
    """``out`` with NaN and a reason where the series cannot give a metric."""
    why = {}
    if t[-1] < peak_ref:
        why.update(dict.fromkeys(("p1_peak", "p1_peak_error", "p1_peak_in_band",
                                  "p1_peak_time", "p1_peak_time_error"),
                                 f"the series ends at t* = {t[-1]:.3g}, before the "
                                 f"measured peak at t* = {peak_ref:.3g}"))
    if hit != hit:
        why.update(dict.fromkeys(("p1_impact_time", "p1_impact_time_error"),
                                 f"p* never reaches {IMPACT_LEVEL} before t* = {t[-1]:.3g}"))
    if out["p1_plateau"] != out["p1_plateau"]:
        why.update(dict.fromkeys(("p1_plateau", "p1_plateau_error", "p1_plateau_vs_grid"),
                                 f"no sample in the plateau window t* = {PLATEAU}"))
    if not has_grid:
        why.setdefault("p1_plateau_vs_grid", "no interFoam result to compare with")
    for key in why:
        out[key] = math.nan
    return Metrics(out, why)


def metrics(p: Params, sim, setup: Setup) -> dict:
    return score_series(p, probe_series(setup.probes))
