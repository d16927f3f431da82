"""The speed ceiling of a WCSPH step: hand-written Numba pair loops that visit the same
neighbours, with the same Wendland C2 kernel, over the same passes as the ``wcsph``
dam-break step (continuity density, Adami wall pressure, pressure gradient with
Monaghan artificial viscosity), doing only the arithmetic those passes need. As in the
step, the density loop records the fluid's neighbours and the force loop reads them; a
second ceiling scans the cells in every loop (the step's passes before they shared a
record), for reference.

Nothing else is done: no neighbour build, no EOS, no integration, no checks. The ratio
of the full step's time to these loops' time says how much the generated loops and the
plain-Python step around them cost over the least possible.

Kernel: Wendland C2, support 2h, F = W'/r = -5 s (1 - q/2)^3 / h^2 (Wendland 1995).
"""

from __future__ import annotations

import time

import numpy as np
from numba import njit, prange

from sph.neighbours import SPLIT


@njit(cache=True, inline="always")
def _row_range(start, cc, nc, i, o1):
    """The sorted slots of the cells c0 - SPLIT .. c0 + SPLIT of row c1 + o1 around i:
    with cells numbered c0 + c1 nc0 they are contiguous on a non-periodic axis 0."""
    c1 = cc[i, 1] + o1
    if c1 < 0 or c1 >= nc[1]:
        return 0, 0
    lo = max(cc[i, 0] - SPLIT, 0)
    hi = min(cc[i, 0] + SPLIT, nc[0] - 1)
    return start[lo + c1 * nc[0]], start[hi + c1 * nc[0] + 1]


@njit(cache=True, parallel=True, fastmath=True)
def continuity(x, v, m, start, order, cc, nc, nf, h, norm, drho):
    """drho_i = sum_j m_j F_ij x_ij . v_ij over every neighbour (Monaghan 1992)."""
    rc2 = 4.0 * h * h
    c = -5.0 * norm / (h * h)
    inv2h = 0.5 / h
    for i in prange(nf):
        acc = 0.0
        for o1 in range(-SPLIT, SPLIT + 1):
            k0, k1 = _row_range(start, cc, nc, i, o1)
            for k in range(k0, k1):
                j = order[k]
                dx0 = x[i, 0] - x[j, 0]
                dx1 = x[i, 1] - x[j, 1]
                r2 = dx0 * dx0 + dx1 * dx1
                if r2 < rc2 and j != i:
                    u = 1.0 - np.sqrt(r2) * inv2h
                    xv = dx0 * (v[i, 0] - v[j, 0]) + dx1 * (v[i, 1] - v[j, 1])
                    acc += m[j] * c * u * u * u * xv
        drho[i] = acc


@njit(cache=True, parallel=True, fastmath=True)
def wall_sums(x, v, rho, p, start, order, cc, nc, nf, n, h, norm, out):
    """For each wall particle: sum W, sum p W, sum rho x W (2), sum v W (2) over fluid
    neighbours (Adami et al. 2012, eqs. 22-23)."""
    rc2 = 4.0 * h * h
    for i in prange(nf, n):
        s0 = s1 = s2 = s3 = s4 = s5 = 0.0
        for o1 in range(-SPLIT, SPLIT + 1):
            k0, k1 = _row_range(start, cc, nc, i, o1)
            for k in range(k0, k1):
                j = order[k]
                if j >= nf:
                    continue
                dx0 = x[i, 0] - x[j, 0]
                dx1 = x[i, 1] - x[j, 1]
                r2 = dx0 * dx0 + dx1 * dx1
                if r2 < rc2:
                    q = np.sqrt(r2) / h
                    u = 1.0 - q * 0.5
                    u2 = u * u
                    w = norm * u2 * u2 * (2.0 * q + 1.0)
                    s0 += w
                    s1 += p[j] * w
                    s2 += rho[j] * dx0 * w
                    s3 += rho[j] * dx1 * w
                    s4 += v[j, 0] * w
                    s5 += v[j, 1] * w
        out[i, 0] = s0
        out[i, 1] = s1
        out[i, 2] = s2
        out[i, 3] = s3
        out[i, 4] = s4
        out[i, 5] = s5


@njit(cache=True, parallel=True, fastmath=True)
def forces(x, v, m, rho, p, start, order, cc, nc, nf, h, norm, alpha, c0, acc):
    """a_i = -sum_j m_j (p_i / rho_i^2 + p_j / rho_j^2 + Pi_ij) F_ij x_ij, with
    Pi_ij = -alpha c0 h (x_ij . v_ij) / ((r^2 + eta^2) rho_ij) where x_ij . v_ij < 0
    (Monaghan 1992, eqs. 3.3 and 4.1, beta = 0). ``v`` holds the fluid's velocities and
    the walls' velocity for viscous terms (:func:`viscous_velocity`)."""
    rc2 = 4.0 * h * h
    c = -5.0 * norm / (h * h)
    inv2h = 0.5 / h
    eta2 = 0.01 * h * h
    for i in prange(nf):
        a0 = 0.0
        a1 = 0.0
        pi = p[i] / (rho[i] * rho[i])
        for o1 in range(-SPLIT, SPLIT + 1):
            k0, k1 = _row_range(start, cc, nc, i, o1)
            for k in range(k0, k1):
                j = order[k]
                dx0 = x[i, 0] - x[j, 0]
                dx1 = x[i, 1] - x[j, 1]
                r2 = dx0 * dx0 + dx1 * dx1
                if r2 < rc2 and j != i:
                    u = 1.0 - np.sqrt(r2) * inv2h
                    f = c * u * u * u
                    xv = dx0 * (v[i, 0] - v[j, 0]) + dx1 * (v[i, 1] - v[j, 1])
                    coef = pi + p[j] / (rho[j] * rho[j])
                    if xv < 0.0:
                        coef -= alpha * c0 * h * xv / ((r2 + eta2) * 0.5 * (rho[i] + rho[j]))
                    a0 -= m[j] * coef * f * dx0
                    a1 -= m[j] * coef * f * dx1
        acc[i, 0] = a0
        acc[i, 1] = a1


@njit(cache=True, parallel=True, fastmath=True)
def continuity_record(x, v, m, start, order, cc, nc, nf, h, norm, drho, nbr, cnt):
    """``continuity`` that also stores each particle's neighbours, as the step's first
    fluid pass does (the list is wide enough: sized by a first count)."""
    rc2 = 4.0 * h * h
    c = -5.0 * norm / (h * h)
    inv2h = 0.5 / h
    for i in prange(nf):
        acc = 0.0
        m_i = 0
        for o1 in range(-SPLIT, SPLIT + 1):
            k0, k1 = _row_range(start, cc, nc, i, o1)
            for k in range(k0, k1):
                j = order[k]
                dx0 = x[i, 0] - x[j, 0]
                dx1 = x[i, 1] - x[j, 1]
                r2 = dx0 * dx0 + dx1 * dx1
                if r2 < rc2 and j != i:
                    nbr[i, m_i] = j
                    m_i += 1
                    u = 1.0 - np.sqrt(r2) * inv2h
                    xv = dx0 * (v[i, 0] - v[j, 0]) + dx1 * (v[i, 1] - v[j, 1])
                    acc += m[j] * c * u * u * u * xv
        drho[i] = acc
        cnt[i] = m_i


@njit(cache=True, parallel=True, fastmath=True)
def forces_listed(x, v, m, rho, p, nbr, cnt, nf, h, norm, alpha, c0, acc):
    """``forces`` over the stored neighbours."""
    c = -5.0 * norm / (h * h)
    inv2h = 0.5 / h
    eta2 = 0.01 * h * h
    for i in prange(nf):
        a0 = 0.0
        a1 = 0.0
        pi = p[i] / (rho[i] * rho[i])
        for k in range(cnt[i]):
            j = nbr[i, k]
            dx0 = x[i, 0] - x[j, 0]
            dx1 = x[i, 1] - x[j, 1]
            r2 = dx0 * dx0 + dx1 * dx1
            u = 1.0 - np.sqrt(r2) * inv2h
            f = c * u * u * u
            xv = dx0 * (v[i, 0] - v[j, 0]) + dx1 * (v[i, 1] - v[j, 1])
            coef = pi + p[j] / (rho[j] * rho[j])
            coef -= alpha * c0 * h * min(xv, 0.0) / ((r2 + eta2) * 0.5 * (rho[i] + rho[j]))
            a0 -= m[j] * coef * f * dx0
            a1 -= m[j] * coef * f * dx1
        acc[i, 0] = a0
        acc[i, 1] = a1


@njit(cache=True, parallel=True)
def count_pairs(x, start, order, cc, nc, lo, hi, rc2, fluid_sources):
    """Neighbour pairs (i, j), j != i, within the cut-off, for targets lo <= i < hi."""
    total = 0
    for i in prange(lo, hi):
        for o1 in range(-SPLIT, SPLIT + 1):
            k0, k1 = _row_range(start, cc, nc, i, o1)
            for k in range(k0, k1):
                j = order[k]
                if j == i or j >= fluid_sources:
                    continue
                dx0 = x[i, 0] - x[j, 0]
                dx1 = x[i, 1] - x[j, 1]
                if dx0 * dx0 + dx1 * dx1 < rc2:
                    total += 1
    return total


def pair_counts(sim) -> tuple[int, int]:
    """(fluid-all pairs, wall-fluid pairs) of ``sim``'s current state: ordered pairs
    within the cut-off with a fluid target, and those with a wall target and a fluid
    source; by the cells in 2D, by a k-d tree in 3D."""
    s, c, nf = sim.state, sim.cells, sim.nf
    n = len(s.x)
    if s.x.shape[1] != 2:
        return tree_pair_counts(s.x, nf, sim.scheme.cutoff)
    rc2 = sim.scheme.cutoff**2
    c.build(s.x)
    fluid = count_pairs(s.x, c.start, c.order, c.cc, c.nc, 0, nf, rc2, n)
    wall = count_pairs(s.x, c.start, c.order, c.cc, c.nc, nf, n, rc2, nf)
    return int(fluid), int(wall)


def tree_pair_counts(x: np.ndarray, nf: int, cutoff: float) -> tuple[int, int]:
    """:func:`pair_counts` of the particles ``x`` (the first ``nf`` fluid) by a k-d tree:
    each unordered pair closer than ``cutoff`` counts once per fluid end, and once more
    when exactly one end is a wall."""
    from scipy.spatial import cKDTree

    pairs = cKDTree(x).query_pairs(np.nextafter(cutoff, 0.0), output_type="ndarray")
    fluid_ends = pairs < nf
    fluid = int(fluid_ends.sum())
    wall = int(np.sum(fluid_ends[:, 0] != fluid_ends[:, 1]))
    return fluid, wall


def pairs_per_step(sim) -> int:
    """Pairs the dam-break step's three passes visit: fluid-all twice, wall-fluid once."""
    fluid, wall = pair_counts(sim)
    return 2 * fluid + wall


def viscous_velocity(state, nf: int) -> np.ndarray:
    """The velocity each pair's viscosity sees: the fluid's own, the walls' vt."""
    out = state.v.copy()
    out[nf:] = state.vt[nf:]
    return out


def time_ceiling(sim, repeats: int = 200, recorded: bool = False) -> float:
    """Median seconds of one pass of the three ceiling loops on ``sim``'s current state
    (its cell list built once, as the step builds it once). ``recorded``: the density loop
    stores the neighbours and the force loop reads them, as the step's passes do."""
    s, c, nf = sim.state, sim.cells, sim.nf
    if s.x.shape[1] != 2 or np.any(c.periodic):
        raise ValueError("the ceiling loops are written for a 2D scene without periodic axes")
    n = len(s.x)
    h = sim.scheme.h_eff
    norm = 7.0 / (4.0 * np.pi * h * h)
    cfg = sim.scheme.cfg
    drho = np.empty(n)
    acc = np.empty_like(s.x)
    sums = np.empty((n, 6))
    c.build(s.x)
    args = (c.start, c.order, c.cc, c.nc)
    cnt = np.zeros(n, dtype=np.int32)
    width = int(count_max(s.x, *args, nf, 4 * h * h))
    nbr = np.zeros((n, width), dtype=np.int32)

    vw = viscous_velocity(s, nf)

    def once():
        if recorded:
            continuity_record(s.x, s.v, s.m, *args, nf, h, norm, drho, nbr, cnt)
        else:
            continuity(s.x, s.v, s.m, *args, nf, h, norm, drho)
        wall_sums(s.x, s.v, s.rho, s.p, *args, nf, n, h, norm, sums)
        if recorded:
            forces_listed(s.x, vw, s.m, s.rho, s.p, nbr, cnt, nf, h, norm, cfg.alpha, cfg.c0,
                          acc)
        else:
            forces(s.x, vw, s.m, s.rho, s.p, *args, nf, h, norm, cfg.alpha, cfg.c0, acc)

    once()
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        once()
        times.append(time.perf_counter() - t0)
    return float(np.median(times))


@njit(cache=True)
def count_max(x, start, order, cc, nc, nf, rc2):
    """The most neighbours any fluid particle has."""
    most = 0
    for i in range(nf):
        cnt = 0
        for o1 in range(-SPLIT, SPLIT + 1):
            k0, k1 = _row_range(start, cc, nc, i, o1)
            for k in range(k0, k1):
                j = order[k]
                dx0 = x[i, 0] - x[j, 0]
                dx1 = x[i, 1] - x[j, 1]
                if j != i and dx0 * dx0 + dx1 * dx1 < rc2:
                    cnt += 1
        most = max(most, cnt)
    return most


def measure(dx: float, threads: int, t_end: float, repeats: int = 3) -> dict:
    """The scene's full step against the ceiling loops on ``threads`` threads: medians of
    ``repeats`` runs to ``t_end`` (after a warm-up), with the per-phase seconds of the
    median run."""
    import numba

    from validation.bench import scene

    numba.set_num_threads(threads)
    scene.simulation(dx).run(t_end / 20)
    runs = []
    for _ in range(repeats):
        sim = scene.simulation(dx)
        res = sim.run(t_end)
        runs.append((res.wall_s / res.steps, res, sim))
    runs.sort(key=lambda r: r[0])
    step_s, res, sim = runs[len(runs) // 2]
    ceil_s = time_ceiling(sim, recorded=True)
    scan_s = time_ceiling(sim, recorded=False)
    fluid, wall = pair_counts(sim)
    pairs = 2 * fluid + wall
    n = sim.state.x.shape[0]
    return {
        "threads": threads, "particles": n, "fluid_particles": int(sim.nf),
        "fluid_pairs": fluid, "wall_pairs": wall, "steps": res.steps, "pairs_per_step": pairs,
        "step_s": step_s, "ceiling_s": ceil_s, "ceiling_scan_s": scan_s,
        "pairs_per_s_step": pairs / step_s, "pairs_per_s_ceiling": pairs / ceil_s,
        "particle_steps_per_s_step": n / step_s, "particle_steps_per_s_ceiling": n / ceil_s,
        "ratio": step_s / ceil_s, "ratio_to_scan_ceiling": step_s / scan_s,
        "phases": {k: v for k, v in sorted(sim.phase_times().items(), key=lambda kv: -kv[1])},
        "phases_total_s": res.wall_s,
    }
