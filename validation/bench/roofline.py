"""A ceiling from the machine: the roofline bound of each phase of the wcsph step
(Williams, Waterman & Patterson 2009), t >= max(bytes / B, flops / F).

* B, the sustained memory bandwidth: the STREAM triad a_i = b_i + s c_i (McCalpin 1995)
  over arrays far larger than the caches, 24 bytes per element, in Numba at each thread
  count.
* F, the attainable floating-point rate. For each pair loop (density, walls, forces) it
  is that of a kernel of the loop's shape (:mod:`validation.bench.shaped`): the same
  pairs of the scene's own record, the same numbers of the neighbour gathered, the same
  flops per pair as multiply-adds. For the other phases it is the peak of a pair loop:
  the record's pairs each gathering x_j and v_j, then a long chain of multiply-adds on
  them (``flop_rate``), in double precision as the step computes. The step's multiple
  against the peak rate for every phase is kept beside it (``step_multiple_peak``).
* Each phase's bytes and flops per pair and per particle (:func:`counts`), counted from the
  formulas its code evaluates. The bytes are the least a phase must move: every
  particle's arrays read and written once, and the neighbour record's 4-byte index per
  pair; a neighbour's own data is assumed to come from cache.

A phase's multiple is its measured time over its bound; the step's is the step's time
over the sum of the phases' bounds (a phase without counts, such as the probes, has a
bound of zero and so adds to the multiple).
"""

from __future__ import annotations

import time
from functools import lru_cache

import numba
import numpy as np
from numba import njit, prange

from validation.bench import ceiling, shaped

STREAM_N = 1 << 24  # 16 Mi doubles, 128 MiB per array: far beyond any cache here
CHAIN = 16  # multiply-adds per accumulator and pair in the flop kernel
LANES = 4  # independent accumulators, so the chain is not one dependency


def counts(dim: int) -> dict:
    """{phase: (bytes per pair, bytes per particle, flops per pair, flops per particle, the
    pairs it visits, the particles it updates)} of the step in ``dim`` dimensions; "fluid"
    pairs have fluid targets and every source, "wall" pairs wall targets and fluid sources
    (``ceiling.pair_counts``). A vector is 8 dim bytes; a distance x_ij, r^2 is 3 dim - 1
    flops, a dot product x_ij . v_ij with its differences 3 dim - 1."""
    vec, dist = 8 * dim, 3 * dim - 1
    return {
        # cell build of every particle: read x, write cell coordinates, linear index and
        # order (16); per axis a subtraction, a scaling and a floor
        "neighbours": (0, 2 * vec + 16, 0, 3 * dim, None, "all"),
        # continuity, recording: write the index (4); read x, v, m, write drho (8); per
        # pair: distance, sqrt (1), u (2), x_ij . v_ij, m c u^3 xv (5)
        "density": (4, 2 * vec + 16, 2 * dist + 8, 2, "fluid", "fluid"),
        # Tait EOS: read rho, write p; a division, a power (counted as 10), two more
        "eos": (0, 16, 0, 13, None, "fluid"),
        # Adami wall sums over fluid sources: read x, write p, rho, vt per wall particle;
        # per pair: distance, sqrt (1), W (6), sums of W, W p, W rho r.g (2 dim + 4)
        "walls": (0, 2 * vec + 24, dist + 2 * dim + 11, 10, "wall", "wall"),
        # pressure gradient and Monaghan viscosity over the record: read the index (4); read
        # x, v, m, rho, p, write acc; per pair: distance, sqrt (1), F (4), x_ij . v_ij,
        # p_i / rho_i^2 + p_j / rho_j^2 (4), viscosity (9), the sums (4 dim)
        "forces": (4, 3 * vec + 24, 2 * dist + 4 * dim + 18, 2, "fluid", "fluid"),
        # gravity: read and write acc
        "post": (0, 2 * vec, 0, dim, None, "fluid"),
        # the kicks and the drift: read v, acc, x twice over, write v, x
        "integration": (0, 7 * vec, 0, 6 * dim, None, "fluid"),
        # health reduction: read v, acc, m, rho
        "checks": (0, 2 * vec + 16, 0, 8 * dim, None, "fluid"),
    }


COUNTS = counts(2)


@njit(cache=True, parallel=True)
def triad(a, b, c, s):
    for i in prange(a.shape[0]):
        a[i] = b[i] + s * c[i]


@lru_cache(maxsize=1)
def _stream_arrays(n: int) -> tuple:
    return (np.empty(n), np.random.default_rng(1).random(n), np.random.default_rng(2).random(n))


def bandwidth(threads: int, n: int = STREAM_N, repeats: int = 5) -> float:
    """Sustained bytes per second of the triad on ``threads`` threads (median)."""
    numba.set_num_threads(threads)
    a, b, c = _stream_arrays(n)
    triad(a, b, c, 3.0)
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        triad(a, b, c, 3.0)
        times.append(time.perf_counter() - t0)
    return 24.0 * n / float(np.median(times))


def flops_per_pair(dim: int) -> int:
    """The flops per pair of :func:`chain_kernel`: the distance and the chains."""
    return 3 * dim - 1 + 2 * CHAIN * LANES


def chain_kernel(dim: int):
    """For every recorded pair: x_ij, r^2 in ``dim`` dimensions, then ``LANES`` chains of
    ``CHAIN`` multiply-adds seeded by the pair's data; ``out`` keeps the sums so nothing
    is optimised away (:data:`generated.PEAK`)."""
    from validation.bench import generated

    return generated.kernel(generated.PEAK, dim=dim, chain=CHAIN)


def flop_rate(sim, threads: int, repeats: int = 5) -> float:
    """Attainable flops per second of :func:`chain_kernel` over ``sim``'s neighbour record
    on ``threads`` threads (median); the record is the one its last evaluation made."""
    numba.set_num_threads(threads)
    s, c, nf = sim.state, sim.cells, sim.nf
    dim = s.x.shape[1]
    kernel = chain_kernel(dim)
    sim.evaluate()  # records the fluid's neighbours
    out = np.empty(nf)
    kernel(s.x, s.v, c.nbr, c.cnt, nf, out)
    pairs = int(c.cnt[:nf].sum())
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        kernel(s.x, s.v, c.nbr, c.cnt, nf, out)
        times.append(time.perf_counter() - t0)
    return flops_per_pair(dim) * pairs / float(np.median(times))


def phase_work(fluid_pairs: int, wall_pairs: int, nf: int, nw: int, dim: int = 2) -> dict:
    """{phase: {"bytes", "flops"}} of one step of the scene."""
    pairs = {"fluid": fluid_pairs, "wall": wall_pairs, None: 0}
    particles = {"fluid": nf, "wall": nw, "all": nf + nw}
    out = {}
    for name, (bp, bi, fp, fi, pk, tk) in counts(dim).items():
        out[name] = {"bytes": bp * pairs[pk] + bi * particles[tk],
                     "flops": fp * pairs[pk] + fi * particles[tk]}
    return out


def bounds(work: dict, times: dict, bw: float, rate: float, shaped: dict | None = None) -> dict:
    """Each phase's bound max(bytes / B, flops / F), its measured seconds per step and
    their ratio, the multiple; F is ``shaped[phase]`` where given, else ``rate``."""
    out = {}
    for name, w in work.items():
        f = (shaped or {}).get(name, rate)
        bound = max(w["bytes"] / bw, w["flops"] / f)
        t = times.get(name, 0.0)
        out[name] = {**w, "bound_s": bound, "time_s": t,
                     "multiple": t / bound if bound > 0 else None,
                     "flops_per_s": f,
                     "limited_by": "memory" if w["bytes"] / bw >= w["flops"] / f
                     else "compute"}
    return out


def segment(sim, t_stop: float, threads: int, repeats: int) -> dict:
    """Run ``sim`` on to ``t_stop``, then measure B, the peak F and the pair loops' F on
    the state it reached: the step's phases against their bounds over that stretch."""
    numba.set_num_threads(threads)
    done = sim.step_count
    res = sim.run(t_stop)
    steps = sim.step_count - done
    times = {k: v / steps for k, v in sim.phase_times().items()}
    fluid, wall = ceiling.pair_counts(sim)
    bw = bandwidth(threads, repeats=repeats)
    rate = flop_rate(sim, threads, repeats=repeats)  # evaluates: the record both read
    n, dim = sim.state.x.shape
    loops = shaped.rates(sim, counts(dim), threads, repeats=repeats)
    work = phase_work(fluid, wall, sim.nf, n - sim.nf, dim)
    phases = bounds(work, times, bw, rate, loops)
    bound = sum(p["bound_s"] for p in phases.values())
    peak = sum(p["bound_s"] for p in bounds(work, times, bw, rate).values())
    step_s = res.wall_s / steps
    return {"t": sim.t, "steps": steps, "step_s": step_s, "bandwidth": bw, "rate": rate,
            "loops": loops, "phases": phases, "bound": bound, "peak_bound": peak,
            "multiple": step_s / bound, "peak_multiple": step_s / peak}


def run(dx: float, threads: tuple, t_end: float, segments: int, repeats: int,
        log=print, dim: int = 2) -> dict:
    """The roofline part of ``make bench``, on the scene in ``dim`` dimensions (the 3D one
    is the 2D column extruded between side walls). At each thread count the scene runs to
    ``t_end`` in ``segments`` stretches, each followed by the measurement of B, the peak
    F and each pair loop's F on the state it reached (:func:`segment`), so that the step
    and its bound are timed in turns and a drift of the machine's speed falls on both.
    Reported: the segment of the median step multiple, with its phases (each phase's
    bound and multiple), and every segment's multiple (``step_multiples``);
    ``step_multiple_peak`` is the multiple with the peak F for every phase."""
    from validation.bench import scene

    out = {"bandwidth_bytes_per_s": {}, "flops_per_s": {}, "pair_loop_flops_per_s": {},
           "phases": {}, "step_multiple": {}, "step_bound_s": {}, "step_s": {},
           "step_multiple_peak": {}, "step_bound_peak_s": {}, "step_multiples": {},
           "segments": segments, "t_end": t_end, "stream_elements": STREAM_N,
           "flops_per_pair_kernel": flops_per_pair(dim),
           "gathered_values": shaped.gathered(dim), "dim": dim, "dx": dx,
           "counts": {k: dict(zip(("bytes_per_pair", "bytes_per_particle", "flops_per_pair",
                                   "flops_per_particle", "pairs", "particles"), v,
                                  strict=True)) for k, v in counts(dim).items()}}
    for th in threads:
        numba.set_num_threads(th)
        scene.simulation(dx, dim).run(t_end / 20)  # compiled passes loaded before the timing
        sim = scene.simulation(dx, dim)
        out["particles"], out["fluid_particles"] = int(sim.state.x.shape[0]), int(sim.nf)
        rows = [segment(sim, t_end * (k + 1) / segments, th, repeats)
                for k in range(segments)]
        mid = sorted(rows, key=lambda r: r["multiple"])[len(rows) // 2]
        t = str(th)
        out["bandwidth_bytes_per_s"][t] = mid["bandwidth"]
        out["flops_per_s"][t] = mid["rate"]
        out["pair_loop_flops_per_s"][t] = mid["loops"]
        out["phases"][t] = mid["phases"]
        out["step_s"][t] = mid["step_s"]
        out["step_bound_s"][t] = mid["bound"]
        out["step_multiple"][t] = mid["multiple"]
        out["step_bound_peak_s"][t] = mid["peak_bound"]
        out["step_multiple_peak"][t] = mid["peak_multiple"]
        out["step_multiples"][t] = [r["multiple"] for r in rows]
        rates = ", ".join(f"{k} {v / 1e9:.2f}" for k, v in mid["loops"].items())
        log(f"bench: roofline {dim}D, {t} thread(s): B = {mid['bandwidth'] / 1e9:.2f} GB/s, peak F "
            f"= {mid['rate'] / 1e9:.2f} GFLOP/s, pair loops' F = {rates} GFLOP/s, step = "
            f"{mid['multiple']:.2f} x bound (segments "
            f"{', '.join(f'{m:.2f}' for m in out['step_multiples'][t])}; "
            f"{out['step_multiple_peak'][t]:.2f} x the bound of the peak F)")
    return out
