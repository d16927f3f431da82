"""The Gerris solver: a real run of the drop, a missing or failing gerris2D ending as
``failed`` with the log's tail while the suite goes on, and the committed summary that
stands in when Gerris is not installed."""

import os
import shutil
import stat

import pytest

from validation.case import case_names, get_case, optional_part
from validation.job import Job
from validation.params import build_params
from validation.plan import sweep_jobs
from validation.solvers.gerris import SOLVER as GERRIS
from validation.solvers.gerris import render, run_gerris
from validation.suite import execute

pytestmark = pytest.mark.smoke
DROP = get_case("droplet_oscillation")


@pytest.mark.skipif(shutil.which("gerris2D") is None, reason="Gerris is not installed")
def test_the_drop_in_gerris_oscillates_with_lambs_period(tmp_path):
    result = run_gerris(DROP, build_params(DROP.Params, {}), 5, tmp_path)
    assert result["status"] == "ok", result["reason"]
    assert result["cells_across"] == pytest.approx(6.4)
    assert result["metrics"]["period_error"] < 0.05
    assert (tmp_path / "case" / "droplet_oscillation.gfs").exists()  # rerun it by hand
    assert all(g["pass"] for g in result["gates"])


def _fake_gerris(folder, script: str):
    folder.mkdir()
    fake = folder / "gerris2D"
    fake.write_text("#!/bin/sh\n" + script)
    fake.chmod(fake.stat().st_mode | stat.S_IEXEC)
    return folder


def test_a_failing_gerris_is_a_failed_run_and_the_suite_goes_on(tmp_path, monkeypatch):
    bin_dir = _fake_gerris(tmp_path / "bin", "echo 'gfs: parse error near Refine' >&2\n"
                                               "exit 3\n")
    monkeypatch.setenv("PATH", f"{bin_dir}{os.pathsep}{os.environ['PATH']}")
    monkeypatch.chdir(tmp_path)
    [job] = sweep_jobs(True, ["droplet_oscillation"], [GERRIS])
    result = execute(job)
    assert result["status"] == "failed"
    assert "exited with 3" in result["reason"] and "parse error" in result["reason"]
    assert (tmp_path / job.out / "result.json").exists()
    good = execute(Job("hydrostatic_column", "sph", "wcsph", str(tmp_path / "s"),
                       overrides={"dx": 0.1, "t_end": 0.01}, size=0.1))
    assert good["status"] == "ok"


def test_a_missing_gerris_says_how_to_install_it(tmp_path, monkeypatch):
    monkeypatch.setenv("PATH", str(tmp_path))
    result = run_gerris(DROP, build_params(DROP.Params, {}), 5, tmp_path / "out")
    assert result["status"] == "failed" and "apt-get install -y gerris" in result["reason"]


def test_the_committed_summary_holds_every_level_and_passes_at_the_finest():
    from cases.droplet_oscillation.gerris import LEVELS

    runs = [r for r in GERRIS.committed() if r["case"] == "droplet_oscillation"]
    assert sorted(r["level"] for r in runs) == sorted(LEVELS)
    [finest] = [r for r in runs if r["gated"]]
    assert finest["level"] == max(LEVELS) and finest["status"] == "ok"
    assert finest["gates"] and all(g["pass"] for g in finest["gates"]), finest["gates"]
    assert all(r["source"].startswith("committed summary") for r in runs)


GERRIS_CASES = [n for n in case_names() if optional_part(get_case(n), "gerris") is not None]


@pytest.mark.parametrize("name", GERRIS_CASES)
def test_each_gerris_set_up_renders_with_its_probe_points_inside_its_boxes(name):
    """The rendered files name as many boxes as they define, and every probe point lies
    inside the union of those boxes (Gerris would silently skip a point outside)."""
    import numpy as np

    case = get_case(name)
    part = GERRIS.module(case)
    level = min(part.LEVELS)
    files = dict(render(case, part, build_params(case.Params, {}), level))
    boxes = getattr(part, "BOXES", (1, 1))
    sims = [text for n, text in files.items() if n.endswith(".gfs")]
    for gfs in sims:
        header = next(line for line in gfs.splitlines() if "GfsSimulation" in line)
        count = sum(line.startswith("GfsBox") for line in gfs.splitlines())
        assert int(header.split()[0]) == count == np.prod(boxes)
    side = float(sims[0].split("L = ")[1].split()[0])
    for n, text in files.items():
        if n.endswith(".points"):
            xyz = np.loadtxt(text.splitlines(), ndmin=2)
            assert len(xyz) > 0 and any(n.removesuffix(".points") in gfs for gfs in sims)
            for axis, along in enumerate(boxes):
                assert (xyz[:, axis] > -side / 2).all(), (n, axis)
                assert (xyz[:, axis] < (along - 0.5) * side).all(), (n, axis)
            if len(boxes) == 2:  # a 2D set-up's points lie in the plane z = 0
                assert (xyz[:, 2] == 0).all(), n


def test_an_output_location_file_is_read_as_one_table_per_time(tmp_path):
    from validation.gerris.read import location

    path = tmp_path / "probe"
    path.write_text("# 1:t 2:x 3:y 4:z 5:P 6:T\n0 0.1 0 0 5 1\n0 0.2 0 0 4 0\n"
                    "0.5 0.1 0 0 6 1\n0.5 0.2 0 0 3 0.5\n")
    times, tables = location(path)
    assert times == [0.0, 0.5]
    assert tables[1]["P"].tolist() == [6.0, 3.0] and tables[0]["x"].tolist() == [0.1, 0.2]


@pytest.mark.skipif(shutil.which("gerris2D") is None, reason="Gerris is not installed")
def test_poiseuille_in_gerris_converges_at_second_order(tmp_path):
    """The start-up flow between plates, periodic along x: the steady error against the
    parabola falls by about 4 per level (a first-order error would fall by 2)."""
    case = get_case("poiseuille")
    params = build_params(case.Params, {})
    coarse, fine = (run_gerris(case, params, level, tmp_path / str(level)) for level in (3, 4))
    assert coarse["status"] == fine["status"] == "ok", (coarse["reason"], fine["reason"])
    ratio = coarse["metrics"]["u_l2_steady"] / fine["metrics"]["u_l2_steady"]
    assert ratio > 3.0, ratio
    assert fine["metrics"]["v_max_cross"] < 1e-6


def test_sweep_gerris_refuses_a_level_outside_the_range_in_one_line(capsys):
    from validation.cli import main

    assert main(["sweep", "poiseuille", "--solver", "gerris", "--level", "2"]) == 2
    err = capsys.readouterr().err.strip()
    assert err == "error: --level must be an integer from 3 to 12, got '2'"
