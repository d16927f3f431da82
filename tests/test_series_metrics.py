"""The series metrics of the dam-break gates on series whose answers are known exactly."""

import math

import numpy as np
import pytest

from validation import metrics as M

pytestmark = pytest.mark.unit


def test_window_slope_fits_only_inside_the_window():
    t = np.linspace(0, 4, 81)
    y = np.where(t < 1.5, 5 * t, 1.3 * t + 0.2)  # a different slope before the window
    assert M.window_slope(t, y, 1.5, 3.0) == pytest.approx(1.3, rel=1e-12)
    assert math.isnan(M.window_slope(t, y, 5.0, 6.0))


def test_time_lag_of_a_delayed_copy():
    t = np.linspace(0, 3, 301)
    sim = 1 + 0.4 * t**2
    t_ref = np.array([1.2, 1.6, 2.0, 2.4])
    ref = 1 + 0.4 * (t_ref - 0.2) ** 2  # the reference reaches every value 0.2 later
    assert M.time_lag(t, sim, t_ref, ref, t_min=1.0) == pytest.approx(0.2, abs=1e-3)
    assert M.time_lag(t, sim, t_ref, ref + 0.0, t_min=1.0) > 0
    assert M.time_lag(t, sim, t_ref - 0.4, 1 + 0.4 * (t_ref - 0.4 + 0.2) ** 2,
                      t_min=0.0) == pytest.approx(-0.2, abs=1e-3)


def test_mean_gap_is_the_mean_relative_difference_in_the_window():
    t = np.linspace(0, 3, 31)
    ref = 1 + t
    assert M.mean_gap(t, 1.02 * ref, t, ref, 0.5, 3.0) == pytest.approx(0.02, rel=1e-9)
    assert math.isnan(M.mean_gap(t, ref, t + 10, ref, 0.5, 3.0))


def _impact_series(p, t_star, p_star):
    scale = p.rho0 * p.g * p.H
    return {"p1": {"t": list(np.asarray(t_star) / math.sqrt(p.g / p.H)),
                   "y": list(np.asarray(p_star) * scale)}}


def test_the_impact_peak_is_judged_against_the_experiment_band_and_the_plateau_against_the_grid():
    """The measured series scores its own plateau exactly and its peak (2.84) inside the
    band of first peaks (2.56 to 4.46); an acoustic spike of 16 rho g H lies outside it;
    a plateau 10.5% above the measured one is exactly the grid reference's."""
    from cases.dam_break_impact import GATES, PEAKS, TABLE, Params, score_series
    from validation.case import check_gates
    from validation.references import load_table

    p = Params()
    ref, _ = load_table(TABLE)
    lo, median, hi = (float(load_table(PEAKS)[0][c][0]) / (p.rho0 * p.g * p.H / 100)
                      for c in ("p2.5_mbar", "median_mbar", "p97.5_mbar"))
    assert (lo, median, hi) == pytest.approx((2.56, 3.12, 4.46), abs=0.005)
    same = score_series(p, _impact_series(p, ref["t_star"], ref["p_star"]),
                        grid=_impact_series(p, ref["t_star"], 1.105 * ref["p_star"]))
    assert same["p1_plateau_error"] == 0 and same["p1_impact_time_error"] == 0
    assert same["p1_plateau_vs_grid"] == pytest.approx(0.105 / 1.105, rel=1e-9)
    assert same["p1_peak_in_band"] == pytest.approx((median - 2.843) / (median - lo))
    spike = np.where(ref["p_star"] == ref["p_star"].max(), 16.0, ref["p_star"])
    loud = score_series(p, _impact_series(p, ref["t_star"], spike))
    failed = {g["metric"] for g in check_gates(GATES, loud, "wcsph") if not g["pass"]}
    assert loud["p1_peak_in_band"] == pytest.approx((16.0 - median) / (hi - median))
    assert "p1_peak_in_band" in failed


def _particles(x, volume: float):
    """A stand-in simulation of fluid particles at ``x``, each of ``volume`` (unit density)."""
    from types import SimpleNamespace

    n = len(x)
    state = SimpleNamespace(x=np.asarray(x), m=np.full(n, volume), rho=np.full(n, 1.0))
    return SimpleNamespace(state=state, nf=n)


def test_the_dam_break_front_is_where_the_floor_band_is_half_water_for_particles_and_cells():
    """A block of water 2a long ends at x = 2a for particles (the kernel-summed fraction,
    mirrored in the floor) and for cells alike; a tongue one particle row thick (a/25,
    under a/20) running 1.5a ahead of it moves the front by under a spacing, a tongue
    three rows thick carries it to the tongue's end."""
    from cases.dam_break import FRONT_BAND, Params, band_front, band_heights
    from validation.probes import floor_band_fraction

    p = Params()
    dx = p.a / 25
    grid = np.arange(0.5 * dx, 2 * p.a, dx)
    block = [(x, y) for x in grid for y in np.arange(0.5 * dx, p.a, dx)]
    tongue = [(x, 0.5 * dx) for x in np.arange(2 * p.a + 0.5 * dx, 3.5 * p.a, dx)]
    thick = tongue + [(x, 1.5 * dx) for x, _ in tongue] + [(x, 2.5 * dx) for x, _ in tongue]
    xs = np.arange(0, 6 * p.a, dx / 4)
    for water, end, within in ((block, 2 * p.a, 0.1 * dx), (block + tongue, 2 * p.a, dx),
                               (block + thick, tongue[-1][0] + 0.5 * dx, 0.1 * dx)):
        sim = _particles(water, dx * dx)
        front = band_front(xs, floor_band_fraction(sim, xs, FRONT_BAND * p.a, dx))
        assert front == pytest.approx(end, abs=within), (len(water), front)
    cells = np.arange(0.5 * dx, 6 * p.a, dx)
    alpha = np.where(cells < 2 * p.a, 1.0, 0.0)
    heights = band_heights(p)
    rows = [np.where(y < dx, np.where(cells < 3.5 * p.a, 1.0, 0.0), alpha) for y in heights]
    assert band_front(cells, np.mean([alpha] * len(heights), axis=0)) == \
        pytest.approx(2 * p.a, abs=0.5 * dx)
    assert band_front(cells, np.mean(rows, axis=0)) == pytest.approx(2 * p.a, abs=0.5 * dx)
