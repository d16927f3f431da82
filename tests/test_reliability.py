"""Reliability: divergence ends a run cleanly, SIGTERM leaves a consistent partial run
that a rerun completes, identical inputs give bitwise-identical results, and random
parameter sets never crash the parameter checks or the particle set-up."""

import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from sph.output import read_pvd
from validation.case import case_names, get_case
from validation.job import Job
from validation.params import InputError, build_params
from validation.runner import run_sph
from validation.suite import execute

ROOT = Path(__file__).resolve().parents[1]
pytestmark = pytest.mark.smoke


@pytest.mark.parametrize("scheme,opts", [("wcsph", {"cfl": 5.0, "force_coef": 5.0,
                                                    "visc_coef": 5.0}),
                                         ("muller", {"cfl": 5.0, "force_coef": 5.0})])
def test_a_run_over_its_stability_limit_ends_diverged_with_its_partial_output(
        scheme, opts, tmp_path):
    case = get_case("dam_break")
    params = build_params(case.Params, {"dx": case.Params().dx * 2})
    result = run_sph(case, scheme, params, tmp_path, show_progress=False,
                     scheme_overrides=opts)
    assert result["status"] == "diverged", result["status"]
    assert result["reason"]
    assert 0 < result["t_reached"] < params.t_end and result["steps"] > 0
    on_disk = json.loads((tmp_path / "result.json").read_text())
    assert on_disk["status"] == "diverged" and on_disk["steps"] == result["steps"]
    frames = read_pvd(tmp_path / "snapshots.pvd")
    assert frames[-1][0] == pytest.approx(result["t_reached"])  # a last snapshot at failure
    assert (tmp_path / "log.csv").read_text().count("\n") >= result["steps"]


def _run_cmd(out):
    return [sys.executable, "-m", "validation", "run", "dam_break", "--quiet",
            "--dx", str(0.05715 / 12), "--out", str(out)]


def test_sigterm_writes_interrupted_and_a_rerun_completes_it(tmp_path):
    out = tmp_path / "run"
    proc = subprocess.Popen(_run_cmd(out), stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    deadline = time.time() + 120
    while time.time() < deadline and len(list(out.glob("*.vtu"))) < 3:
        time.sleep(0.05)
    proc.send_signal(signal.SIGTERM)
    proc.wait(timeout=120)
    assert proc.returncode != 0
    result = json.loads((out / "result.json").read_text())
    assert result["status"] == "interrupted" and "SIGTERM" in result["reason"]
    assert result["t_reached"] < result["t_end"]
    assert not list(out.glob(".*.tmp*")), "no half-written files are left behind"
    frames = read_pvd(out / "snapshots.pvd")
    assert all((out / f).exists() for _, f in frames)
    dx = 0.05715 / 12
    job = Job("dam_break", "sph", "wcsph", str(out), overrides={"dx": dx}, size=dx)
    redone = execute(job)
    assert not redone["reused"] and redone["status"] == "ok"
    assert execute(job)["reused"]


def test_same_inputs_give_bitwise_identical_results(tmp_path):
    case = get_case("dam_break")
    params = build_params(case.Params, {"dx": case.Params().dx * 2, "t_end": 0.05})
    a = run_sph(case, "wcsph", params, tmp_path / "a", show_progress=False)
    b = run_sph(case, "wcsph", params, tmp_path / "b", show_progress=False)
    assert a["metrics"] == b["metrics"] and a["steps"] == b["steps"]
    assert a["series"] == b["series"]
    fa = (tmp_path / "a" / read_pvd(tmp_path / "a" / "snapshots.pvd")[-1][1]).read_bytes()
    fb = (tmp_path / "b" / read_pvd(tmp_path / "b" / "snapshots.pvd")[-1][1]).read_bytes()
    assert fa == fb


values = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-5, 5),
                   st.text(max_size=6), st.booleans())


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(name=st.sampled_from(case_names()), data=st.data())
def test_random_parameters_give_a_clean_error_or_a_valid_set_up(name, data):
    case = get_case(name)
    fields = [f for f in case.Params.__dataclass_fields__]
    keys = data.draw(st.lists(st.sampled_from(fields + ["bogus", "dX"]), max_size=3,
                              unique=True))
    overrides = {k: data.draw(values) for k in keys}
    if "dx" in overrides and isinstance(overrides["dx"], float):
        overrides["dx"] = abs(overrides["dx"]) % 0.2 or 0.01
    try:
        params = build_params(case.Params, overrides)
    except InputError as exc:
        assert "\n" not in str(exc) and str(exc)
        return
    n_across = getattr(params, case.SCALE) / params.dx
    if not math.isfinite(n_across) or n_across > 60 or \
            any(not math.isfinite(float(v)) or abs(float(v)) > 1e3
                for v in overrides.values() if isinstance(v, int | float)):
        return  # valid but too large to build here
    try:
        setup = case.setup(params, "wcsph")
    except InputError as exc:
        assert "\n" not in str(exc)
        return
    assert np.all(np.isfinite(setup.particles.x))


def test_a_fluid_particle_pushed_through_a_wall_ends_the_run_diverged(tmp_path):
    from validation.runner import build_simulation

    case = get_case("dam_break")
    params = build_params(case.Params, {"dx": case.Params().dx * 2})
    sim, _ = build_simulation(case, "wcsph", params)
    assert {(d, side) for d, side, _ in sim._walls} == {(0, -1), (0, 1), (1, -1)}
    sim.state.x[0, 0] = -1.5 * params.dx  # inside the left wall's particle layers
    res = sim.run(params.t_end)
    assert res.status == "diverged" and "passed through the wall at x0 = 0" in res.reason
    assert res.steps == 0


def test_a_fluid_particle_just_past_a_wall_face_is_flagged_and_the_run_goes_on():
    from validation.diagnosis import diagnose, past_wall
    from validation.runner import build_simulation

    case = get_case("dam_break")
    params = build_params(case.Params, {"dx": case.Params().dx * 2})
    sim, _ = build_simulation(case, "wcsph", params)
    sim.state.x[0, 0] = -0.2 * params.dx  # past the left face, within the tolerance
    res = sim.run(sim.t + 20 * 1e-5)
    assert res.status == "ok" and sim.past_wall["first_step"] == 0
    assert sim.past_wall["face"] == "x0 = 0" and sim.past_wall["depth"] > 0.1
    line = past_wall({"diagnosis": diagnose(sim, res.log)})
    assert line.startswith("fluid past the wall face x0 = 0 from t = 0 s (step 0)")


def test_no_fluid_particle_past_a_wall_face_is_no_flag():
    from validation.diagnosis import past_wall
    from validation.runner import build_simulation

    case = get_case("dam_break")
    params = build_params(case.Params, {"dx": case.Params().dx * 2})
    sim, _ = build_simulation(case, "wcsph", params)
    sim.run(sim.t + 20 * 1e-5)
    assert sim.past_wall == {} and past_wall({"diagnosis": {"past_wall": {}}}) == ""


def test_the_kinetic_energy_bound_is_configurable_and_ends_the_run(tmp_path):
    from sph.simulation import Health

    case = get_case("dam_break")
    params = build_params(case.Params, {"dx": case.Params().dx * 2})
    result = run_sph(case, "wcsph", params, tmp_path, show_progress=False,
                     health=Health(max_kinetic_energy=1e-3))
    assert result["status"] == "diverged"
    assert result["reason"].startswith("kinetic energy") and "exceeds 0.001" in result["reason"]
    assert 0 < result["t_reached"] < params.t_end
    assert result["health"]["max_kinetic_energy"] == 1e-3


def test_a_step_that_collapses_ends_the_run_diverged_with_its_time():
    """A particle whose speed runs away shortens every later step without end: once the
    step the limits set falls below min_step_ratio of the first, the run is diverged."""
    from validation.runner import build_simulation

    case = get_case("dam_break")
    params = build_params(case.Params, {"dx": case.Params().dx * 2})
    sim, _ = build_simulation(case, "wcsph", params)
    steps = iter([1e-4, 5e-5, 5e-9] + [1e-4] * 10)
    sim.choose_dt = lambda vmax, amax: (next(steps), "cfl", {})
    res = sim.run(1e-3)
    assert res.status == "diverged" and res.steps == 2
    assert res.reason.startswith("the time step (cfl limit) fell to 5e-09 s, below 0.0001")
    assert math.isclose(res.t, 1.5e-4)


@pytest.mark.parametrize("arg,words", [("max_energy=1", "unknown health bound 'max_energy'"),
                                       ("max_compression=-1", "must be >= 0"),
                                       ("every=often", "must be an integer >= 0")])
def test_bad_health_bounds_get_a_one_line_error(arg, words, tmp_path):
    res = subprocess.run([sys.executable, "-m", "validation", "run", "dam_break",
                          "--health", arg, "--out", str(tmp_path), "--quiet"],
                         capture_output=True, text=True)
    assert res.returncode == 2
    assert words in res.stderr and len(res.stderr.strip().splitlines()) == 1
    assert "Traceback" not in res.stderr


SWEEP = ["sweep", "dam_break", "--dx", "0.0016", "0.0015", "0.0014"]
VALIDATE = ["validate", "--quick", "--case", "dam_break"]


@pytest.mark.parametrize("command, sig, group, code", [(SWEEP, signal.SIGINT, True, 130),
                                                       (SWEEP, signal.SIGTERM, False, 143),
                                                       (VALIDATE, signal.SIGINT, True, 130)])
def test_a_signal_ends_a_sweep_in_one_line_with_its_runs_recorded_interrupted(
        command, sig, group, code, tmp_path):
    """Ctrl-C reaches the whole process group; SIGTERM may reach the command alone.
    Either way: one line, exit 128 + the signal, and each run left unfinished recorded
    as interrupted in its folder, which a rerun does again."""
    from validation.reuse import cached

    cmd = [sys.executable, "-m", "validation", *command]
    proc = subprocess.Popen(cmd, cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            start_new_session=True,
                            env=dict(os.environ, PYTHONPATH=str(ROOT)))
    deadline = time.time() + 240
    while time.time() < deadline and not list(tmp_path.glob("runs/*/*/snapshots.pvd")):
        time.sleep(0.1)
    os.killpg(proc.pid, sig) if group else proc.send_signal(sig)
    _, err = proc.communicate(timeout=120)
    lines = err.decode().strip().splitlines()
    assert proc.returncode == code and len(lines) == 1, err.decode()
    assert lines[0].startswith(f"interrupted by {signal.Signals(sig).name}")
    results = [json.loads(p.read_text()) for p in tmp_path.glob("runs/*/*/result.json")]
    assert len(results) >= 3 and "interrupted" in {r["status"] for r in results}
    for path in tmp_path.glob("runs/*/*/result.json"):
        if json.loads(path.read_text())["status"] == "interrupted":
            assert cached(path.parent, "any key") is None  # a rerun does it again
