"""Bad input gets a one-line error naming the field and exit code 2."""

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = pytest.mark.unit


def _run(*args):
    return subprocess.run([sys.executable, "-m", "validation", *args], capture_output=True,
                          text=True, timeout=120)


@pytest.mark.parametrize(
    "args,needle",
    [
        (["run", "dam_brake"], "unknown case 'dam_brake' (did you mean 'dam_break'?)"),
        (["run", "poiseuille", "--set", "nuu=1"], "unknown parameter 'nuu'"),
        (["run", "poiseuille", "--dx", "-1"], "dx must be > 0"),
        (["run", "poiseuille", "--dx", "abc"], "dx: expected float"),
        (["run", "poiseuille", "--t-end", "0"], "t_end must be > 0"),
        (["run", "poiseuille", "--scheme", "sphh"], "unknown scheme 'sphh'"),
        (["run", "poiseuille", "--solver", "lbm"], "unknown solver 'lbm'"),
        (["run", "poiseuille", "--dx", "0.5"], "too coarse"),
        (["run", "poiseuille", "--out", "/proc/forbidden"], "--out: cannot write"),
        (["run", "hydrostatic_column", "--scheme", "dfsph", "--option",
          "density_tolerance=0"], "density_tolerance must lie in (0, 1], got 0"),
        (["run", "hydrostatic_column", "--scheme", "dfsph", "--option", "cfl=1.5"],
         "cfl must lie in (0, 1] for dfsph, got 1.5"),
        (["sweep", "poisuille", "--dx", "1e-4"], "unknown case 'poisuille'"),
        (["sweep", "poiseuille", "--dx", "-1"], "--dx must be a positive finite number"),
        (["sweep", "poiseuille", "--dx", "0.5", "0.25"], "too coarse"),
        (["sweep", "poiseuille", "--dx", "1e-4", "1e-4"], "1e-4 given more than once"),
        (["report", "--markdown", "/nonexistent/results.md"], "--markdown: the folder"),
        (["sweep", "poiseuille"], "give --dx DX"),
        (["sweep", "poiseuille", "--solver", "interfoam", "--cells", "2"],
         "--cells must be an integer >= 4"),
        (["sweep", "poiseuille", "--solver", "sphh", "--dx", "1e-4"], "unknown solver"),
        (["run", "dam_break", "--solver", "pysph", "--option", "cfl=0.2"],
         "--solver pysph takes none"),
        (["run", "hydrostatic_column", "--scheme", "dfsph", "--option", "shifting=true"],
         "option 'shifting' belongs to the part sph.terms.shifting, which scheme dfsph "
         "does not use with these options; the part options it reads here: "
         "background_pressure, divergence_deficiency, solver_clamp"),
        (["run", "hydrostatic_column", "--scheme", "muller", "--option",
          "wall_suction=false"], "option 'wall_suction' belongs to the part "
                                 "sph.walls.dummy_adami"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(args, needle, capsys):
    """In this process (the command's own process is the dry-run test's): an error that
    escaped ``main`` as a traceback would fail the test with it."""
    from validation.cli import main

    try:
        code = main(list(args))
    except SystemExit as exc:  # argparse's own errors
        code = exc.code
    err = capsys.readouterr().err
    assert code == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0], err


def test_list_names_every_case_and_metric():
    proc = _run("list")
    assert proc.returncode == 0
    for name in ("hydrostatic_column", "poiseuille", "droplet_oscillation", "dam_break",
                 "dam_break_impact", "pressure_l2", "u_l2_steady", "period_error",
                 "front_mean_error"):
        assert name in proc.stdout


REFUSED = [
    (["run", "hydrostatic_column", "--solver", "interfoam", "--np", "0"],
     "--np must be an integer >= 1, got '0'"),
    (["run", "hydrostatic_column", "--solver", "interfoam", "--cells", "-5"],
     "--cells must be an integer >= 4"),
    (["run", "hydrostatic_column", "--solver", "interfoam", "--cells", "0"],
     "--cells must be an integer >= 4"),
    (["run", "hydrostatic_column", "--solver", "gerris", "--level", "0"],
     "--level must be an integer from 3 to 12"),
    (["run", "hydrostatic_column", "--solver", "gerris", "--level", "99"],
     "--level must be an integer from 3 to 12"),
    (["run", "hydrostatic_column", "--max-wall", "0.5"], "before it started: would take"),
    (["run", "dam_break", "--option", "hdx=1e9"], "its particles do not fit"),
]


@pytest.mark.parametrize("args,needle", REFUSED)
def test_a_dry_run_refuses_what_a_real_run_refuses(args, needle, tmp_path):
    """The same input, with and without ``--dry-run``: both one line with exit 2, the
    same reason."""
    dry, real = (_run(*args, *extra, "--out", str(tmp_path / "run"))
                 for extra in (["--dry-run"], []))
    for proc in (dry, real):
        lines = proc.stderr.strip().splitlines()
        assert proc.returncode == 2 and len(lines) == 1 and needle in lines[0], proc.stderr
    def same(text):  # the memory available moves between the two commands
        return re.sub(r"\d+(\.\d+)? GiB", "N GiB", text.replace("it would be refused",
                                                                "refused"))

    assert same(dry.stderr) == same(real.stderr)
    assert not (tmp_path / "run" / "result.json").exists()


@pytest.mark.smoke
def test_sweep_runs_a_case_at_each_dx_and_says_what_its_levels_show(tmp_path):
    dx0 = 1.0 / 30
    proc = subprocess.run([sys.executable, "-m", "validation", "sweep", "hydrostatic_column",
                           "--dx", str(dx0 * 3), str(dx0 * 2.5), str(dx0 * 2)],
                          capture_output=True, text=True, timeout=600, cwd=tmp_path)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    table = proc.stdout.split("pressure_l2 by resolution")[1]
    assert table.count(" ok ") == 3
    from validation.case import get_case
    from validation.report.analysis import across, noise_floor, observed_order

    results = [json.loads(p.read_text()) for p in
               (tmp_path / "runs" / "hydrostatic_column").glob("*/result.json")]
    conv = observed_order(sorted(results, key=across),
                          noise_floor(get_case("hydrostatic_column"))[0])
    if conv["reason"]:
        assert f"order not shown: {conv['reason']}" in table
    else:
        assert f"observed order {conv['order']:.2f} ± {conv['stderr']:.2f}" in table
    assert len(results) == 3


@pytest.mark.parametrize("order", (1.0, 2.0))
def test_sweep_prints_the_order_of_synthetic_results(order, monkeypatch, capsys):
    """``sweep`` on results of known order (the runs replaced by synthetic ones) prints
    that order."""
    import validation.suite
    from validation.sweep import run_sweep

    def fake_run_all(jobs, workers, estimates=None, scheduler=None, cores=1):
        return [{"case": j.case, "solver": "sph", "scheme": j.scheme, "status": "ok",
                 "params": {"L": 1e-3, "dx": j.overrides["dx"]}, "wall_s": 1.0, "steps": 10,
                 "metrics": {"u_l2_steady": 2.0 * (j.overrides["dx"] / 1e-3) ** order}}
                for j in jobs]

    monkeypatch.setattr(validation.suite, "run_all", fake_run_all)
    assert run_sweep("poiseuille", "sph", "wcsph", ["1e-4", "5e-5", "2.5e-5"]) == 0
    out = capsys.readouterr().out
    assert f"observed order {order:.2f}" in out, out


@pytest.mark.parametrize("content", ["[]", "null", '{"runs": 3}', "\udcff"])
def test_report_of_a_results_file_that_is_no_validate_is_one_line(tmp_path, content):
    (tmp_path / "reports").mkdir()
    (tmp_path / "reports" / "results.json").write_bytes(
        content.encode("utf-8", "surrogateescape"))
    env = {**os.environ, "PYTHONPATH": str(Path(__file__).resolve().parents[1])}
    proc = subprocess.run([sys.executable, "-m", "validation", "report"], cwd=tmp_path,
                          capture_output=True, text=True, timeout=120, env=env)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "reports/results.json" in lines[0], proc.stderr


def test_list_schemes_gives_each_summary_in_whole_sentences():
    proc = _run("list", "--schemes")
    heads = [line for line in proc.stdout.splitlines() if line[:1].isalpha() and ":" in line
             and not line.startswith("options")]
    assert {h.split(":")[0] for h in heads} == {"wcsph", "muller", "dfsph"}
    assert all(h.endswith(".") for h in heads), heads


def test_validate_help_lists_the_cases_it_takes():
    proc = _run("validate", "--help")
    from validation.case import case_names

    assert all(name in proc.stdout for name in case_names())


@pytest.mark.smoke
def test_a_run_with_set_takes_its_own_folder_beside_the_default(tmp_path):
    """The default run, then one with --set: both results are there, each its own."""
    for extra in ([], ["--set", "t_damp=0.3"]):
        proc = subprocess.run([sys.executable, "-m", "validation", "run", "hydrostatic_column",
                               "--dx", "0.1", "--quiet", *extra], capture_output=True,
                              text=True, timeout=300, cwd=tmp_path)
        assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    found = {p.parent.name: json.loads(p.read_text())["params"]["t_damp"]
             for p in (tmp_path / "runs" / "hydrostatic_column").glob("*/result.json")}
    assert sorted(found.values()) == [0.3, 0.5] and len(found) == 2, found


@pytest.mark.smoke
def test_a_gate_that_a_short_run_cannot_judge_says_so(tmp_path):
    proc = subprocess.run([sys.executable, "-m", "validation", "run", "poiseuille",
                           "--t-end", "0.05", "--quiet"], capture_output=True, text=True,
                          timeout=300, cwd=tmp_path)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    assert "gate u_l2_steady <= 0.02: not judged: not steady at t_end = 0.05 s" in proc.stdout
    assert "FAIL" not in proc.stdout


def test_a_sweep_whose_every_run_is_refused_says_so(monkeypatch, capsys):
    from validation.sweep import run_sweep

    assert run_sweep("poiseuille", "sph", "wcsph", ["1e-4", "5e-5"], max_wall=1e-3) == 1
    out = capsys.readouterr().out
    assert "2 of 2 runs refused before they started" in out
    assert "order not shown: no run was made" in out and "does not converge" not in out


def test_the_estimate_counts_the_wall_layers_that_grow_with_h():
    """With h / dx = 60 the walls hold most of the particles: the estimate, made at
    coarser spacings, is within a factor 2 of the run's own set-up."""
    from validation.case import get_case
    from validation.params import build_params
    from validation.preflight import sph_estimate

    case = get_case("dam_break")
    params = build_params(case.Params, {"dx": 0.0095})
    real = case.setup(params, "wcsph", {"hdx": 60.0}).particles.n
    est = sph_estimate(case, "wcsph", params, {"hdx": 60.0})["particles"]
    assert 0.5 <= est / real <= 2.0, (est, real)
    assert real > 5 * case.setup(params, "wcsph").particles.n  # the walls did grow


@pytest.mark.smoke
def test_sweep_takes_set_t_end_out_and_threads_and_records_the_threads(tmp_path):
    proc = subprocess.run([sys.executable, "-m", "validation", "sweep", "hydrostatic_column",
                           "--dx", "0.1", "0.08", "--set", "t_damp=0.2", "--t-end", "0.3",
                           "--threads", "2", "--out", str(tmp_path / "mine")],
                          capture_output=True, text=True, timeout=600, cwd=tmp_path)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    paths = list((tmp_path / "mine").glob("*/result.json"))
    assert len(paths) == 2 and not (tmp_path / "runs").exists()
    for path in paths:
        r = json.loads(path.read_text())
        assert r["params"]["t_damp"] == 0.2 and r["params"]["t_end"] == 0.3
        assert r["provenance"]["threads"] == 2 and "-set-" in path.parent.name


def test_a_dry_run_and_a_refused_run_take_no_pilot(monkeypatch, tmp_path, capsys):
    """A run on its own measures its estimate with a pilot of its own set-up, but only a
    run that may start: neither a dry run nor a run its bounds refuse runs one."""
    from validation import preflight
    from validation.cli import main

    def pilot(*_):
        raise AssertionError("a pilot ran")

    monkeypatch.setattr(preflight, "pilot", pilot)
    monkeypatch.chdir(tmp_path)  # no earlier run of the case here
    assert main(["run", "hydrostatic_column", "--scheme", "dfsph", "--dry-run"]) == 0
    assert "about" in capsys.readouterr().out
    assert main(["run", "hydrostatic_column", "--scheme", "dfsph", "--max-wall", "1e-3",
                 "--out", str(tmp_path / "run")]) == 2
    assert "refused before it started" in capsys.readouterr().err
