"""The peer SPH codes as solvers, run with a stand-in for their python
(``fixtures/fake_peer.py``, still water): ``run --solver pysph`` and ``--solver
splishsplash`` write a ``result.json`` with the case's own metric names, scored by its
gates; a peer that fails, or is missing, ends in one line and the rest goes on. The real
codes run in ``make validate``."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import fake_peers

from cases.droplet_oscillation.analytic import drop_period_2d
from validation.case import get_case
from validation.solvers.registry import solver

ROOT = Path(__file__).resolve().parents[1]
pytestmark = pytest.mark.smoke


def _run(tmp_path, *args, peers=None, **env):
    environ = dict(os.environ, PYTHONPATH=str(ROOT), **env,
                   SPH_SUITE_PEERS=str(peers or fake_peers(tmp_path)))
    return subprocess.run([sys.executable, "-m", "validation", "run", *args, "--quiet"],
                          cwd=tmp_path, env=environ, capture_output=True, text=True,
                          timeout=600)


def test_the_column_in_pysph_is_scored_by_the_cases_own_metrics_and_gates(tmp_path):
    proc = _run(tmp_path, "hydrostatic_column", "--solver", "pysph", "--dx", "0.1",
                "--t-end", "0.6", "--out", "out")
    assert proc.returncode == 0, proc.stdout + proc.stderr
    r = json.loads((tmp_path / "out" / "result.json").read_text())
    case = get_case("hydrostatic_column")
    assert r["solver"] == "pysph" and r["scheme"] == "wcsph" and r["peer_of"] == "wcsph"
    assert set(r["metrics"]) == set(case.METRICS) | {"unfinished"}
    assert [g["metric"] for g in r["gates"]] == [g.metric for g in case.GATES]
    # still water at the hydrostatic start: the pressure is the case's own exact start
    assert r["metrics"]["pressure_l2"] < 1e-3 and r["gates"][0]["pass"]
    assert "pysph-wcsph: ok" in proc.stdout and "gate pressure_l2 <= 0.01: pass" in proc.stdout


def test_the_dam_break_in_splishsplash_dfsph_writes_the_cases_metrics(tmp_path):
    peer = solver("splishsplash")
    proc = _run(tmp_path, "dam_break", "--solver", "splishsplash", "--scheme", "dfsph",
                "--out", "out")
    r = json.loads((tmp_path / "out" / "result.json").read_text())
    if "GL" in peer.missing():  # the machine lacks the GL libraries it imports with
        assert r["status"] == "failed" and "apt-get install libgl1" in r["reason"]
        return
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert set(r["metrics"]) >= set(get_case("dam_break").METRICS) | {"unfinished"}
    assert {g["metric"] for g in r["gates"]} == {"front_speed_error", "front_vs_reference",
                                                 "height_mean_error"}
    assert not r["gates"][0]["pass"]  # still water has no surge front
    assert r["series"]["front"]["t"][0] == 0.0


def test_a_failing_peer_is_a_failed_run_with_its_log(tmp_path):
    proc = _run(tmp_path, "hydrostatic_column", "--solver", "pysph", "--dx", "0.1",
                "--out", "out", FAKE_PEER="--fail")
    assert proc.returncode == 1
    r = json.loads((tmp_path / "out" / "result.json").read_text())
    assert r["status"] == "failed" and "PySPH exited with 3" in r["reason"]
    assert "told to fail" in r["reason"] and not any(g["pass"] for g in r["gates"])
    assert "Traceback" not in proc.stderr


def test_a_missing_peer_says_so_in_one_line_and_the_run_ends_failed(tmp_path):
    proc = _run(tmp_path, "hydrostatic_column", "--solver", "pysph", "--dx", "0.1",
                "--out", "out", peers=tmp_path / "no-such-python")
    assert proc.returncode == 1 and "Traceback" not in proc.stderr
    r = json.loads((tmp_path / "out" / "result.json").read_text())
    assert r["status"] == "failed" and "pip install" in r["reason"]
    assert len(r["reason"].splitlines()) == 1


def test_the_drop_in_pysph_runs_in_a_surrounding_fluid_with_its_companion(tmp_path):
    proc = _run(tmp_path, "droplet_oscillation", "--solver", "pysph", "--dx", "0.125",
                "--out", "out")
    r = json.loads((tmp_path / "out" / "result.json").read_text())
    case = get_case("droplet_oscillation")
    assert r["scheme"] == "csf" and r["peer_of"] == "wcsph", proc.stdout + proc.stderr
    assert set(r["metrics"]) >= set(case.METRICS) | {"unfinished"}
    # Lamb's period with the same density outside the drop
    p = case.Params()
    assert r["metrics"]["period_ref"] == drop_period_2d(p.sigma, p.R, p.rho0, p.nu, p.rho0)
    assert r["fluid_particles"] == case.ellipse(case.Params(dx=0.125), 0.05).n
    assert r["particles"] > 4 * r["fluid_particles"]  # the surrounding fluid and walls
    # the companion drop at rest ran in the peer too: its start holds the Laplace jump
    # sigma / R against the surrounding fluid's p = 0, read from both phases
    assert (tmp_path / "out" / "at_rest" / "status.json").exists()
    assert r["metrics"]["laplace_jump_error"] < 1e-9


def test_the_drop_in_splishsplash_names_its_surface_tension_model(tmp_path):
    peer = solver("splishsplash")
    proc = _run(tmp_path, "droplet_oscillation", "--solver", "splishsplash", "--dx",
                "0.125", "--out", "out")
    r = json.loads((tmp_path / "out" / "result.json").read_text())
    if "GL" in peer.missing():  # the machine lacks the GL libraries it imports with
        assert r["status"] == "failed" and "apt-get install libgl1" in r["reason"]
        return
    assert r["status"] == "ok", proc.stdout + proc.stderr
    assert r["surface_tension"] == "Jeske et al. 2023"
    assert (tmp_path / "out" / "at_rest" / "status.json").exists()
    assert "model coefficient" in peer.differs(get_case("droplet_oscillation"), "dfsph")


def test_a_case_a_peer_cannot_express_is_left_out_of_its_runs():
    assert {j.scheme for j in solver("pysph").jobs("droplet_oscillation", False)} == {"csf"}
    assert solver("splishsplash").jobs("poiseuille", quick=False) == []
    full = {j.scheme for j in solver("pysph").jobs("dam_break", quick=False)}
    quick = {j.scheme for j in solver("pysph").jobs("dam_break", quick=True)}
    assert full == {"wcsph", "edac"} and quick == {"wcsph"}  # a quick suite: the pairs
