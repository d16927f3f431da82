"""The pre-flight estimates: particle counts near the real set-up's, steps from the step
limits, rates from ``make bench`` when it has run, and the refusals."""

import json

import pytest

from validation import preflight
from validation.case import case_names, get_case
from validation.params import InputError, build_params

pytestmark = pytest.mark.unit


@pytest.mark.parametrize("name", case_names())
def test_the_particle_estimate_is_near_the_set_up(name):
    case = get_case(name)
    params = build_params(case.Params, {})
    est = preflight.sph_estimate(case, "wcsph", params)
    real = case.setup(params, "wcsph").particles.n
    assert 0.6 < est["particles"] / real < 1.6, (est["particles"], real)
    assert est["steps"] > 10 and est["wall_s"] > 0 and est["memory_bytes"] > 0


def test_rates_come_from_the_latest_bench(tmp_path, monkeypatch):
    bench = tmp_path / "bench.json"
    bench.write_text(json.dumps({"scaling": {"marginal_bytes_per_particle": 384.0, "runs": [
        {"dim": 2, "particles": 10_000, "s_per_particle_step": 1.3e-7},
        {"dim": 2, "particles": 1_000_000, "s_per_particle_step": 2.3e-7},
        {"dim": 2, "particles": 100_000, "error": "killed"}]}}))
    monkeypatch.setattr(preflight, "BENCH", bench)
    assert preflight._bench_rates(2, 20_000) == (1.3e-7, 384.0, str(bench))
    assert preflight._bench_rates(2, 5e5)[0] == 2.3e-7
    assert "built-in" in preflight._bench_rates(3, 1e5)[2]  # no 3D row: the defaults


def test_refusals():
    est = {"memory_bytes": 2**30, "wall_s": 100.0}
    assert preflight.refusal(est) == ""
    assert "--max-wall 10" in preflight.refusal(est, max_wall=10)
    assert "--max-memory 0.5" in preflight.refusal(est, max_memory_gb=0.5)
    huge = {"memory_bytes": 1e15, "wall_s": 1.0}
    assert "available" in preflight.refusal(huge)


def test_a_step_limit_of_zero_is_a_clean_error():
    case = get_case("poiseuille")
    params = build_params(case.Params, {"nu": 1e300})
    with pytest.raises(InputError, match="viscous step limit"):
        preflight.sph_estimate(case, "wcsph", params)


@pytest.mark.smoke
@pytest.mark.parametrize("name, scheme", [("poiseuille", "wcsph"), ("dam_break", "dfsph")])
def test_the_estimate_holds_on_a_cold_and_a_warm_first_run(name, scheme, tmp_path):
    """A first run with an empty compiled-pass cache, then the same run again with the
    cache filled: measured over estimated wall time within 0.5 to 2 both times. The
    estimate is measured by a pilot of the run's own set-up, which compiles what the run
    then loads (no compilation left in the estimate); an implicit scheme with no earlier
    run of the case (none in this empty folder) takes its iterations from it."""
    import os
    import subprocess
    import sys

    env = dict(os.environ, SPH_CACHE_DIR=str(tmp_path / "cache"))
    ratios, estimates = [], []
    for _ in ("cold", "warm"):
        out = tmp_path / "run"
        proc = subprocess.run([sys.executable, "-m", "validation", "run", name, "--quiet",
                               "--scheme", scheme, "--out", str(out)], capture_output=True,
                              text=True, timeout=600, env=env, cwd=tmp_path)
        assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
        result = json.loads((out / "result.json").read_text())
        ratios.append(result["estimate_ratio"]["wall_s"])
        assert result["estimate_ratio"]["size"] == 1  # the pilot's set-up is the run's
        estimates.append(result["estimate"])
        (out / "result.json").unlink()  # the second run is made, not reused
    assert all(e["compile_s"] == 0 and e["pilot_steps"] == preflight.PILOT_STEPS
               and "pilot" in e["source"] for e in estimates), estimates
    if scheme == "dfsph":
        assert all(e["pilot_iterations"] > 1 and e["iterations_from"] == "pilot"
                   for e in estimates), estimates
    else:
        assert all(e["pilot_iterations"] == 0 for e in estimates), estimates
    assert estimates[0]["pilot_s"] > estimates[1]["pilot_s"]  # the cold pilot compiles
    assert all(0.5 <= r <= 2 for r in ratios), ratios


def test_an_implicit_scheme_s_estimate_takes_the_iterations_of_its_latest_run(tmp_path):
    import os

    paths = []
    for k, (status, iters) in enumerate([("ok", 10.0), ("ok", 40.0), ("diverged", 99.0)]):
        path = tmp_path / f"sph-dfsph-{k}" / "result.json"
        path.parent.mkdir()
        path.write_text(json.dumps({"status": status, "solver_iterations": {
            "density_iterations": {"mean": iters}, "divergence_iterations": {"mean": 2.0}}}))
        os.utime(path, (1000 + k, 1000 + k))
        paths.append(path)
    (tmp_path / "damaged.json").write_bytes(b"\xff\x00")
    assert preflight.iterations_seen([*paths, tmp_path / "damaged.json"]) == 42.0
    assert preflight.iterations_seen([tmp_path / "damaged.json"]) is None
    case = get_case("dam_break")
    params = build_params(case.Params, {})
    plain = preflight.sph_estimate(case, "dfsph", params)
    seen = preflight.sph_estimate(case, "dfsph", params, history=lambda: 42.0)
    explicit = preflight.sph_estimate(case, "wcsph", params, history=lambda: 42.0)
    assert seen["wall_s"] > plain["wall_s"]
    assert "pilot_iterations" not in plain  # a suite's estimate takes no pilot
    piloted = preflight.sph_estimate(case, "dfsph", params, history=lambda: None,
                                     pilot_run=True)
    assert piloted["pilot_iterations"] > 1 and piloted["iterations_from"] == "pilot"
    steady = preflight.sph_estimate(case, "dfsph", params, history=lambda: 2 * piloted[
        "pilot_iterations"], pilot_run=True)  # the earlier run's iterations scale the step
    assert steady["iterations_from"] == "history" and steady["wall_s"] > piloted["wall_s"]
    assert explicit["wall_s"] == preflight.sph_estimate(case, "wcsph", params)["wall_s"]
