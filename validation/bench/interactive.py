"""The interactive budget: the largest bench scene each scheme runs at 30 and at 60 steps
per second, in 2D and in 3D, at each thread count.

Müller et al. (2003) wrote their method for interactive use, at 20 to 30 frames a second
(one step a frame); a user sizing a scene for a frame rate needs the particle count that
holds it on their machine. Counts are of fluid particles (the walls
are each scheme's own). The scene is the bench's dam-break column
(:mod:`validation.bench.scene`: 1 x 2 in a 4 x 4 tank, in 3D its extrusion 0.5 deep),
with each scheme's own walls and defaults at the scene's rho0, g and velocity scale
sqrt(2 g H); wcsph takes the scene's PySPH options.

Measured: at each size of ``LADDER`` the scene is built anew and run from rest, and the
steps after the first ``WARM`` (the first touch of new memory) are timed over one
stretch of about ``WINDOW_S`` seconds, the same steps every time, since an implicit
scheme's cost per step changes as the flow does (dfsph's rate varies tenfold over the
first 0.06 s of the collapse at 3e4 particles); the thread counts take turns,
``ROUNDS`` runs each, and a size's time per step is the median of its runs. The ladder
stops after the first size whose fastest rate is below half the slowest target rate.
The largest count that sustains a rate R is found from
measurements: the time per step's crossing of 1/R, a power law between the two sizes
that bracket it, is measured, and the crossing is taken again with that point, up to
``REFINE`` times; the count given is the largest measured one whose median rate meets
R, with that rate and the next measured count, which does not. A count below the
ladder's first size, or above its last, is reported as such, never extrapolated. Runs
of 3e5 particles repeat within about 25% on this shared 2-core VM, so a count carries
that spread.
The collapse has only begun in these steps, so an implicit scheme's
iterations are those of the early flow.
"""

from __future__ import annotations

import math
import time
from statistics import median

import numba
import numpy as np

from validation.bench import scaling

RATES = (30, 60)  # steps per second: a frame rate of film and of a fast display
LADDER = (3e3, 1e4, 3e4, 1e5, 3e5, 1e6)
LADDER_QUICK = (3e3, 1e4)
SCHEMES = ("wcsph", "muller", "dfsph")
WARM = 10
WINDOW_S = 1.0
ROUNDS = 3
REFINE = 2  # crossings measured and taken again


def simulation(scheme: str, dim: int, n: float):
    """The bench scene with ``scheme`` at about ``n`` fluid particles."""
    from sph import Simulation
    from sph.schemes import make_scheme
    from validation.bench import scene, variants

    dx = scaling.fluid_dx(n, dim)
    parts, domain = scene.particles(dx, dim, scheme=scheme)
    p = scene.SceneParams(dx=dx)
    gravity = (0.0, -p.g, 0.0)[:dim]
    own = dict(rho0=p.rho0, gravity=gravity, nu=0.0, U=math.sqrt(2 * p.g * scene.HEIGHT))
    opts = {variants.SCHEME: scene.scheme_options(p, gravity=gravity)}.get(scheme, own)
    return Simulation(parts, make_scheme(scheme, dim=dim, dx=dx, **opts), domain)


def _window(sim, steps: int) -> float | None:
    """Seconds per step over ``steps`` more steps; None if the run stopped otherwise."""
    done = sim.step_count
    sim.health.max_steps = done + steps
    t0 = time.perf_counter()
    res = sim.run(1e3)
    if res.status != "over_budget" or sim.step_count == done:
        return None
    return (time.perf_counter() - t0) / (sim.step_count - done)


def _stretch(scheme: str, dim: int, n: float, threads: int, steps: int) -> tuple:
    """(fluid particles, all particles, seconds per step) over steps WARM to WARM +
    ``steps`` of a new scene at ``threads`` threads (seconds None if the run stopped)."""
    numba.set_num_threads(threads)
    sim = simulation(scheme, dim, n)
    counts = (int(sim.nf), int(sim.state.x.shape[0]))
    if _window(sim, WARM) is None:
        return (*counts, None)
    return (*counts, _window(sim, steps))


def time_size(scheme: str, dim: int, n: float, threads: tuple, rounds: int = ROUNDS) -> dict:
    """{"particles", "s_per_step": {threads: median}} of the scene at about ``n`` fluid
    particles: the same stretch of the flow from rest, from a new scene each time, the
    thread counts taking turns; {"error"} if a run stopped. An implicit scheme's cost
    per step changes as the flow does, so every window times the same steps."""
    nf, n_all, pilot = _stretch(scheme, dim, n, max(threads), 5)
    if pilot is None:
        return {"particles": nf, "error": "stopped in its first steps"}
    steps = int(min(200, max(5, math.ceil(WINDOW_S / pilot))))
    runs = {t: [] for t in threads}
    for r in range(rounds):
        for t in threads[r % len(threads):] + threads[:r % len(threads)]:
            s = _stretch(scheme, dim, n, t, steps)[2]
            if s is None:
                return {"particles": nf, "error": f"stopped within {WARM + steps} steps"}
            runs[t].append(s)
    numba.set_num_threads(max(threads))
    return {"particles": nf, "all_particles": n_all, "steps": steps,
            "s_per_step": {t: median(v) for t, v in runs.items()}, "runs_s_per_step": runs}


def crossing(points: list, rate: float) -> tuple:
    """(count, how): the particle count at which the time per step reaches 1 / rate, a
    power law between the two of ``points`` ((particles, seconds per step), ordered by
    size) that bracket it; "below" or "above" them where none do."""
    target = 1.0 / rate
    if not points or points[0][1] > target:
        return (points[0][0] if points else None), "below"
    for (na, ta), (nb, tb) in zip(points, points[1:], strict=False):
        if ta <= target < tb and nb > na:
            slope = math.log(tb / ta) / math.log(nb / na)
            return int(na * (target / ta) ** (1.0 / slope)), "interpolated"
    return points[-1][0], "above"


def budget_entry(scheme: str, dim: int, rows: list, threads: int, rate: float,
                 refine: int = REFINE, rounds: int = ROUNDS) -> dict:
    """The largest measured count that sustains ``rate`` at ``threads``: the crossing of
    the ladder's times, measured there, and the crossing taken again with that point,
    ``refine`` times; the count given is a measured one, with its rate."""
    points = sorted((r["particles"], r["s_per_step"][threads]) for r in rows
                    if "error" not in r)
    how = crossing(points, rate)[1]
    for _ in range(refine if how == "interpolated" else 0):
        count, how = crossing(points, rate)
        if how != "interpolated" or count in (n for n, _ in points):
            break
        row = time_size(scheme, dim, count, (threads,), rounds)
        if "error" in row or row["particles"] in (n for n, _ in points):
            break  # a scene of a size measured already: the bracket is one scene wide
        points = sorted(points + [(row["particles"], row["s_per_step"][threads])])
    meets = [(n, t) for n, t in points if t <= 1.0 / rate]
    if not meets:
        return {"particles": points[0][0] if points else None, "how": "below"}
    n, t = meets[-1]
    above = [m for m, _ in points if m > n]
    return {"particles": n, "steps_per_s": 1.0 / t,
            "how": "measured" if above else "above",
            "next_failing": above[0] if above else None}


def ladder(scheme: str, dim: int, sizes: tuple, threads: tuple, rounds: int = ROUNDS,
           log=print) -> list:
    """The sizes of ``sizes`` in turn, until one runs below half the slowest rate."""
    rows = []
    for n in sizes:
        row = time_size(scheme, dim, n, threads, rounds)
        rows.append(row)
        if "error" in row:
            log(f"bench: interactive {scheme} {dim}D N~{n:.0e}: {row['error']}")
            break
        rates = {t: 1.0 / s for t, s in row["s_per_step"].items()}
        log(f"bench: interactive {scheme} {dim}D N={row['particles']}: "
            + ", ".join(f"{r:.1f} steps/s at {t} thread(s)" for t, r in rates.items()))
        if max(rates.values()) < min(RATES) / 2:
            break
    return rows


def run(threads: tuple, sizes: tuple = LADDER, schemes: tuple = SCHEMES,
        rounds: int = ROUNDS, *, refine: int = REFINE, log=print) -> dict:
    """{"schemes": {scheme: {dim: {"ladder": rows, "budget": {"threads": {"rate":
    entry}}}}}} over the ``sizes`` ladder (the budget's keys strings, as in bench.json)."""
    out = {}
    for scheme in schemes:
        for dim in (2, 3):
            rows = ladder(scheme, dim, sizes, threads, rounds, log)
            budget = {}
            for t in threads:
                budget[str(t)] = {}
                for rate in RATES:
                    e = budget_entry(scheme, dim, rows, t, rate, refine, rounds)
                    budget[str(t)][str(rate)] = e
                    log(f"bench: interactive {scheme} {dim}D, {t} thread(s), {rate} steps/s: "
                        f"{e['how']} {e['particles']}")
            out.setdefault(scheme, {})[dim] = {"ladder": rows, "budget": budget}
    return {"rates": list(RATES), "threads": list(threads), "schemes": out,
            "spread": _spread(out)}


def _spread(out: dict) -> float | None:
    """The largest relative spread (max / min - 1) of a size's windows: the noise the
    counts carry."""
    spreads = [max(v) / min(v) - 1.0 for s in out.values() for d in s.values()
               for r in d["ladder"] if "error" not in r for v in r["runs_s_per_step"].values()
               if len(v) > 1]
    return float(np.max(spreads)) if spreads else None
