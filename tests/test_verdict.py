"""The suite's verdict (validation.verdict, validation.ledger) on hand-made results with
known answers: a run that did not finish passes no gate, gates count at every finer
level, the ledger turns a failure known within its bound into a pass of the suite and
anything else into a failure, a solver is not scored against itself."""

import math

import pytest

from sph.simulation import Health
from validation import verdict as V
from validation.case import Gate, check_gates, get_case
from validation.ledger import CaseVerdict, KnownFailure, Level, case_verdict, parse
from validation.params import InputError, build_params
from validation.runner import run_sph
from validation.suite import finish

pytestmark = pytest.mark.unit
L = 1e-3  # the Poiseuille channel's gap, its length scale
GATE = Gate("u_l2_steady", 0.02, "why")


def _run(across, error, status="ok", gated=False, scheme="wcsph", gate=GATE):
    metrics = {"u_l2_steady": error, "unfinished": 0.0 if status == "ok" else 0.4}
    return {"case": "poiseuille", "solver": "sph", "scheme": scheme, "status": status,
            "reason": "" if status == "ok" else "kinetic energy beyond its bound",
            "params": {"L": L, "dx": L / across}, "metrics": metrics, "group": "sweep",
            "gated": gated, "out": f"runs/poiseuille/sph-{scheme}-{L / across:.6g}",
            "gates": check_gates([gate], metrics, scheme, None, status)}


def _ledger(monkeypatch, *levels, method="sph-wcsph"):
    known = KnownFailure(method, "u_l2_steady", "a cause", "a measurement", tuple(levels))
    monkeypatch.setattr(V, "case_verdict", lambda name: CaseVerdict(known=(known,)))


def _verdicts(results):
    judged, _, _ = V.judge(results)
    return [(V.across(r), g["verdict"]) for r in judged for g in r["gates"] if g["counts"]]


def test_a_gate_on_a_run_that_did_not_finish_fails_and_names_its_status():
    [g] = _run(30, 0.001, status="diverged", gated=True)["gates"]
    assert g["value"] <= g["limit"] and not g["pass"] and g["status"] == "diverged"
    judged, _, _ = V.judge([_run(30, 0.001, status="diverged", gated=True)])
    [g] = judged[0]["gates"]
    assert g["verdict"] == "new failure" and "diverged" in g["note"]
    assert "diverged" in V.failure_table([(judged[0], g)])


def test_a_forced_divergence_fails_a_gate_its_value_would_pass(tmp_path):
    """The column starts at the exact hydrostatic pressure, so its pressure error is
    small from the first step; a kinetic-energy bound no run can meet ends it at once."""
    case = get_case("hydrostatic_column")
    params = build_params(case.Params, {"dx": str(case.Params().H / 10), "t_end": "0.05"})
    result = run_sph(case, "wcsph", params, tmp_path, show_progress=False,
                     health=Health(max_kinetic_energy=1e-300))
    assert result["status"] == "diverged" and result["steps"] < 5
    [gate] = [g for g in result["gates"] if g["metric"] == "pressure_l2"]
    assert gate["value"] <= gate["limit"] and not gate["pass"]
    assert gate["status"] == "diverged"


def test_every_finer_level_counts_and_a_coarser_one_does_not():
    runs = [_run(15, 0.05), _run(30, 0.01, gated=True), _run(60, 0.03)]
    assert _verdicts(runs) == [(30, "pass"), (60, "new failure")]
    every = Gate("u_l2_steady", 0.02, "why", every_level=True)
    runs = [_run(15, 0.05, gate=every), _run(30, 0.01, gated=True, gate=every)]
    assert _verdicts(runs) == [(15, "new failure"), (30, "pass")]
    stability = dict(_run(60, 0.5), group="stability:m")
    assert _verdicts([_run(30, 0.01, gated=True), stability]) == [(30, "pass")]


def test_a_known_failure_within_its_bound_passes_the_suite(monkeypatch):
    _ledger(monkeypatch, Level(30, "ok", 0.030, 0.001, "builds"))
    judged, _, _ = V.judge([_run(30, 0.0305, gated=True)])
    [g] = judged[0]["gates"]
    assert g["verdict"] == "known failure" and g["bound"] == pytest.approx(0.031)
    assert g["cause"] == "a cause" and not V.counted(judged, V.RED)


@pytest.mark.parametrize("level, error, verdict", [
    (Level(30, "ok", 0.030, 0.001, "builds"), 0.0312, "beyond bound"),  # worse
    (Level(30, "ok", 0.030, 0.001, "builds"), 0.015, "fixed"),  # now passes
    (Level(60, "ok", 0.030, 0.001, "builds"), 0.0305, "new failure"),  # another level
    (Level(30, "diverged", 0.4, 0.01, "builds"), 0.0305, "new failure"),  # other status
])
def test_the_suite_fails_on_what_the_ledger_does_not_account_for(monkeypatch, level,
                                                                 error, verdict):
    _ledger(monkeypatch, level)
    judged, _, _ = V.judge([_run(30, error, gated=True)])
    [g] = judged[0]["gates"]
    assert g["verdict"] == verdict and V.counted(judged, V.RED)


def test_a_status_another_build_ended_with_is_known(monkeypatch):
    _ledger(monkeypatch, Level(30, "ok", 0.030, 0.001, "builds", also=("diverged",)))
    run = _run(30, 0.001, status="diverged", gated=True)
    [g] = V.judge([run])[0][0]["gates"]
    assert g["verdict"] == "known failure" and "another build" in g["note"]


@pytest.mark.parametrize("error, verdict", [(0.04, "known failure"),
                                            (0.05, "beyond bound")])
def test_a_value_the_host_did_not_compute_is_bounded_by_the_other_builds(monkeypatch,
                                                                       error, verdict):
    """The host build computed no value (a run that did not settle), another build did,
    0.043: a computed value up to that is known, a larger one is not."""
    _ledger(monkeypatch, Level(30, "ok", math.nan, math.inf, "builds",
                               largest_finite=0.043))
    judged, _, _ = V.judge([_run(30, error, gated=True)])
    assert [g["verdict"] for g in judged[0]["gates"]] == [verdict]


def test_no_value_is_known_where_a_build_computed_none(monkeypatch):
    """The host settled (a value) and another build did not (none): a run that computes
    no value is then known, and one whose value lies past the settled builds' is not."""
    level = Level(30, "ok", 0.036, 0.007, "builds", not_computed_in=("strict_ieee",))
    _ledger(monkeypatch, level)
    judged, _, _ = V.judge([_run(30, math.nan, gated=True)])
    assert [g["verdict"] for g in judged[0]["gates"]] == ["known failure"]
    judged, _, _ = V.judge([_run(30, 0.05, gated=True)])
    assert [g["verdict"] for g in judged[0]["gates"]] == ["beyond bound"]


def test_the_spread_of_builds_that_did_not_all_compute_a_value():
    from validation.ledger_update import split_spread

    names = ["host", "strict", "generic"]
    assert split_spread("r", "q", [0.036, math.nan, 0.043], names, "h") == {
        ("r", "q"): (pytest.approx(0.007), "h"), ("r", "q", "not_computed"): ["strict"]}
    host_none = split_spread("r", "q", [math.nan, math.nan, 0.043], names, "h")
    assert host_none[("r", "q", "largest_finite")] == 0.043
    assert host_none[("r", "q")][0] == math.inf
    assert split_spread("r", "q", [0.036, 0.035, 0.043], names, "h") == {
        ("r", "q"): (pytest.approx(0.007), "h")}


def test_a_ledger_bound_tightened_below_its_failure_fails_the_suite(monkeypatch):
    _ledger(monkeypatch, Level(30, "ok", 0.029, 0.0005, "builds"))
    judged, _, _ = V.judge([_run(30, 0.0300, gated=True)])
    assert [g["verdict"] for g in judged[0]["gates"]] == ["beyond bound"]


def test_a_gate_tightened_below_a_passing_value_fails_the_suite():
    tight = Gate("u_l2_steady", 0.005, "tightened")
    judged, _, _ = V.judge([_run(30, 0.01, gated=True, gate=tight)])
    assert [g["verdict"] for g in judged[0]["gates"]] == ["new failure"]


def test_a_ledger_level_that_no_counted_gate_meets_is_stale(monkeypatch):
    _ledger(monkeypatch, Level(30, "ok", 0.030, 0.001, "builds"),
            Level(120, "ok", 0.030, 0.001, "builds"), Level(12, "ok", 0.1, 0.0, "q", "quick"))
    judged, _, _ = V.judge([_run(30, 0.0305, gated=True)])
    [line] = V.stale(judged)
    assert "at 120 across" in line and "sph-wcsph u_l2_steady" in line
    assert "at 12 across" in V.stale(judged, quick=True)[0]


def test_a_ledger_level_of_a_run_the_job_left_out_is_not_judged(monkeypatch):
    _ledger(monkeypatch, Level(30, "ok", 0.030, 0.001, "builds"),
            Level(120, "ok", 0.030, 0.001, "builds"))
    judged, _, _ = V.judge([_run(30, 0.0305, gated=True)])
    assert V.stale(judged, outside=[("poiseuille", "sph-wcsph", 120.0)]) == []
    # left out at another resolution, or of another method, the level is still stale
    assert len(V.stale(judged, outside=[("poiseuille", "sph-wcsph", 60.0)])) == 1
    assert len(V.stale(judged, outside=[("poiseuille", "sph-dfsph", 120.0)])) == 1


def test_a_diverged_run_is_bounded_on_how_early_it_stopped(monkeypatch):
    _ledger(monkeypatch, Level(30, "diverged", 0.4, 0.01, "builds"))
    run = _run(30, 0.001, status="diverged", gated=True)
    assert [g["verdict"] for g in V.judge([run])[0][0]["gates"]] == ["known failure"]
    run["metrics"]["unfinished"] = 0.6  # it now stops earlier
    assert [g["verdict"] for g in V.judge([run])[0][0]["gates"]] == ["beyond bound"]


def _grid(solver, front_gap):
    return {"case": "dam_break", "solver": solver, "scheme": solver, "status": "ok",
            "group": "sweep", "gated": True, "cells_across": 40, "params": {},
            "metrics": {"front_vs_reference": front_gap, "front_speed": 1.3},
            "series": {"front": {"t": [0.0, 0.1, 0.2], "y": [0.06, 0.1, 0.15]}},
            "gates": check_gates([Gate("front_vs_reference", 0.03, "why")],
                                 {"front_vs_reference": front_gap})}


def test_a_solver_is_not_scored_against_its_own_output():
    assert case_verdict("dam_break").measured_against["front_vs_reference"] == "interfoam"
    judged, _, _ = V.judge([_grid("interfoam", 0.0), _grid("gerris", 0.01)])
    foam = next(r for r in judged if r["solver"] == "interfoam")
    assert foam["metrics"]["front_vs_reference"] is None
    assert not any(g["metric"] == "front_vs_reference" for g in foam["gates"])
    assert "own output" in foam["metric_notes"]["front_vs_reference"]


def test_an_unconfirmed_grid_reference_is_reported_but_is_not_a_gate():
    foam, gerris = _grid("interfoam", 0.0), _grid("gerris", 0.05)
    gerris["series"]["front"]["y"] = [0.07, 0.12, 0.18]  # a front far from interFoam's
    judged, cross, _ = V.judge([foam, gerris])
    [row] = [c for c in cross if c["metric"] == "front_vs_reference"]
    assert not row["agree"]
    [g] = next(r for r in judged if r["solver"] == "gerris")["gates"]
    assert not g["counts"] and g["verdict"] == "not a gate" and "not confirmed" in g["note"]


@pytest.mark.parametrize("entry, message", [
    ({"metric": "m", "cause": "c", "established": "e"}, "known_failure 1: missing 'method'"),
    ({"method": "sph-wcsph", "metric": "m", "cause": "c", "established": "e",
      "level": [{"across": 30, "status": "blown", "value": 1, "spread": 0,
                 "spread_from": "x"}]}, "level 1: status must be one of ok, diverged"),
    ({"method": "sph-wcsph", "metric": "m", "cause": "c", "established": "e",
      "level": [{"across": 30, "status": "ok", "value": 1, "spread": -1,
                 "spread_from": "x"}]}, "spread must be a number >= 0"),
])
def test_a_bad_ledger_entry_is_a_one_line_error_naming_its_field(entry, message):
    with pytest.raises(InputError, match=message):
        parse({}, "poiseuille", {"known_failure": [entry]})


def test_every_case_ledger_reads_and_every_sph_entry_names_its_cause():
    from validation.case import case_names

    for name in case_names():
        for known in case_verdict(name).known:
            assert known.cause and known.established, (name, known.method, known.metric)
            # a level whose host build computed no value is bounded by the largest value
            # the other builds computed, and its spread is unbounded by construction
            assert all(math.isfinite(lv.spread) or "host_fastmath" in lv.not_computed_in
                       for lv in known.levels)


def test_the_ledger_is_rewritten_from_results_keeping_what_was_written_by_hand(
        tmp_path, monkeypatch):
    import tomllib

    from validation import ledger
    from validation import ledger_update as LG
    from validation.case import case_names

    for name in case_names():
        (tmp_path / name).mkdir()
    monkeypatch.setattr(LG, "case_dir", lambda name: tmp_path / name)
    monkeypatch.setattr(ledger, "case_dir", lambda name: tmp_path / name)
    (tmp_path / "poiseuille" / LG.LEDGER).write_text(LG.render_ledger([{
        "method": "sph-wcsph", "metric": "u_l2_steady", "cause": "walls", "established": "x",
        "level": [{"suite": "quick", "across": 12.0, "status": "ok", "value": 0.05,
                   "spread": 0.0, "spread_from": "y"},
                  {"suite": "full", "across": 30.0, "status": "ok", "value": 0.09,
                   "spread": 0.0, "spread_from": "y"}]}]))
    judged, _, _ = V.judge([_run(15, 0.5), _run(30, 0.01, gated=True), _run(60, 0.03)])
    out = judged[2]["out"]
    LG.write_ledgers(judged, {(out, "u_l2_steady"): (2e-4, "builds")}, "full")
    data = tomllib.loads((tmp_path / "poiseuille" / LG.LEDGER).read_text())
    [entry] = data["known_failure"]
    assert entry["cause"] == "walls" and entry["established"] == "x"
    assert [(lv["suite"], lv["across"], lv["value"], lv["spread"]) for lv in entry["level"]] \
        == [("full", 60.0, 0.03, 2e-4), ("quick", 12.0, 0.05, 0.0)]


@pytest.mark.parametrize("level, error, tighter, code", [
    (None, 0.01, False, 0),  # a pass
    (Level(30, "ok", 0.030, 0.001, "builds"), 0.0305, False, 0),  # known, within bound
    (None, 0.01, True, 1),  # a gate tightened below a passing value
    (Level(30, "ok", 0.029, 0.0005, "builds"), 0.0305, False, 1),  # bound tightened
    (Level(30, "ok", 0.030, 0.001, "builds"), 0.015, False, 1),  # the entry now passes
])
def test_validate_exits_by_the_verdicts(monkeypatch, tmp_path, capsys, level, error,
                                        tighter, code):
    import validation.report

    if level is not None:
        _ledger(monkeypatch, level)
    monkeypatch.setattr(validation.report, "write_report",
                        lambda *a: tmp_path / "index.html")
    gate = Gate("u_l2_steady", 0.005, "tightened") if tighter else GATE
    assert finish([_run(30, error, gated=True, gate=gate)], "code", False, tmp_path,
                    "") == code
    assert (tmp_path / "results.json").exists()
    assert ("fail the suite" in capsys.readouterr().out) == bool(code)


def _peer_run(across, error, status="ok"):
    r = _run(across, error, status, gated=True)
    return dict(r, solver="pysph", out=r["out"].replace("sph-", "pysph-"))


@pytest.mark.parametrize("peer_error, status, finding", [
    (0.01, "ok", "this implementation"), (0.5, "ok", "the method"),
    (0.5, "diverged", "not established: the peer's run diverged")])
def test_a_failing_gate_carries_its_peers_result_and_what_it_makes_of_it(peer_error,
                                                                         status, finding):
    judged, _, _ = V.judge([_run(30, 0.05, gated=True), _peer_run(30, peer_error, status)])
    [ours] = [g for r in judged if r["solver"] == "sph" for g in r["gates"]]
    assert ours["counts"] and not ours["pass"]
    p = ours["peer_result"]
    assert p["method"] == "pysph-wcsph" and p["value"] == peer_error
    assert p["finding"] == finding and p["pass"] == (status == "ok" and peer_error <= 0.02)
    [theirs] = [g for r in judged if r["solver"] == "pysph" for g in r["gates"]]
    assert not theirs["counts"]  # a second opinion never counts in the verdict


def test_the_ledgers_peer_fields_are_written_from_the_peers_runs(tmp_path, monkeypatch):
    import tomllib

    from validation import ledger
    from validation import ledger_update as LG

    (tmp_path / "poiseuille").mkdir()
    monkeypatch.setattr(LG, "case_dir", lambda name: tmp_path / name)
    monkeypatch.setattr(ledger, "case_dir", lambda name: tmp_path / name)
    level = {"suite": "full", "across": 30.0, "status": "ok", "value": 0.05, "spread": 0.0,
             "spread_from": "y"}
    (tmp_path / "poiseuille" / LG.LEDGER).write_text(LG.render_ledger([{
        "method": "sph-wcsph", "metric": "u_l2_steady", "cause": "walls", "established": "x",
        "peer": "not run yet", "level": [level]}]))
    judged, _, _ = V.judge([_run(30, 0.05, gated=True), _peer_run(30, 0.5)])
    LG.write_peers(judged, "full")
    [entry] = tomllib.loads((tmp_path / "poiseuille" / LG.LEDGER).read_text())["known_failure"]
    [written] = entry["level"]
    assert written["finding"] == "the method"
    assert written["peer"].startswith("pysph-wcsph at 30 across: 0.5")
    assert entry["cause"] == "walls" and written == dict(level, peer=written["peer"],
                                                         finding="the method")


def test_a_peer_run_at_another_resolution_is_no_second_opinion():
    judged, _, _ = V.judge([_run(30, 0.01, gated=True), _run(60, 0.05), _peer_run(30, 0.01)])
    [finer] = [g for r in judged if r["solver"] == "sph" and V.across(r) == 60
               for g in r["gates"]]
    assert finer["counts"] and not finer["pass"] and finer["peer_result"] is None


def test_a_run_scored_again_from_its_series_keeps_what_it_measured_on_its_fields():
    """The Taylor-Green vortex scores its decay from its series and its L1 error and
    disorder from the particles at the end: scored again from the series, the run keeps
    the latter, with their notes, and takes the series' values anew."""
    from validation.solvers.grid import rescored

    case = get_case("taylor_green")
    p = case.Params()
    t = [0.05 * k for k in range(41)]
    series = {"max_speed": {"t": t, "y": [math.exp(-1.5 * s) for s in t]},
              "kinetic_energy": {"t": t, "y": [math.exp(-3.0 * s) for s in t]}}
    run = {"status": "ok", "series": series, "params": {"dx": p.dx, "Re": p.Re},
           "metrics": {"decay_error": 9.0, "velocity_l1": 0.3, "neighbour_spread": 0.1,
                       "unfinished": 0.0},
           "metric_notes": {"neighbour_spread": "as measured"}}
    again = rescored(case, run)
    b = -8 * math.pi**2 / p.Re
    assert again["metrics"]["decay_error"] == pytest.approx(abs(-1.5 - b) / abs(b))
    assert {k: again["metrics"][k] for k in ("velocity_l1", "neighbour_spread",
                                              "unfinished")} == \
        {"velocity_l1": 0.3, "neighbour_spread": 0.1, "unfinished": 0.0}
    assert again["metric_notes"]["neighbour_spread"] == "as measured"
