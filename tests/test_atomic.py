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


def _frames(pvd: Path, since: float) -> int:
    """Snapshots listed in ``pvd`` by a writer that started after ``since`` (0 before)."""
    try:
        return len(read_pvd(pvd)) if pvd.stat().st_mtime > since else 0
    except (OSError, ValueError):
        return 0


def test_sigkill_at_several_points_then_a_rerun_completes(tmp_path):
    """Killed after 8, 20 and 35 of its 41 snapshots (by progress, not by a timer, so
    the points do not move with the machine's load), each time into the same folder."""
    out = tmp_path / "run"
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    kills = 0
    for frames in (8, 20, 35):
        started = time.time()
        proc = subprocess.Popen(CMD + [str(out)], env=env, stdout=subprocess.DEVNULL,
                                stderr=subprocess.DEVNULL)
        while proc.poll() is None and _frames(out / "snapshots.pvd", started) < frames:
            time.sleep(0.002)
        if proc.poll() is None:
            proc.send_signal(signal.SIGKILL)
            kills += 1
        assert proc.wait(timeout=60) in (0, -signal.SIGKILL)
        _check_folder(out)
    assert kills >= 2, "the run finished before it could be killed; make it longer"
    assert not (out / "result.json").exists(), "a killed run wrote no result"
    rerun = subprocess.run(CMD + [str(out)], env=env, capture_output=True, text=True,
                           timeout=600)
    assert rerun.returncode == 0, rerun.stderr
    _check_folder(out)
    assert json.loads((out / "result.json").read_text())["status"] == "ok"
    assert not list(out.glob(".*.tmp*")), "the rerun clears the killed writers' temporaries"


def test_a_write_cut_short_leaves_no_file_that_passes_for_finished(tmp_path, monkeypatch):
    """Each writer is cut off halfway through its bytes (as SIGKILL would): the final
    name never appears, and what is left is a hidden temporary."""
    import numpy as np

    from sph import output
    from validation import result

    def half_then_die(path, *args, **kwargs):
        Path(path).write_bytes(b"<?xml version='1.0'?><VTKFile")  # half a file
        raise SystemExit("killed while writing")

    monkeypatch.setattr(output.meshio, "write", half_then_die)
    x = np.zeros((3, 2))
    with pytest.raises(SystemExit):
        output.write_vtu(tmp_path / "snap_0001.vtu", x, x, np.ones(3), np.ones(3),
                         np.ones(3), np.zeros(3, int))

    def die(*args, **kwargs):
        raise SystemExit("killed before the rename")

    monkeypatch.setattr(output.os, "replace", die)
    monkeypatch.setattr(result.os, "replace", die)
    for write in (lambda: result.write_json(tmp_path / "result.json", {"status": "ok"}),
                  lambda: output.atomic_write_text(tmp_path / "snapshots.pvd", "<VTKFile/>"),
                  lambda: output.write_log(tmp_path / "log.csv", [(1, 0.1)], ("step", "t"))):
        with pytest.raises(SystemExit):
            write()
    names = sorted(p.name for p in tmp_path.iterdir())
    assert names and all(n.startswith(".") and ".tmp" in n for n in names), names
