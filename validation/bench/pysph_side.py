"""This project's ``wcsph`` and PySPH on the same dam break, side by side. PySPH lives in
its own ``.venv-peers`` (``pip install pysph``, built with the
machine's compiler), so it is never a dependency of the project; if it cannot be
installed, the benchmark says why and goes on without it.

Runs alternate A B A B: for each repetition and thread count, ours, then PySPH. Times
are the solver's own run time with compiling excluded: PySPH's "Run took" figure, and
the wall time of ``Simulation.run`` after a warm-up run has loaded the compiled passes.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import tempfile
from pathlib import Path
from statistics import median

import numba

from validation.bench import scene

SCRIPT = Path(__file__).with_name("peers") / "pysph_dam_break.py"


def peers_python() -> tuple[Path | None, str]:
    """The peers' python with PySPH importable (installed when missing), or None and
    the reason (``validation.solvers.peer``)."""
    from validation.solvers.peer import peers_python as python
    from validation.solvers.pysph import SOLVER

    why = SOLVER.missing()
    return (None, why) if why else (python(), "")


def run_pysph(py: Path, dx: float, threads: int) -> dict:
    """One PySPH run; the stock example at its own dx, the same scene through PySPH's
    scheme API (``peers/pysph_dam_break.py``) at any other."""
    out = Path(tempfile.mkdtemp(prefix="pysph-"))
    cmd = [str(Path(py).absolute()), str(SCRIPT.resolve()), "--dx", repr(dx),
           "--tf", repr(scene.T_END), "--out", str(out), "--threads", str(threads)]
    stock = abs(dx - scene.PYSPH_DX) < 1e-12
    if stock:
        cmd.append("--stock")
    env = {**os.environ, "OMP_NUM_THREADS": str(threads)}
    try:
        res = subprocess.run(cmd, capture_output=True, text=True, env=env, cwd=out)
    finally:
        shutil.rmtree(out, ignore_errors=True)
    lines = [ln for ln in res.stdout.splitlines() if ln.startswith("{")]
    if res.returncode != 0 or not lines:
        tail = (res.stderr or res.stdout).strip().splitlines()[-3:]
        return {"error": f"PySPH exited {res.returncode}: {' | '.join(tail)}"}
    data = json.loads(lines[-1])
    data["source"] = "pysph.examples.dam_break_2d" if stock else "peers/pysph_dam_break.py"
    return data


def run_ours(dx: float, threads: int) -> dict:
    """One run of the scene with ``wcsph`` on ``threads`` threads."""
    numba.set_num_threads(threads)
    sim = scene.simulation(dx)
    res, series = scene.run_to_end(sim, dx)
    return {"run_s": res.wall_s, "steps": res.steps, "status": res.status,
            "particles": sim.state.x.shape[0], "fluid": sim.nf, "series": series}


def side_by_side(dxs, thread_counts, reps: int, log=print) -> tuple[list, str]:
    """Rows of bench.json's ``pysph`` list, and a note (empty, or why PySPH is missing)."""
    py, note = peers_python()
    if py is None:
        log(f"bench: {note}; the PySPH comparison is skipped")
    rows = []
    for dx in dxs:
        run_ours(dx, max(thread_counts))  # warm-up: loads the compiled passes
        for threads in thread_counts:
            ours, theirs = [], []
            for rep in range(reps):
                ours.append(run_ours(dx, threads))
                log(f"bench: ours  dx={dx:g} threads={threads} rep {rep + 1}: "
                    f"{ours[-1]['run_s']:.2f} s")
                if py is not None:
                    theirs.append(run_pysph(py, dx, threads))
                    got = theirs[-1].get("run_s")
                    log(f"bench: pysph dx={dx:g} threads={threads} rep {rep + 1}: "
                        + (f"{got:.2f} s" if got else theirs[-1]["error"]))
            rows.append(_row(dx, threads, ours, theirs))
    return rows, note


def _row(dx, threads, ours, theirs) -> dict:
    ok = [r for r in theirs if "run_s" in r]
    ours_s = median(r["run_s"] for r in ours)
    pysph_s = median(r["run_s"] for r in ok) if ok else None
    mine = scene.score(**ours[-1]["series"])
    row = {
        "dx": dx, "threads": threads, "particles": ours[-1]["particles"],
        "fluid": ours[-1]["fluid"], "steps_ours": ours[-1]["steps"],
        "ours_s": ours_s, "ours_runs_s": [r["run_s"] for r in ours],
        "ours_front_err": mine["front_mean_error"], "ours_status": ours[-1]["status"],
        "ours_series": ours[-1]["series"],
        "pysph_s": pysph_s, "pysph_runs_s": [r["run_s"] for r in ok],
        "speedup": pysph_s / ours_s if pysph_s else None,
        "steps_pysph": None, "pysph_particles": None, "pysph_front_err": None,
        "pysph_errors": [r["error"] for r in theirs if "error" in r],
    }
    if ok:
        theirs_score = scene.score(**ok[-1]["series"])
        row.update(steps_pysph=ok[-1]["steps"], pysph_particles=ok[-1]["particles"],
                   pysph_fluid=ok[-1]["fluid"], pysph_front_err=theirs_score["front_mean_error"],
                   pysph_source=ok[-1]["source"], pysph_version=ok[-1]["version"],
                   pysph_series=ok[-1]["series"])
    return row
