"""Cost against particle count: the 2D dam-break scene at about 1e4, 1e5 and 1e6
particles and its 3D extrusion at about 1e4, 1e5 and 1e6 fluid particles (:func:`size_dx`),
each a fixed number of steps per window.

Each size runs in its own process, so its memory is its own: the baseline is the resident
size after the compiled passes are loaded (on a tiny scene), when the peak is reset
(``/proc/self/clear_refs``), and the peak after the run (``VmHWM``) less the baseline,
over N, is the memory per particle (at small N a fixed few MB of first-run allocations
dominate it, so the slope of peak memory against N over the 2D sizes is given too).

The processes of one dimension are started together and take turns, one window each,
``ROUNDS`` times, each round starting one size later: the speed of a shared machine
drifts over minutes, and sizes timed one after the other would take the drift as a
dependence on N. A size's time per step is the median of its windows. The fitted
exponent is the slope of log(time per step) against log N over the 2D sizes, and over
each decade of each dimension. Against the fluid particles alone it is given too: the
walls are a smaller part of the particles the larger the scene (their number grows as
N^(1/2) in 2D), and a wall particle costs less than a fluid one.

Cell order: the 2D 1e6 set is shuffled at random, as a long run that mixes the fluid
leaves it, and run as it lies (``reorder_every=0``), kept in order of cell rows
(``reorder_tile=0``) and kept in order of tiles of 16 x 16 cells (the default), each
reordered every 25 steps, so that a block of consecutive targets reads one block of
neighbour data; and the 3D scene of 1e6 fluid particles, where a band of cell rows five
cells thick is five planes of the domain, in rows and in tiles. The forms take turns in
the same way.
"""

from __future__ import annotations

import argparse
import json
import math
import resource
import subprocess
import sys
import tempfile
import time

import numpy as np

SIZES = ((2, 1e4), (2, 1e5), (2, 1e6), (3, 1e4), (3, 1e5), (3, 1e6))
SIZES_QUICK = ((2, 1e4), (2, 1e5), (3, 1e4), (3, 1e5))
ORDER_SIZE = {"full": (2, 1e6), "quick": (2, 1e5)}
TILE_SIZE = {"full": (3, 1e6), "quick": (3, 1e5)}
ROUNDS = 5  # windows per size, the sizes of one dimension taking turns


def dx_for(n: float, dim: int, count=None, hi: float = 0.2) -> float:
    """The spacing that puts about ``n`` particles in the scene, counted by
    ``count(scene, dx, dim)`` (by default the column plus its walls)."""
    from validation.bench import scene

    count = count or _count
    lo = 1e-4
    for _ in range(40):
        mid = math.sqrt(lo * hi)
        if count(scene, mid, dim) > n:
            lo = mid
        else:
            hi = mid
    return hi


def fluid_count(scene, dx: float, dim: int) -> int:
    """The fluid particles of the scene's column at ``dx``."""
    nx, ny = scene.column_counts(dx)
    return nx * ny * (round(0.5 / dx) if dim == 3 else 1)


def fluid_dx(n: float, dim: int) -> float:
    """The spacing that puts about ``n`` fluid particles in the scene's column."""
    return dx_for(n, dim, fluid_count, hi=0.5)


def size_dx(dim: int, n: float) -> float:
    """The spacing of a size of the scaling runs: a 2D size counts every particle, a 3D
    size the fluid particles (the 3D tank's side walls outnumber the water up to 2e6
    particles, and a wall particle away from the water costs only its cell)."""
    return fluid_dx(n, dim) if dim == 3 else dx_for(n, dim)


def _count(scene, dx, dim):
    fluid = fluid_count(scene, dx, dim)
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


class Worker:
    """One size in its own process (``--serve``): it builds the scene and runs its first
    steps, then runs a window of ``steps`` steps each time it is asked, so that the
    windows of several sizes can alternate while each keeps its own memory."""

    def __init__(self, dim: int, n: float, steps: int, extra: tuple = ()):
        self.dim, self.n = dim, n
        cmd = [sys.executable, "-m", "validation.bench.scaling", "--serve", "--dim", str(dim),
               "--n", str(n), "--steps", str(steps), *extra]
        self.err = tempfile.TemporaryFile(mode="w+")
        self.proc = subprocess.Popen(cmd, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                     stderr=self.err, text=True)
        self.error = None
        self.info = self._reply()

    def _reply(self):
        if self.error:
            return None
        line = self.proc.stdout.readline()
        if not line:
            self.proc.wait()
            self.err.seek(0)
            tail = self.err.read().strip().splitlines()[-1:] or ["no output"]
            self.error = tail[0]
            return None
        return json.loads(line)

    def window(self) -> float | None:
        """Seconds per step of one more window (None once the process has failed)."""
        if self.error:
            return None
        self.proc.stdin.write("window\n")
        self.proc.stdin.flush()
        reply = self._reply()
        return None if reply is None else reply["s_per_step"]

    def finish(self, windows: list) -> dict:
        """The size's row: its windows, their median and its memory."""
        if not self.error:
            self.proc.stdin.write("done\n")
            self.proc.stdin.flush()
            mem = self._reply()
        self.proc.wait()
        self.err.close()
        if self.error:
            return {"dim": self.dim, "particles": int(self.n), "error": self.error}
        s_step = float(np.median(windows))
        return {**self.info, **mem, "runs_s_per_step": windows, "repeats": len(windows),
                "s_per_step": s_step, "s_per_particle_step": s_step / self.info["particles"],
                "bytes_per_particle": (mem["peak_rss_bytes"] - self.info["base_rss_bytes"])
                / self.info["particles"]}


def alternate(workers: list, rounds: int) -> list:
    """``rounds`` windows of each worker, taken in turn (each round starting one worker
    later), so that a drift of the machine's speed falls on every size alike."""
    windows = [[] for _ in workers]
    for r in range(rounds):
        for k in range(len(workers)):
            w = (k + r) % len(workers)
            t = workers[w].window()
            if t is not None:
                windows[w].append(t)
    return [wk.finish(win) for wk, win in zip(workers, windows, strict=True)]


def serve(dim: int, n: float, steps: int, shuffle: bool = False,
          options: dict | None = None) -> None:
    """The process of one :class:`Worker`: a line of JSON when ready, one per window, one
    with the peak memory when told ``done``. The baseline is the resident size after the
    compiled passes are loaded (on a tiny scene), when the peak is reset."""
    from validation.bench import scene

    small = scene.simulation(0.1, dim, **(options or {}))
    small.run(1e-3)
    reset = _reset_peak()
    base = _rss_bytes()
    sim = scene.simulation(size_dx(dim, n), dim, shuffle=shuffle, **(options or {}))
    sim.health.max_steps = 2
    sim.run(1.0)  # the first steps, outside the timing (first touch of new memory)
    print(json.dumps({"dim": dim, "particles": sim.state.x.shape[0],
                      "fluid_particles": int(sim.nf), "steps": steps, "shuffled": shuffle,
                      "options": options or {}, "base_rss_bytes": base,
                      "peak_reset": reset}), flush=True)
    for line in sys.stdin:
        if line.strip() != "window":
            break
        done = sim.step_count
        sim.health.max_steps = done + steps
        t0 = time.perf_counter()
        sim.run(1.0)
        print(json.dumps({"s_per_step": (time.perf_counter() - t0) / (sim.step_count - done)}),
              flush=True)
    print(json.dumps({"peak_rss_bytes": _peak_bytes()}), flush=True)


def _slope(rows: list, key: str = "particles") -> float:
    n = [r[key] for r in rows]
    return float(np.polyfit(np.log(n), np.log([r["s_per_step"] for r in rows]), 1)[0])


def _forms(dim: int, n: float, forms: dict, steps: int, rounds: int, shuffle: bool) -> dict:
    """{form: row} of the scene at ``n`` particles under each form's scheme options, each
    in its own process, their windows alternating; {"error": ...} if one failed."""
    extra = ("--shuffle",) if shuffle else ()
    workers = [Worker(dim, n, steps, (*extra, "--options", json.dumps(o)))
               for o in forms.values()]
    rows = dict(zip(forms, alternate(workers, rounds), strict=True))
    bad = [r["error"] for r in rows.values() if "error" in r]
    return {"error": bad[0]} if bad else rows


def cell_order(order_size: tuple, tile_size: tuple, steps: int, rounds: int,
               log=print) -> dict:
    """The shuffled set at ``order_size`` run as it lies, kept in order of cell rows and
    kept in order of tiles (the default); and the scene at ``tile_size`` in rows and in
    tiles."""
    dim, n = order_size
    rows = _forms(dim, n, {"unordered": {"reorder_every": 0}, "rows": {"reorder_tile": 0},
                           "ordered": {}}, steps, rounds, shuffle=True)
    if "error" in rows:
        log(f"bench: cell order {dim}D N~{n:.0e} failed: {rows['error']}")
        return {"dim": dim, "particles": int(n), "error": rows["error"]}
    out = {"dim": dim, "particles": rows["ordered"]["particles"], "steps": steps,
           "unordered_s_per_step": rows["unordered"]["s_per_step"],
           "rows_s_per_step": rows["rows"]["s_per_step"],
           "ordered_s_per_step": rows["ordered"]["s_per_step"]}
    out["speedup"] = out["unordered_s_per_step"] / out["ordered_s_per_step"]
    out["tiles_over_rows"] = out["rows_s_per_step"] / out["ordered_s_per_step"]
    log(f"bench: cell order {dim}D N={out['particles']}: shuffled / ordered per step = "
        f"{out['speedup']:.2f}, rows / tiles = {out['tiles_over_rows']:.2f}")
    dim, n = tile_size
    tiles = _forms(dim, n, {"rows": {"reorder_tile": 0}, "tiles": {}}, steps, rounds, False)
    if "error" in tiles:
        out["tiles"] = {"dim": dim, "particles": int(n), "error": tiles["error"]}
        log(f"bench: tiles {dim}D N~{n:.0e} failed: {tiles['error']}")
        return out
    out["tiles"] = {"dim": dim, "particles": tiles["tiles"]["particles"],
                    "rows_s_per_step": tiles["rows"]["s_per_step"],
                    "tiles_s_per_step": tiles["tiles"]["s_per_step"]}
    out["tiles"]["speedup"] = out["tiles"]["rows_s_per_step"] / out["tiles"]["tiles_s_per_step"]
    log(f"bench: tiles {dim}D N={out['tiles']['particles']}: rows / tiles per step = "
        f"{out['tiles']['speedup']:.2f}")
    return out


def _sized(sizes, steps: int, rounds: int, log) -> list:
    """The rows of ``sizes``: the sizes of one dimension in their own processes at once,
    their windows alternating; one dimension after the other."""
    rows = []
    for dim in dict.fromkeys(d for d, _ in sizes):
        workers = [Worker(d, n, steps) for d, n in sizes if d == dim]
        rows += alternate(workers, rounds)
    for r in rows:
        if "error" in r:
            log(f"bench: scaling {r['dim']}D N~{r['particles']:.0e} failed: {r['error']}")
        else:
            log(f"bench: scaling {r['dim']}D N={r['particles']}: "
                f"{r['s_per_particle_step'] * 1e9:.0f} ns per particle-step")
    return rows


def run(sizes, steps: int, log=print, order_size: tuple = ORDER_SIZE["full"],
        rounds: int = ROUNDS, tile_size: tuple = TILE_SIZE["full"]) -> dict:
    """Each (dim, particles) of ``sizes`` in its own process, ``rounds`` alternating
    windows of ``steps`` steps each, and the cell-order A/Bs at ``order_size`` and
    ``tile_size``."""
    rows = _sized(sizes, steps, rounds, log)
    two = [r for r in rows if r["dim"] == 2 and "error" not in r]
    exponent = fluid = marginal = None
    if len(two) >= 2:
        exponent = _slope(two)
        fluid = _slope(two, "fluid_particles")
        marginal = float(np.polyfit([r["particles"] for r in two],
                                    [r["peak_rss_bytes"] for r in two], 1)[0])
    decades = []
    for dim in (2, 3):
        ok = [r for r in rows if r["dim"] == dim and "error" not in r]
        for a, b in zip(ok, ok[1:], strict=False):
            decades.append({"dim": dim, "from": a["particles"], "to": b["particles"],
                            "fluid_from": a["fluid_particles"], "fluid_to": b["fluid_particles"],
                            "exponent": _slope([a, b]),
                            "exponent_fluid": _slope([a, b], "fluid_particles")})
    return {"runs": rows, "exponent": exponent, "exponent_fluid": fluid,
            "marginal_bytes_per_particle": marginal, "per_decade": decades, "steps": steps,
            "rounds": rounds, "cell_order": cell_order(order_size, tile_size, steps, rounds, log)}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--serve", action="store_true", help="run windows when asked on stdin")
    ap.add_argument("--dim", type=int, required=True)
    ap.add_argument("--n", type=float, required=True)
    ap.add_argument("--steps", type=int, required=True)
    ap.add_argument("--shuffle", action="store_true")
    ap.add_argument("--options", default="{}", help="scheme options as JSON")
    a = ap.parse_args()
    serve(a.dim, a.n, a.steps, shuffle=a.shuffle, options=json.loads(a.options))


if __name__ == "__main__":
    main()
