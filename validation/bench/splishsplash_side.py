"""This project's ``dfsph`` and SPlisHSPlasH's DFSPH (Bender et al., the ``pysplishsplash``
wheel) on the same 2D dam break, side by side.

The scene is the bench's (``scene.py``): a column 1 wide and 2 high in a 4 x 4 tank, the
same particle spacing and end time, no viscosity, boundary particles of Akinci et al.
(2012) in both, a mean density error of 0.01% and a divergence error of 0.1%, at most
100 iterations. SPlisHSPlasH goes into ``.venv-peers`` (``pip install pysplishsplash``)
and imports only with the system's GL libraries preloaded (as its solver module says); if it
cannot be installed or imported, the part says why and the rest goes on. Runs alternate,
ours then theirs, at each thread count (``OMP_NUM_THREADS`` for SPlisHSPlasH); times are
the solvers' own, set-up excluded. Each side's front is sampled by the same rule and
scored by the same function against Martin & Moyce (1952).
"""

from __future__ import annotations

import json
import math
import shutil
import subprocess
import tempfile
from pathlib import Path
from statistics import median

import numba
import numpy as np

from sph import Domain, Simulation
from sph.particles import block
from sph.schemes import make_scheme
from validation.bench import scene
from validation.geometry import with_walls
from validation.runner import solver_stats

SCRIPT = Path(__file__).with_name("peers") / "splishsplash_dam_break.py"
TOLERANCE = 1e-4


def peers_python() -> tuple[Path | None, dict, str]:
    """The peers' python with SPlisHSPlasH importable (installed when missing), the
    environment that imports it (the GL libraries preloaded), or None and the reason
    (``validation.solvers.splishsplash``)."""
    from validation.solvers.peer import peers_python as python
    from validation.solvers.splishsplash import SOLVER

    why = SOLVER.missing()
    return (None, {}, why) if why else (python(), SOLVER.environment(), "")


def run_theirs(py: Path, env: dict, dx: float, threads: int) -> dict:
    out = Path(tempfile.mkdtemp(prefix="splishsplash-"))
    every = 0.02 * math.sqrt(scene.WIDTH / scene.G)
    cmd = [str(Path(py).absolute()), str(SCRIPT.resolve()), "--dx", repr(dx), "--tf",
           repr(scene.T_END), "--every", repr(every), "--tolerance", repr(TOLERANCE),
           "--out", str(out)]
    try:
        res = subprocess.run(cmd, capture_output=True, text=True, cwd=out,
                             env={**env, "OMP_NUM_THREADS": str(threads)})
        result = out / "result.json"
        if not result.exists():
            tail = (res.stderr or res.stdout).strip().splitlines()[-2:]
            return {"error": f"SPlisHSPlasH exited {res.returncode} before the end time: "
                             + " | ".join(tail)}
        return json.loads(result.read_text())
    finally:
        shutil.rmtree(out, ignore_errors=True)


def simulation(dx: float) -> Simulation:
    """The bench scene for ``dfsph``: the column on the lattice, Akinci boundary particles."""
    water = block((0.0, 0.0), (scene.WIDTH, scene.HEIGHT), dx, scene.RHO0)
    lo, hi = (0.0, 0.0), (scene.TANK, scene.TANK)
    parts = with_walls(water, "dfsph", None, lo, hi, dx, scene.RHO0, [(0, -1), (0, 1), (1, -1)])
    opts = dict(rho0=scene.RHO0, gravity=(0.0, -scene.G), nu=0.0,
                U=math.sqrt(2 * scene.G * scene.HEIGHT), density_tolerance=TOLERANCE)
    return Simulation(parts, make_scheme("dfsph", dim=2, dx=dx, **opts), Domain(lo=lo, hi=hi))


def run_ours(dx: float, threads: int) -> dict:
    numba.set_num_threads(threads)
    sim = simulation(dx)
    res, series = scene.run_to_end(sim, dx)
    iterations = solver_stats(res.log, sim.scheme.log_columns)
    return {"run_s": res.wall_s, "steps": res.steps, "status": res.status, "fluid": sim.nf,
            "mean_iterations": iterations["density_iterations"]["mean"],
            "mean_iterations_v": iterations["divergence_iterations"]["mean"],
            "series": series}


def _side(runs: list) -> dict:
    ok = [r for r in runs if "run_s" in r]
    if not ok:
        return {"errors": [r.get("error") for r in runs]}
    last = ok[-1]
    s = last["series"]
    front = [math.nan if f is None else f for f in s["front"]]
    err = scene.score(np.asarray(s["t"]), np.asarray(front), np.asarray(s["height"]))
    return {"run_s": median(r["run_s"] for r in ok), "runs_s": [r["run_s"] for r in ok],
            "steps": last["steps"], "fluid": last["fluid"],
            "mean_iterations": last["mean_iterations"],
            "mean_iterations_v": last["mean_iterations_v"],
            "front_err": err["front_mean_error"], "status": last.get("status", "ok")}


def side_by_side(dx: float, thread_counts, reps: int, log=print) -> dict:
    """bench.json's ``splishsplash`` part: a row per thread count, and a note."""
    py, env, note = peers_python()
    if py is None:
        log(f"bench: {note}; the SPlisHSPlasH comparison is skipped")
    run_ours(dx, max(thread_counts))  # warm-up: loads the compiled passes
    rows = []
    for threads in thread_counts:
        ours, theirs = [], []
        for _ in range(reps):
            ours.append(run_ours(dx, threads))
            if py is not None:
                theirs.append(run_theirs(py, env, dx, threads))
        row = {"threads": threads, "ours": _side(ours), "theirs": _side(theirs)}
        a, b = row["ours"].get("run_s"), row["theirs"].get("run_s")
        row["speedup"] = b / a if a and b else None
        log(f"bench: dfsph against SPlisHSPlasH, {threads} thread(s): "
            + (f"SPlisHSPlasH / ours = {row['speedup']:.2f}" if row["speedup"] else note))
        rows.append(row)
    return {"dx": dx, "t_end": scene.T_END, "tolerance": TOLERANCE, "rows": rows,
            "note": note}
