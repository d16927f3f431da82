"""Cost against particle count: the 2D dam-break scene at about 1e4,
1e5 and 1e6 particles and a 3D extrusion at about 1e5, each a fixed number of steps.

Each size runs in its own process, so its peak resident memory is its own: the baseline
is the resident size after the compiled passes are loaded (on a tiny scene), the peak is
``ru_maxrss`` after the run, and their difference over N is the memory per particle (at
small N a fixed few tens of MB of first-run allocations dominate it, so the slope of peak
memory against N over the 2D sizes is given too). The fitted exponent is the slope of
log(time per step) against log N over the 2D sizes.
"""

from __future__ import annotations

import argparse
import json
import math
import resource
import subprocess
import sys
import time

import numpy as np

SIZES = ((2, 1e4), (2, 1e5), (2, 1e6), (3, 1e5))
SIZES_QUICK = ((2, 1e4), (2, 1e5), (3, 1e5))


def dx_for(n: float, dim: int) -> float:
    """The spacing that puts about ``n`` particles (column plus walls) in the scene."""
    from validation.bench import scene

    lo, hi = 1e-4, 0.2
    for _ in range(40):
        mid = math.sqrt(lo * hi)
        if _count(scene, mid, dim) > n:
            lo = mid
        else:
            hi = mid
    return hi


def _count(scene, dx, dim):
    nx, ny = scene.column_counts(dx)
    fluid = nx * ny * (round(0.5 / dx) if dim == 3 else 1)
    layers = 3
    if dim == 2:
        walls = layers * (2 * 4.0 / dx + 4.0 / dx)
    else:
        walls = layers * (2 * 4.0 * 0.5 + 4.0 * 0.5 + 2 * 4.0 * 4.0) / dx**2
    return fluid + walls


def _rss_bytes() -> int:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * resource.getpagesize()


def worker(dim: int, n: float, steps: int, repeats: int = 3) -> dict:
    """Run in a fresh process: the median over ``repeats`` windows of ``steps`` steps of
    the scene at about ``n`` particles."""
    from validation.bench import scene

    small = scene.simulation(0.1, dim)
    small.run(1e-3)
    base = _rss_bytes()
    sim = scene.simulation(dx_for(n, dim), dim)
    sim.health.max_steps = 2
    sim.run(1.0)  # the first steps, outside the timing (first touch of new memory)
    per_step = []
    for _ in range(repeats):
        done = sim.step_count
        sim.health.max_steps = done + steps
        t0 = time.perf_counter()
        sim.run(1.0)
        per_step.append((time.perf_counter() - t0) / (sim.step_count - done))
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
    np_ = sim.state.x.shape[0]
    s_step = float(np.median(per_step))
    return {"dim": dim, "particles": np_, "steps": steps, "repeats": repeats,
            "runs_s_per_step": per_step, "s_per_step": s_step,
            "s_per_particle_step": s_step / np_,
            "bytes_per_particle": (peak - base) / np_, "peak_rss_bytes": peak}


def run(sizes, steps: int, log=print) -> dict:
    """Each (dim, particles) of ``sizes`` in its own process, ``steps`` steps each."""
    rows = []
    for dim, n in sizes:
        cmd = [sys.executable, "-m", "validation.bench.scaling", "--dim", str(dim),
               "--n", str(n), "--steps", str(steps)]
        res = subprocess.run(cmd, capture_output=True, text=True)
        if res.returncode != 0:
            tail = res.stderr.strip().splitlines()[-1:] or ["no output"]
            rows.append({"dim": dim, "particles": int(n), "error": tail[0]})
            log(f"bench: scaling {dim}D N~{n:.0e} failed: {tail[0]}")
            continue
        rows.append(json.loads(res.stdout.strip().splitlines()[-1]))
        log(f"bench: scaling {dim}D N={rows[-1]['particles']}: "
            f"{rows[-1]['s_per_particle_step'] * 1e9:.0f} ns per particle-step")
    two = [r for r in rows if r["dim"] == 2 and "error" not in r]
    exponent = marginal = None
    if len(two) >= 2:
        n = [r["particles"] for r in two]
        exponent = float(np.polyfit(np.log(n), np.log([r["s_per_step"] for r in two]), 1)[0])
        marginal = float(np.polyfit(n, [r["peak_rss_bytes"] for r in two], 1)[0])
    return {"runs": rows, "exponent": exponent, "marginal_bytes_per_particle": marginal,
            "steps": steps}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dim", type=int, required=True)
    ap.add_argument("--n", type=float, required=True)
    ap.add_argument("--steps", type=int, required=True)
    a = ap.parse_args()
    print(json.dumps(worker(a.dim, a.n, a.steps)))


if __name__ == "__main__":
    main()
