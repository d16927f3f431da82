"""What more blocking could save at 1e6 particles: a bound, measured.

The particles are kept in order of tiles of cells (``reorder_tile``), so that the
targets a thread takes in turn, and their neighbours' data, lie in a compact patch. A
finer blocking (a block of targets run through every pass while its rows of the record
and its neighbours' data are still in cache) can save no more than what the record and
the data not fitting in cache still cost. That cost is measured here: the same read
passes (density, forces) of the same scene at a size whose record and data fit in the
caches (``SMALL``) and at 1e6 particles (``LARGE``), in one process, the two sizes taking
turns, each pass's time per recorded pair (so that the scene's share of free-surface
particles, which have fewer neighbours, does not count). The passes at 1e6 could at best
run at the small scene's cost per pair; the difference, over the 1e6 step, bounds what
more blocking could give.
"""

from __future__ import annotations

import time

import numba
import numpy as np

SMALL, LARGE = (2, 1e4), (2, 1e6)
PHASES = ("density", "forces")


def _ready(dim: int, n: float):
    from validation.bench import scaling, scene

    sim = scene.simulation(scaling.dx_for(n, dim), dim)
    sim.health.max_steps = 3
    sim.run(1.0)
    sim.evaluate(0.0)  # a record of the current state; dt = 0 leaves rho as it is
    return sim


def _time(stage, sim, reps: int) -> float:
    t0 = time.perf_counter()
    for _ in range(reps):
        stage(sim)
    return (time.perf_counter() - t0) / reps


def run(threads: int, rounds: int = 7, sizes: tuple = (SMALL, LARGE), log=print) -> dict:
    """Seconds per recorded pair of each read pass at each of ``sizes`` on ``threads``
    threads (medians over ``rounds``, the sizes alternating), the time per step of the
    larger scene, and the bound: the share of that step the passes would save at the
    smaller scene's cost per pair."""
    numba.set_num_threads(threads)
    sims = [_ready(*size) for size in sizes]
    times = {(k, ph): [] for k in range(len(sims)) for ph in PHASES + ("step",)}
    for _ in range(rounds):
        for k, sim in enumerate(sims):
            reps = max(1, int(2e5 / sim.nf))
            for ph in PHASES:
                stage = sim.stage_of(ph)
                times[(k, ph)].append(_time(stage, sim, reps))
            done = sim.step_count
            sim.health.max_steps = done + 2
            t0 = time.perf_counter()
            sim.run(1.0)
            times[(k, "step")].append((time.perf_counter() - t0) / (sim.step_count - done))
            sim.evaluate(0.0)
    rows = []
    for k, sim in enumerate(sims):
        pairs = int(sim.cells.cnt[: sim.nf].sum())
        rows.append({"dim": sizes[k][0], "particles": sim.state.x.shape[0],
                     "fluid_particles": int(sim.nf), "recorded_pairs": pairs,
                     "s_per_step": float(np.median(times[(k, "step")])),
                     "s_per_pair": {ph: float(np.median(times[(k, ph)])) / pairs
                                    for ph in PHASES}})
    small, large = rows[0], rows[-1]
    saved = sum(max(large["s_per_pair"][ph] - small["s_per_pair"][ph], 0.0)
                * large["recorded_pairs"] for ph in PHASES)
    out = {"threads": threads, "rounds": rounds, "sizes": rows,
           "cost_ratio": {ph: large["s_per_pair"][ph] / small["s_per_pair"][ph]
                          for ph in PHASES},
           "bound_share_of_step": saved / large["s_per_step"]}
    log(f"bench: record blocking bound at N={large['particles']}: passes per pair "
        + ", ".join(f"{ph} {r:.2f}x" for ph, r in out["cost_ratio"].items())
        + f" the cost at N={small['particles']}; at most "
        f"{100 * out['bound_share_of_step']:.1f}% of the step to save")
    return out
