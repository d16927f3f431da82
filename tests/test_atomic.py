"""A run killed with SIGKILL at any moment leaves nothing that passes for a finished file
while being truncated, and no temporary where a reader would take it for a result; a
rerun into the same folder completes the run."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import meshio
import pytest

from sph.output import read_pvd

ROOT = Path(__file__).resolve().parents[1]
pytestmark = pytest.mark.smoke
CMD = [sys.executable, "-m", "validation", "run", "hydrostatic_column", "--dx", "0.05",
       "--set", "t_end=0.6", "--quiet", "--out"]


def _check_folder(out: Path) -> None:
    for path in out.iterdir():
        assert path.name.startswith(".") or ".tmp" not in path.name, path.name
    for vtu in out.glob("snap_*.vtu"):
        mesh = meshio.read(vtu)
        assert len(mesh.points) > 0 and "pressure" in mesh.point_data, vtu.name
    if (out / "snapshots.pvd").exists():
        for _, frame in read_pvd(out / "snapshots.pvd"):
            assert meshio.read(frame).points.size, frame
    if (out / "result.json").exists():
        assert json.loads((out / "result.json").read_text())["status"]
    if (out / "log.csv").exists():
        assert (out / "log.csv").read_text().endswith("\n")


def test_sigkill_at_several_points_then_a_rerun_completes(tmp_path):
    out = tmp_path / "run"
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    first = subprocess.run(CMD + [str(out)], env=env, capture_output=True, text=True,
                           timeout=600)  # a whole run, for its duration and a result
    assert first.returncode == 0, first.stderr
    whole = json.loads((out / "result.json").read_text())["wall_s"]
    (out / "result.json").unlink()
    kills = 0
    for fraction in (0.25, 0.6, 0.9):
        proc = subprocess.Popen(CMD + [str(out)], env=env, stdout=subprocess.DEVNULL,
                                stderr=subprocess.DEVNULL)
        # past start-up (the new process has written its first snapshot), then a share
        # of the stepping, while it writes snapshots every 1/40 of the run
        started = time.time()
        pvd = out / "snapshots.pvd"
        while proc.poll() is None and not (pvd.exists() and pvd.stat().st_mtime > started):
            time.sleep(0.005)
        time.sleep(fraction * whole)
        if proc.poll() is None:
            proc.send_signal(signal.SIGKILL)
            kills += 1
        proc.wait(timeout=60)
        _check_folder(out)
    assert kills >= 2, "the run finished before it could be killed; make it longer"
    rerun = subprocess.run(CMD + [str(out)], env=env, capture_output=True, text=True,
                           timeout=600)
    assert rerun.returncode == 0, rerun.stderr
    _check_folder(out)
    assert json.loads((out / "result.json").read_text())["status"] == "ok"
    assert not list(out.glob(".*.tmp*")), "the rerun clears the killed writers' temporaries"
