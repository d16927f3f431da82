"""Cost against particle count: the 2D dam-break scene and its 3D extrusion at about
1e4, 1e5 and 1e6 particles, each a fixed number of steps.

Each size runs in its own process, so its memory is its own: the baseline is the resident
size after the compiled passes are loaded (on a tiny scene), when the peak is reset
(``/proc/self/clear_refs``), and the peak after the run (``VmHWM``) less the baseline,
over N, is the memory per particle (at small N a fixed few MB of first-run allocations
dominate it, so the slope of peak memory against N over the 2D sizes is given too). The
fitted exponent is the slope of log(time per step) against log N over the 2D sizes, and
over each decade of each dimension.

Cell order: the 2D 1e6 set is shuffled at random, as a long run that mixes the fluid
leaves it, and run as it lies (``reorder_every=0``) and kept in cell order (the
default, reordered every 25 steps), so that a block of consecutive targets reads one
block of neighbour data.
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

SIZES = ((2, 1e4), (2, 1e5), (2, 1e6), (3, 1e4), (3, 1e5), (3, 1e6))
SIZES_QUICK = ((2, 1e4), (2, 1e5), (3, 1e4), (3, 1e5))
ORDER_SIZE = {"full": (2, 1e6), "quick": (2, 1e5)}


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


def _reset_peak() -> bool:
    """Reset the peak resident size to the current one (Linux 4.0 and later)."""
    try:
        with open("/proc/self/clear_refs", "w") as f:
            f.write("5")
        return True
    except OSError:
        return False


def _peak_bytes() -> int:
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) * 1024
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024


def worker(dim: int, n: float, steps: int, repeats: int = 3, shuffle: bool = False,
           options: dict | None = None) -> dict:
    """Run in a fresh process: the median over ``repeats`` windows of ``steps`` steps of
    the scene at about ``n`` particles (``shuffle``: in a random order; ``options``:
    scheme options)."""
    from validation.bench import scene

    small = scene.simulation(0.1, dim, **(options or {}))
    small.run(1e-3)
    reset = _reset_peak()
    base = _rss_bytes()
    sim = scene.simulation(dx_for(n, dim), dim, shuffle=shuffle, **(options or {}))
    sim.health.max_steps = 2
    sim.run(1.0)  # the first steps, outside the timing (first touch of new memory)
    per_step = []
    for _ in range(repeats):
        done = sim.step_count
        sim.health.max_steps = done + steps
        t0 = time.perf_counter()
        sim.run(1.0)
        per_step.append((time.perf_counter() - t0) / (sim.step_count - done))
    peak = _peak_bytes()
    np_ = sim.state.x.shape[0]
    s_step = float(np.median(per_step))
    return {"dim": dim, "particles": np_, "steps": steps, "repeats": repeats,
            "runs_s_per_step": per_step, "s_per_step": s_step,
            "s_per_particle_step": s_step / np_,
            "bytes_per_particle": (peak - base) / np_, "peak_rss_bytes": peak,
            "peak_reset": reset, "shuffled": shuffle, "options": options or {}}


def _process(dim: int, n: float, steps: int, extra: tuple = ()) -> dict:
    cmd = [sys.executable, "-m", "validation.bench.scaling", "--dim", str(dim),
           "--n", str(n), "--steps", str(steps), *extra]
    res = subprocess.run(cmd, capture_output=True, text=True)
    if res.returncode != 0:
        tail = res.stderr.strip().splitlines()[-1:] or ["no output"]
        return {"dim": dim, "particles": int(n), "error": tail[0]}
    return json.loads(res.stdout.strip().splitlines()[-1])


def _slope(rows: list) -> float:
    n = [r["particles"] for r in rows]
    return float(np.polyfit(np.log(n), np.log([r["s_per_step"] for r in rows]), 1)[0])


def cell_order(dim: int, n: float, steps: int, log=print) -> dict:
    """The shuffled set run as it lies and kept in cell order, each in its own process."""
    rows = {key: _process(dim, n, steps, ("--shuffle", "--options", json.dumps(opts)))
            for key, opts in (("unordered", {"reorder_every": 0}), ("ordered", {}))}
    bad = [r["error"] for r in rows.values() if "error" in r]
    if bad:
        log(f"bench: cell order {dim}D N~{n:.0e} failed: {bad[0]}")
        return {"dim": dim, "particles": int(n), "error": bad[0]}
    out = {"dim": dim, "particles": rows["ordered"]["particles"], "steps": steps,
           "unordered_s_per_step": rows["unordered"]["s_per_step"],
           "ordered_s_per_step": rows["ordered"]["s_per_step"]}
    out["speedup"] = out["unordered_s_per_step"] / out["ordered_s_per_step"]
    log(f"bench: cell order {dim}D N={out['particles']}: shuffled / ordered per step = "
        f"{out['speedup']:.2f}")
    return out


def run(sizes, steps: int, log=print, order_size: tuple = ORDER_SIZE["full"]) -> dict:
    """Each (dim, particles) of ``sizes`` in its own process, ``steps`` steps each, and
    the cell-order A/B at ``order_size``."""
    rows = []
    for dim, n in sizes:
        rows.append(_process(dim, n, steps))
        if "error" in rows[-1]:
            log(f"bench: scaling {dim}D N~{n:.0e} failed: {rows[-1]['error']}")
            continue
        log(f"bench: scaling {dim}D N={rows[-1]['particles']}: "
            f"{rows[-1]['s_per_particle_step'] * 1e9:.0f} ns per particle-step")
    two = [r for r in rows if r["dim"] == 2 and "error" not in r]
    exponent = marginal = None
    if len(two) >= 2:
        exponent = _slope(two)
        marginal = float(np.polyfit([r["particles"] for r in two],
                                    [r["peak_rss_bytes"] for r in two], 1)[0])
    decades = []
    for dim in (2, 3):
        ok = [r for r in rows if r["dim"] == dim and "error" not in r]
        for a, b in zip(ok, ok[1:], strict=False):
            decades.append({"dim": dim, "from": a["particles"], "to": b["particles"],
                            "exponent": _slope([a, b])})
    return {"runs": rows, "exponent": exponent, "marginal_bytes_per_particle": marginal,
            "per_decade": decades, "steps": steps,
            "cell_order": cell_order(*order_size, steps, log)}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dim", type=int, required=True)
    ap.add_argument("--n", type=float, required=True)
    ap.add_argument("--steps", type=int, required=True)
    ap.add_argument("--shuffle", action="store_true")
    ap.add_argument("--options", default="{}", help="scheme options as JSON")
    a = ap.parse_args()
    print(json.dumps(worker(a.dim, a.n, a.steps, shuffle=a.shuffle,
                            options=json.loads(a.options))))


if __name__ == "__main__":
    main()
