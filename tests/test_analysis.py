"""The functions behind the report's verdicts, on hand-made inputs with known answers:
convergence orders, Pareto fronts, the cheapest run to an error, stability classes,
thread-count differences and the stability maps' limit curves."""

import math

import numpy as np
import pytest

from validation.report import analysis as A
from validation.stability import StabilityMap, stability_maps, thinned

pytestmark = pytest.mark.unit
L = 1e-3  # the Poiseuille channel's gap, its length scale


def _run(across, error, wall=1.0, status="ok", scheme="wcsph"):
    return {"case": "poiseuille", "solver": "sph", "scheme": scheme, "status": status,
            "params": {"L": L, "dx": L / across}, "metrics": {"u_l2_steady": error},
            "wall_s": wall}


@pytest.mark.parametrize("order", (0.5, 1.0, 2.0, 4.0))
def test_observed_order_of_a_synthetic_sweep(order):
    runs = [_run(n, 3.0 * n ** -order) for n in (10, 20, 40, 80)]
    conv = A.observed_order(runs)
    assert conv["order"] == pytest.approx(order, abs=1e-9)
    assert conv["converges"] and conv["points"] == 4


def test_observed_order_with_noise_and_failures():
    rng = np.random.default_rng(3)
    runs = [_run(n, n ** -2.0 * (1 + 0.05 * rng.standard_normal())) for n in (10, 20, 40)]
    runs.append(_run(80, 0.1, status="diverged"))  # a diverged run has no error
    conv = A.observed_order(runs)
    assert conv["points"] == 3 and conv["order"] == pytest.approx(2.0, abs=0.15)
    flat = A.observed_order([_run(n, 0.05) for n in (10, 20, 40)])
    assert not flat["converges"] and flat["order"] == pytest.approx(0.0, abs=1e-12)
    assert not A.observed_order([_run(10, 0.1)])["converges"]


def test_the_fit_leaves_out_levels_before_the_asymptotic_range():
    # the coarsest level is luckily accurate; from 20 across on the error halves each time
    runs = [_run(10, 0.01)] + [_run(n, 20.0 / n) for n in (20, 40, 80)]
    conv = A.observed_order(runs)
    assert conv["points"] == 3 and conv["span"] == pytest.approx(4.0)
    assert conv["order"] == pytest.approx(1.0, abs=1e-9)
    kept = A.asymptotic(np.array([10, 20, 40.0]), np.array([0.3, 0.1, 0.2]))
    assert kept.tolist() == [False, True, True]  # no falling run: the two finest


def test_pareto_front():
    points = [(1, 0.5), (2, 0.2), (3, 0.3), (0.5, 1.0), (math.nan, 0.1), (2, 0.2),
              (4, 0.2), (1, 0.6)]
    # (3, 0.3) is beaten by (2, 0.2) on both; (4, 0.2) and (1, 0.6) each on one, tied on
    # the other; the two (2, 0.2) do not beat each other
    assert A.pareto(points) == [0, 1, 3, 5]


def test_cheapest_to():
    runs = [_run(10, 0.1, wall=1), _run(20, 0.03, wall=4), _run(40, 0.01, wall=9),
            _run(30, 0.02, wall=3, status="diverged")]
    assert A.cheapest_to(runs, 0.05) is runs[1]
    assert A.cheapest_to(runs, 0.5) is runs[0]
    assert A.cheapest_to(runs, 0.001) is None


@pytest.mark.parametrize("status,value,cls", [
    ("ok", 0.01, "stable, accurate"), ("ok", 0.05, "stable, inaccurate"),
    ("ok", None, "stable, inaccurate"), ("diverged", 0.01, "unstable"),
    ("failed", 0.01, "unstable"), ("over_budget", 0.01, "too slow")])
def test_classify(status, value, cls):
    assert A.classify({"status": status, "metrics": {"m": value}}, "m", 0.03) == cls


def _thread_run(scheme, threads, value, y=(1.0, 2.0), steps=10):
    return {"group": "threads", "scheme": scheme, "case": "dam_break", "steps": steps,
            "provenance": {"threads": threads}, "metrics": {"m": value, "gone": None},
            "series": {"front": {"t": [0, 1], "y": list(y)}}}


def test_thread_differences():
    rows = A.thread_differences([
        _thread_run("wcsph", 1, 0.5), _thread_run("wcsph", 2, 0.5),
        _thread_run("muller", 1, 0.5), _thread_run("muller", 2, 0.6, y=(1.0, 2.5)),
        _thread_run("other", 1, 0.5), _thread_run("other", 1, 0.5)])
    by = {r["scheme"]: r for r in rows}
    assert by["wcsph"]["identical"] and by["wcsph"]["compared"]
    assert by["muller"]["metric_rel_diff"] == pytest.approx(0.2)
    assert by["muller"]["series_abs_diff"] == pytest.approx(0.5)
    assert not by["muller"]["identical"]
    assert not by["other"]["compared"] and not by["other"]["identical"]


def test_stability_limit_curves():
    maps = stability_maps()
    cfl = next(m for m in maps if m.x[0] == "cfl")
    x, y, label = cfl.limit_curve()
    assert list(x) == [1.0, 1.0] and "CFL" in label
    dt_map = next(m for m in maps if m.x[0] == "dt")
    dts, ks, label = dt_map.limit_curve()
    h = dt_map.support()
    gh = dt_map.factor("stiffness")
    assert np.allclose(ks * gh, (h / dts) ** 2) and "sqrt(k)" in label
    assert dts[0] < dt_map.x[1][0] and dts[-1] > dt_map.x[1][-1]
    hdx_map = next(m for m in maps if m.x[0] == "hdx")
    assert hdx_map.limit_curve() is None


def test_stability_axes_in_scene_units_and_thinned_for_quick():
    smap = StabilityMap("m", "hydrostatic_column", "muller", ("hdx", (2.0, 3.0)),
                        ("stiffness", (1.0, 9.0, 81.0)), dx_factor=2.0, max_steps=10,
                        accuracy=("pressure_l2", 0.03, ""), t_end=0.1,
                        units={"stiffness": ("k / (g H)", lambda p: p.g * p.H)})
    p = smap.params()
    assert smap.options(3.0, 9.0) == {"hdx": 3.0, "stiffness": 9.0 * p.g * p.H}
    jobs = smap.jobs()
    assert len(jobs) == 6 and {j.scheme_overrides["stiffness"] for j in jobs} == {
        v * p.g * p.H for v in (1.0, 9.0, 81.0)}
    assert thinned(tuple(range(8))) == (0, 2, 5, 7)
    assert thinned(tuple(range(7))) == (0, 2, 4, 6)
    assert len(smap.jobs(quick=True)) == 2 * 2


@pytest.mark.parametrize("gerris_error, agree", [(0.17, True), (0.004, False)])
def test_grid_solvers_cross_check_within_the_gate_limit(gerris_error, agree):
    def grid(solver, error, across):
        return {"case": "droplet_oscillation", "solver": solver, "scheme": solver,
                "group": "sweep", "gated": True, "status": "ok", "cells_across": across,
                "metrics": {"period_error": error}}

    rows = A.cross_check([grid("interfoam", 0.18, 40), grid("gerris", gerris_error, 25.6),
                          _run(10, 0.1)])
    [row] = [r for r in rows if r["metric"] == "period_error"]
    assert row["agree"] is agree and row["difference"] == pytest.approx(
        abs(0.18 - gerris_error))
    assert A.cross_check([grid("interfoam", 0.18, 40)]) == []  # one grid solver: no row
