"""The functions behind the report's verdicts, on hand-made inputs with known answers:
convergence orders, Pareto fronts, the cheapest run to an error, stability classes,
thread-count differences and the stability maps' limit curves."""

import math

import numpy as np
import pytest

from validation.report import analysis as A
from validation.report.accuracy import cheapest_to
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
    assert conv["order"] == pytest.approx(order, abs=1e-9) and conv["reason"] == ""
    assert conv["converges"] and conv["points"] == 4
    assert conv["stderr"] == pytest.approx(0.0, abs=1e-9)


def test_the_order_carries_the_standard_error_of_its_fit():
    rng = np.random.default_rng(3)
    runs = [_run(n, n ** -2.0 * (1 + 0.05 * rng.standard_normal())) for n in (10, 20, 40, 80)]
    conv = A.observed_order(runs)
    x, y = np.log([10, 20, 40, 80]), np.log([A.error(r) for r in runs])
    _, cov = np.polyfit(x, y, 1, cov="unscaled")
    resid = y - np.polyval(np.polyfit(x, y, 1), x)
    assert conv["order"] == pytest.approx(2.0, abs=0.15)
    assert conv["stderr"] == pytest.approx(math.sqrt(cov[0, 0] * resid @ resid / 2), rel=1e-9)


@pytest.mark.parametrize("errors, why", [
    ((0.2, 0.1), "2 finished level(s) of 2"),
    ((0.3, 0.1, 0.2), "does not fall from 20 to 40"),
    ((0.4, 0.45, 0.1), "does not fall from 10 to 20"),
    ((0.05, 0.05, 0.05), "does not fall"),
    ((2.9e-8, 3.8e-6, 2.7e-8), "does not fall"),
])
def test_no_order_without_three_falling_levels(errors, why):
    conv = A.observed_order([_run(10 * 2 ** k, e) for k, e in enumerate(errors)])
    assert math.isnan(conv["order"]) and not conv["converges"] and why in conv["reason"]


def test_no_order_with_a_diverged_level_or_below_the_noise_floor():
    runs = [_run(n, n ** -1.0) for n in (10, 20, 40)] + [_run(80, 0.1, status="diverged")]
    assert "3 finished level(s) of 4" in A.observed_order(runs)["reason"]
    low = [_run(n, 1e-6 * n ** -1.0) for n in (10, 20, 40)]
    assert "noise floor" in A.observed_order(low, floor=1e-7)["reason"]
    assert A.observed_order(low, floor=1e-9)["order"] == pytest.approx(1.0)


def test_pareto_front():
    points = [(1, 0.5), (2, 0.2), (3, 0.3), (0.5, 1.0), (math.nan, 0.1), (2, 0.2),
              (4, 0.2), (1, 0.6)]
    # (3, 0.3) is beaten by (2, 0.2) on both; (4, 0.2) and (1, 0.6) each on one, tied on
    # the other; the two (2, 0.2) do not beat each other
    assert A.pareto(points) == [0, 1, 3, 5]


def test_cheapest_to():
    runs = [_run(10, 0.1, wall=1), _run(20, 0.03, wall=4), _run(40, 0.01, wall=9),
            _run(30, 0.02, wall=3, status="diverged")]
    assert cheapest_to(runs, 0.05) is runs[1]
    assert cheapest_to(runs, 0.5) is runs[0]
    assert cheapest_to(runs, 0.001) is None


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


def _grid(solver, t, y, **metrics):
    return {"case": "dam_break", "solver": solver, "scheme": solver, "group": "sweep",
            "gated": True, "status": "ok", "cells_across": 40, "metrics": metrics,
            "series": {"front": {"t": list(t), "y": list(y)}}}


def test_equal_and_opposite_errors_are_not_cross_checked():
    """Two solvers 4% either side of one exact front have errors of equal size, but their
    fronts are 8% apart: they do not confirm each other on a 5% limit."""
    from validation.rescore import agreement

    t = np.linspace(0.0, 0.2, 41)
    exact = 0.06 + 0.5 * t
    a, b = _grid("interfoam", t, 1.04 * exact), _grid("gerris", t, 0.96 * exact)
    row = agreement(a, b, "front_vs_reference", {"series": "front"}, 0.05)
    assert row["difference"] == pytest.approx(0.08 / 0.96) and not row["agree"]
    same = agreement(a, _grid("gerris", t, 1.03 * exact), "m", {"series": "front"}, 0.05)
    assert same["agree"] and same["difference"] == pytest.approx(0.01 / 1.03)
    a["metrics"], b["metrics"] = {"front_speed": 0.52}, {"front_speed": 0.48}
    scalar = agreement(a, b, "front_speed_error", {"metric": "front_speed"}, 0.05)
    assert scalar["difference"] == pytest.approx(0.08) and not scalar["agree"]
    a["metrics"], b["metrics"] = {"e": 0.03}, {"e": 0.03}
    assert not agreement(a, b, "e", {"triangle": True}, 0.05)["agree"]


def test_the_cross_check_compares_solutions_within_the_stricter_limit():
    from validation.rescore import cross_check

    t = np.linspace(0.0, 0.2, 41)
    front = 0.06 + 0.5 * t
    rows = cross_check([_grid("interfoam", t, front, front_speed=0.5),
                        _grid("gerris", t, 1.01 * front, front_speed=0.5),
                        _run(10, 0.1)])
    by = {r["metric"]: r for r in rows}
    assert by["front_vs_reference"]["agree"] and by["front_speed_error"]["agree"]
    assert by["front_vs_reference"]["difference"] == pytest.approx(0.01 / 1.01, rel=1e-3)
    assert cross_check([_grid("interfoam", t, front)]) == []  # one grid solver: no row
