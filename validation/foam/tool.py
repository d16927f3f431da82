"""OpenFOAM as a tool: its environment, whether its programs are on PATH, its version,
running a generated case folder's ``Allrun`` and reading from its log whether the run
finished (``validation.solvers.interfoam`` is the solver built on it)."""

from __future__ import annotations

import functools
import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

from validation.foam.generate import write_case
from validation.result import tail

FOAM_DIR = "/usr/share/openfoam"
TOOLS = ("blockMesh", "interFoam")

def foam_env() -> dict:
    env = dict(os.environ)
    env.setdefault("WM_PROJECT_DIR", FOAM_DIR)
    env.update(OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               PYTHON=sys.executable, OMP_NUM_THREADS="1")
    return env


def missing_tools(nprocs: int = 1) -> list:
    tools = TOOLS + (("decomposePar", "mpirun", "reconstructPar") if nprocs > 1 else ())
    return [t for t in tools if shutil.which(t) is None]


def foam_version() -> str:
    """The API line interFoam prints, e.g. 'OpenFOAM-v1912'; '' when it is not installed."""
    return _version(shutil.which("interFoam"))


@functools.cache
def _version(tool: str | None) -> str:
    if tool is None:
        return ""
    out = subprocess.run([tool, "-help"], capture_output=True, text=True,
                         env=foam_env(), timeout=60).stdout
    m = re.search(r"Using:\s*OpenFOAM-(\S*)\s*\((\d+)\)", out)
    return f"v{m.group(2)}" if m else "unknown"


def _log_failure(case_dir: Path, t_end: float) -> str:
    """Why the interFoam log shows the run did not finish ('' when it did)."""
    log = case_dir / "log.interFoam"
    text = log.read_text(errors="replace") if log.exists() else ""
    if "FOAM FATAL" in text:
        return "interFoam reported a fatal error"
    times = re.findall(r"^Time = (\S+)$", text, flags=re.M)
    if not times:
        return "interFoam made no time step"
    # interFoam stops once t >= endTime - dt/2, so the last step may fall just short.
    ended = re.search(r"^End$", text, flags=re.M) is not None
    if not ended or float(times[-1]) < 0.99 * t_end:
        return f"interFoam stopped at t = {times[-1]} of {t_end:g}"
    if re.search(r"\bnan\b", text, flags=re.I):
        return "non-finite values in the interFoam log (diverged)"
    return ""


def run_case(spec, files, case_dir: Path, nprocs: int, timeout):
    """Write and run the generated case; returns (status, reason, wall)."""
    missing = missing_tools(nprocs)
    if missing:
        return ("failed", f"OpenFOAM tools not found on PATH: {', '.join(missing)} "
                "(install with: apt-get install -y openfoam)", 0.0)
    write_case(files, case_dir)
    start = time.perf_counter()
    try:
        proc = subprocess.run(["sh", "Allrun"], cwd=case_dir, env=foam_env(),
                              capture_output=True, text=True, timeout=timeout)
        failed_rc = proc.returncode
    except subprocess.TimeoutExpired:
        failed_rc = "timeout"
    wall = time.perf_counter() - start
    why = _log_failure(case_dir, spec.t_end)
    if failed_rc or why:
        logs = sorted(case_dir.glob("log.*"), key=lambda p: p.stat().st_mtime)
        last = logs[-1] if logs else case_dir / "log.interFoam"
        return ("failed", f"{why or f'Allrun exited with {failed_rc}'}; last lines of "
                f"{last.name}:\n{tail(last)}", wall)
    return "ok", "", wall


def steps(case_dir: Path) -> int:
    log = case_dir / "log.interFoam"
    if not log.exists():
        return 0
    return len(re.findall(r"^Time = ", log.read_text(errors="replace"), flags=re.M))
