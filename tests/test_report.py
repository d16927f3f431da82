"""The quick validate pipeline end to end: runs, results.json, the HTML report with every
image and link present, and the pages loaded in headless Chromium (screenshot saved)."""

import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from validation.case import case_names, get_case
from validation.solvers.pysph import SOLVER as PYSPH

ROOT = Path(__file__).resolve().parents[1]
pytestmark = pytest.mark.smoke


def test_validate_writes_results_and_exits_by_the_gates(quick_report):
    work, proc = quick_report
    data = json.loads((work / "reports" / "results.json").read_text())
    assert set(data) == {"runs", "summary", "cross_check", "peer_check"}
    summary = data["summary"]
    assert summary["runs"] == len(data["runs"]) > 100
    cases = {r["case"] for r in data["runs"]}
    assert cases == set(case_names())
    assert {r["solver"] for r in data["runs"]} >= {"sph", "interfoam", "gerris", "pysph"}
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-2000:]
    assert summary["gates_red"] == 0 and summary["gates"] == sum(summary["verdicts"].values())


def test_the_peers_are_second_opinions_paired_with_their_methods(quick_report):
    """The peer codes (here the stand-in, still water) run every case they express; their
    gates never count in the verdict; the summary page pairs each scheme with its peer."""
    work, _ = quick_report
    data = json.loads((work / "reports" / "results.json").read_text())
    peers = [r for r in data["runs"] if r["solver"] == "pysph"]
    expressed = {n for n in case_names() if PYSPH.expresses(get_case(n))}
    assert "hydrostatic_column" in expressed and {r["case"] for r in peers} == expressed
    assert not any(g.get("counts") for r in peers for g in r["gates"])
    pairs = {(c["case"], tuple(c["methods"])) for c in data["peer_check"]}
    assert ("hydrostatic_column", ("sph-wcsph", "pysph-wcsph")) in pairs
    column = next(c for c in data["peer_check"] if c["case"] == "hydrostatic_column"
                  and c["methods"][1] == "pysph-wcsph")
    assert column["passes"][1] and column["measured"]
    # the drop's peer runs in a surrounding fluid: shown, but it decides nothing
    drop = [c for c in data["peer_check"] if c["case"] == "droplet_oscillation"
            and c["methods"] == ["sph-wcsph", "pysph-csf"]]
    assert drop and all("two-phase" in c["differs"] for c in drop)
    page = (work / "reports" / "index.html").read_text()
    assert "SPH against its peer" in page and "pysph-wcsph" in page
    failing = [g for r in data["runs"] for g in r["gates"] if g.get("counts")
               and not g["pass"] and r["solver"] == "sph"]
    assert failing and all("peer_result" in g for g in failing)


def _local_refs(html: str) -> list:
    return [r for r in re.findall(r'(?:src|href)="([^"#]+)"', html)
            if not re.match(r"[a-z]+:", r)]


def test_every_page_image_and_link_exists(quick_report):
    work, _ = quick_report
    reports = work / "reports"
    pages = [reports / "index.html"] + [reports / f"{c}.html" for c in case_names()]
    for page in pages:
        html = page.read_text()
        refs = _local_refs(html)
        assert refs, page
        missing = [r for r in refs if not (reports / r).exists()]
        assert not missing, (page.name, missing)
    index = (reports / "index.html").read_text()
    assert "Stability maps" in index and "stability_wcsph_cfl_c0.png" in index
    assert "Thread counts" in index
    assert "Scheme variants" in index and "clamped+akinci" in index
    assert re.search(r'href="\.\./runs/dam_break/sph-muller-[^"]*-eosclamped/result.json"',
                     index)


def test_thread_runs_used_the_thread_counts_they_compare(quick_report):
    """The 1- and 2-thread runs really ran on 1 and 2 threads (numba.get_num_threads()
    in their provenance), and only then does the page call them bitwise identical."""
    import numba

    if (os.cpu_count() or 1) < 2 or numba.config.NUMBA_NUM_THREADS < 2:
        pytest.skip("one core (or NUMBA_NUM_THREADS=1): two thread counts cannot be compared")
    work, _ = quick_report
    runs = json.loads((work / "reports" / "results.json").read_text())["runs"]
    used = sorted((r["scheme"], r["provenance"]["threads"]) for r in runs
                  if r.get("group") == "threads")
    assert used == [("dfsph", 1), ("dfsph", 2), ("muller", 1), ("muller", 2), ("wcsph", 1),
                    ("wcsph", 2)]
    index = (work / "reports" / "index.html").read_text()
    assert index.count("bitwise identical") == 3 and "not compared" not in index


def test_pages_load_in_headless_chromium(quick_report):
    browser = shutil.which("chromium") or shutil.which("chromium-browser")
    if browser is None:
        pytest.skip("Chromium is not installed (apt-get install -y chromium): the browser "
                    "check was NOT run")
    from browser_check import inspect, serve

    work, _ = quick_report
    reports = work / "reports"
    server = serve(reports)
    try:
        for name in ["index", *case_names()]:
            seen = inspect(browser, reports, server, f"{name}.html", work / "profile")
            assert seen["h1"] == 1 and seen["images"] > 0, (name, seen)
            assert not seen["undecoded"], (name, seen["undecoded"])
            assert all(rows > 0 for rows in seen["gate_rows"]), (name, seen["gate_rows"])
            assert not seen["console_errors"], (name, seen["console_errors"])
            if name == "index":
                assert seen["gate_rows"], "the summary page has a gate table"
                _check_matrix(seen["matrix"], work)
    finally:
        server.shutdown()
    flags = ["--headless", "--no-sandbox", "--disable-gpu", "--allow-file-access-from-files"]
    shot = reports / "screenshot_index.png"
    subprocess.run([browser, *flags, f"--screenshot={shot}", "--window-size=1200,2400",
                    (reports / "index.html").as_uri()], capture_output=True, timeout=120)
    assert shot.exists() and shot.stat().st_size > 10_000


def _check_matrix(matrix: dict, work: Path) -> None:
    """The summary page opens on the verdict matrix, with a cell for every case and
    every method that ran it at its gate resolution."""
    from validation.verdict import method

    runs = json.loads((work / "reports" / "results.json").read_text())["runs"]
    gated = [r for r in runs if r.get("group") == "sweep" and r.get("gated")]
    methods = {method(r) for r in gated}
    assert matrix and matrix["first"], "the summary page opens on the verdict matrix"
    assert matrix["methods"] == len(methods) and len(methods) >= 8
    assert matrix["cases"] == [c for c in case_names() if any(r["case"] == c for r in gated)]
    assert matrix["cells"] == [len(methods)] * len(matrix["cases"])


def test_report_command_rewrites_the_pages_from_results_json(quick_report):
    work, _ = quick_report
    index = work / "reports" / "index.html"
    index.unlink()
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    proc = subprocess.run([sys.executable, "-m", "validation", "report"], cwd=work, env=env,
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert index.exists() and "Stability maps" in index.read_text()


def test_time_to_accuracy_takes_each_methods_cheapest_run_within_the_gate():
    from validation.report.accuracy import time_to_accuracy

    def run(scheme, dx, err, wall, status="ok"):
        return {"case": "hydrostatic_column", "solver": "sph", "scheme": scheme,
                "params": {"H": 1.0, "dx": dx}, "status": status, "wall_s": wall,
                "metrics": {"pressure_l2": err}, "group": "sweep"}

    sweep = [run("wcsph", 1 / 15, 0.02, 1.0), run("wcsph", 1 / 30, 0.008, 5.0),
             run("wcsph", 1 / 60, 0.004, 40.0), run("dfsph", 1 / 15, 0.5, 0.5),
             run("dfsph", 1 / 30, 0.009, 3.0, status="diverged"),
             run("dfsph", 1 / 60, 0.2, 9.0)]
    [t] = time_to_accuracy(sweep)
    assert t["metric"] == "pressure_l2" and t["limit"] == 0.01
    rows = {r["method"]: r for r in t["rows"]}
    assert rows["sph-wcsph"]["wall_s"] == 5.0 and round(rows["sph-wcsph"]["across"]) == 30
    # a diverged run does not count, however small its error
    assert rows["sph-dfsph"]["wall_s"] is None and rows["sph-dfsph"]["best_error"] == 0.2
    assert t["fastest"] == "sph-wcsph"


@pytest.mark.unit
def test_time_to_every_gate_needs_one_resolution_that_meets_them_all():
    from cases.hydrostatic_column import GATES
    from validation.report.accuracy import time_to_accuracy

    engineering = [g for g in GATES if g.engineering][:3]

    def run(solver, dx, err, wall, passes, status="ok"):
        gates = [{"metric": g.metric, "limit": g.limit, "pass": ok}
                 for g, ok in zip(engineering[:len(passes)], passes, strict=True)]
        return {"case": "hydrostatic_column", "solver": solver, "scheme": "wcsph",
                "params": {"H": 1.0, "dx": dx}, "status": status, "wall_s": wall,
                "metrics": {"pressure_l2": err}, "group": "sweep", "gates": gates}

    # the cheapest run within the main gate misses another gate; the next meets them all
    sweep = [run("sph", 1 / 15, 0.005, 1.0, (True, False, True)),
             run("sph", 1 / 30, 0.004, 5.0, (True, True, True)),
             run("sph", 1 / 20, 0.003, 2.0, (True, True, True), status="diverged"),
             run("pysph", 1 / 30, 0.002, 3.0, (True, True, False)),
             dict(run("gerris", 1 / 30, 0.002, 4.0, ()), cells_across=32),
             run("sph", 1 / 30, 0.001, 0.5, ())]
    # a graphics scheme judged on a gate of its own (another limit) meets no engineering one
    sweep[-1].update(scheme="muller",
                     gates=[{"metric": "pressure_l2", "limit": 0.3, "pass": True}])
    [t] = time_to_accuracy(sweep)
    rows = {r["method"]: r for r in t["rows"]}
    assert rows["sph-wcsph"]["wall_s"] == 1.0 and rows["sph-wcsph"]["every_gate_s"] == 5.0
    assert round(rows["sph-wcsph"]["every_gate_across"]) == 30
    assert rows["pysph-wcsph"]["every_gate_s"] is None and rows["pysph-wcsph"]["gated"]
    assert rows["gerris"]["every_gate_s"] is None and not rows["gerris"]["gated"]
    assert not rows["sph-muller"]["gated"] and rows["sph-muller"]["wall_s"] == 0.5
    assert t["fastest"] == "sph-muller" and t["fastest_every_gate"] == "sph-wcsph"
    # a grid solver whose output is the main error's reference is listed for the gates
    reference = dict(run("interfoam", 1 / 30, None, 0.2, (True, True)), cells_across=30)
    reference["metrics"] = {}
    [t] = time_to_accuracy([*sweep, reference])
    assert t["fastest_every_gate"] == "interfoam" and t["fastest"] == "sph-muller"
    assert not {r["method"]: r for r in t["rows"]}["interfoam"]["reported"]
    # a gate whose reference is unconfirmed is not one of the gates to meet
    sweep[3]["gates"][2]["verdict"] = "not a gate"
    assert sweep[3]["gates"][2]["pass"] is False
    [t] = time_to_accuracy(sweep)
    assert t["fastest_every_gate"] == "pysph-wcsph"
    # a coarse level that meets every gate where a finer one fails does not count
    sweep.append(run("pysph", 1 / 60, 0.002, 9.0, (True, False)))
    [t] = time_to_accuracy(sweep)
    assert t["fastest_every_gate"] == "sph-wcsph"


@pytest.mark.unit
def test_a_damaged_snapshot_series_counts_as_none(tmp_path):
    from validation.report.snapshots import _has_snapshots

    frame = tmp_path / "s_0000.vtu"
    frame.write_text("<VTKFile/>")
    whole = ('<?xml version="1.0"?><VTKFile type="Collection"><Collection>'
             '<DataSet timestep="0.0" file="s_0000.vtu"/></Collection></VTKFile>')
    run = {"out": str(tmp_path), "snapshots": "snapshots.pvd"}
    (tmp_path / "snapshots.pvd").write_text(whole)
    assert _has_snapshots(run)
    (tmp_path / "snapshots.pvd").write_text(whole[: len(whole) // 2])  # half-written
    assert not _has_snapshots(run)
    (tmp_path / "snapshots.pvd").write_text(whole.replace("s_0000", "s_0001"))  # no frame
    assert not _has_snapshots(run)
    (tmp_path / "snapshots.pvd").write_bytes(b"\xff\xfe\x00binary")
    assert not _has_snapshots(run)
