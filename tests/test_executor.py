"""The suite's runs on Dask: results bitwise identical to runs made in-process, the same
on a scheduler started by hand, a lost worker's run retried once, and a run whose
workers are all lost twice marked failed without hanging."""

import contextlib
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from sph.schemes import variant_of
from validation.plan import sweep_jobs
from validation.solvers.registry import own
from validation.suite import execute

ROOT = Path(__file__).resolve().parents[1]
pytestmark = pytest.mark.smoke
LONG_RUN = ("dam_break", "0.003429")  # about 5 s on one core: time to kill its worker


def test_quick_suite_on_the_local_cluster_matches_runs_made_in_process(quick_report,
                                                                       tmp_path, monkeypatch):
    work, _ = quick_report
    data = json.loads((work / "reports" / "results.json").read_text())
    picked = [j for j in sweep_jobs(True, solvers=[own()]) if j.gated
              and j.scheme == "wcsph" and variant_of(j.scheme, j.scheme_overrides) == "plain"
              and j.case in ("hydrostatic_column", "poiseuille", "dam_break")]
    assert len(picked) == 3
    monkeypatch.chdir(tmp_path)
    for job in picked:
        mine = execute(job)
        theirs = next(r for r in data["runs"] if r.get("out") == job.out)
        assert not mine["reused"] and mine["metrics"] == theirs["metrics"], job.out


@pytest.fixture(scope="module")
def scheduler(tmp_path_factory):
    """A scheduler and two single-core workers started as a user would, by hand (their
    nanny restarts a worker that a test kills)."""
    file = tmp_path_factory.mktemp("dask") / "scheduler.json"
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    procs = [subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_scheduler",
                               "--scheduler-file", str(file), "--port", "0",
                               "--no-dashboard"], env=env, stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL)]
    for _ in range(100):
        if file.exists() and file.read_text().strip():
            break
        time.sleep(0.2)
    address = json.loads(file.read_text())["address"]
    procs.append(subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_worker",
                                   address, "--nworkers", "2", "--nthreads", "1",
                                   "--resources", "cores=1", "--no-dashboard"], env=env,
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
    from distributed import Client

    client = Client(address, timeout="30s")
    client.wait_for_workers(2, timeout=60)
    yield address, client
    client.close()
    for p in reversed(procs):
        p.terminate()
        p.wait(timeout=30)


def _sweep(cwd, *args):
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    return subprocess.Popen([sys.executable, "-m", "validation", "sweep", *args], cwd=cwd,
                            env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            text=True)


def _result(cwd, case):
    [path] = (Path(cwd) / "runs" / case).glob("sph-wcsph-*/result.json")
    return json.loads(path.read_text())


def test_a_scheduler_started_by_hand_gives_the_same_results(scheduler, tmp_path):
    address, _ = scheduler
    (tmp_path / "here").mkdir()
    (tmp_path / "there").mkdir()
    local = _sweep(tmp_path / "here", "poiseuille", "--dx", "0.0001")
    remote = _sweep(tmp_path / "there", "poiseuille", "--dx", "0.0001", "--scheduler", address)
    assert local.wait(timeout=300) == 0 and remote.wait(timeout=300) == 0
    a, b = _result(tmp_path / "here", "poiseuille"), _result(tmp_path / "there", "poiseuille")
    assert a["metrics"] == b["metrics"] and a["status"] == b["status"] == "ok"


def _starts(folder: Path) -> int:
    """The starts the job in ``folder`` has counted so far (0 before its first)."""
    for path in folder.rglob(".attempts"):
        with contextlib.suppress(OSError, ValueError):
            return int(path.read_text() or 0)
    return 0


def _kill_the_worker_running_it(client, folder: Path, start: int = 1, timeout=120.0,
                                avoid=()):
    """SIGKILL the worker process that is running the suite's job once the job has
    counted its ``start``-th start in ``folder`` (so the kill falls inside that run, not
    before or after it); the worker's address."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        busy = [w for w, keys in client.processing().items()
                if w not in avoid and any(str(k).startswith("run-") for k in keys)]
        if busy and _starts(folder) >= start:
            pid = client.run(os.getpid, workers=[busy[0]])[busy[0]]
            time.sleep(0.3)  # into the run (about 5 s), past its start
            os.kill(pid, signal.SIGKILL)
            return busy[0]
        time.sleep(0.02)
    raise AssertionError(f"the job never counted start {start} on a worker")


def test_a_lost_worker_is_replaced_and_its_run_retried(scheduler, tmp_path):
    address, client = scheduler
    (tmp_path / "killed").mkdir()
    (tmp_path / "undisturbed").mkdir()
    proc = _sweep(tmp_path / "killed", LONG_RUN[0], "--dx", LONG_RUN[1], "--scheduler",
                  address)
    _kill_the_worker_running_it(client, tmp_path / "killed")
    out, _ = proc.communicate(timeout=600)
    assert proc.returncode == 0, out[-2000:]
    calm = _sweep(tmp_path / "undisturbed", LONG_RUN[0], "--dx", LONG_RUN[1])
    assert calm.wait(timeout=600) == 0
    result = _result(tmp_path / "killed", LONG_RUN[0])
    assert result["status"] == "ok"
    assert "worker was lost" in result["provenance"]["retried"]
    assert result["metrics"] == _result(tmp_path / "undisturbed", LONG_RUN[0])["metrics"]
    assert not list((tmp_path / "killed" / "runs").rglob(".attempts"))


def test_a_run_whose_workers_die_twice_fails_and_the_command_ends(scheduler, tmp_path):
    address, client = scheduler
    start = time.monotonic()
    proc = _sweep(tmp_path, LONG_RUN[0], "--dx", LONG_RUN[1], "--scheduler", address)
    first = _kill_the_worker_running_it(client, tmp_path)
    _kill_the_worker_running_it(client, tmp_path, start=2, avoid=(first,))
    out, _ = proc.communicate(timeout=300)
    assert proc.returncode == 1, out[-2000:]
    assert "failed" in out and time.monotonic() - start < 300
