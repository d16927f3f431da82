"""Probes: callbacks that sample a running simulation at fixed intervals of simulated time."""

from __future__ import annotations

import functools
import math

import numpy as np

from sph.simulation import reached
from validation.probe_loops import FRACTION_HDX, FRACTION_KERNEL, shepard_at


def next_sample(t: float, interval: float) -> float:
    """The first multiple of ``interval`` after ``t`` (to the same round-off as
    :func:`sph.simulation.reached` counts a time reached)."""
    return (np.floor(t / interval + 1e-9) + 1) * interval


class Series:
    """Records ``fn(sim)`` (a float or a tuple of floats) every ``interval`` of simulated
    time, including t = 0."""

    def __init__(self, name: str, fn, interval: float):
        self.name, self.fn, self.interval = name, fn, interval
        self.t: list[float] = []
        self.values: list = []
        self._next = 0.0

    def __call__(self, sim):
        if reached(sim.t, self._next):
            self.t.append(sim.t)
            self.values.append(self.fn(sim))
            self._next = next_sample(sim.t, self.interval)

    def as_arrays(self):
        return np.array(self.t), np.array(self.values, dtype=float)


class StopWhen:
    """Ends the run early, as finished, at the first check (every ``interval`` of
    simulated time) where ``fn(sim)`` gives a reason, such as a flow found steady; the
    run's time cap still holds."""

    def __init__(self, fn, interval: float):
        self.fn, self.interval = fn, interval
        self._next = interval

    def __call__(self, sim):
        if reached(sim.t, self._next):
            why = self.fn(sim)
            if why:
                sim.finished = why
            self._next = next_sample(sim.t, self.interval)


class AtTimes:
    """Keeps ``fn(sim)`` at the first step at or after each of ``times``."""

    def __init__(self, name: str, fn, times):
        self.name, self.fn = name, fn
        self.times = sorted(times)
        self.samples: dict[float, object] = {}

    def __call__(self, sim):
        for t in self.times:
            if t not in self.samples and reached(sim.t, t):
                self.samples[t] = (sim.t, self.fn(sim))


class Damping:
    """A velocity damping a_damp = -v / tau of the fluid while t < ``until``: after each
    step v is multiplied by exp(-dt / tau). A peer code applies it inside its own run."""

    def __init__(self, tau: float, until: float):
        self.tau, self.until = tau, until

    def __call__(self, sim):
        if sim.t < self.until and sim.dt > 0:
            sim.state.v[: sim.nf] *= math.exp(-sim.dt / self.tau)


def dampings(probes) -> list:
    """The velocity dampings among ``probes``: what a companion run and a peer code apply
    as the main run does."""
    return [p for p in probes if isinstance(p, Damping)]


def fluid(sim):
    """Copies of the fluid positions, velocities, densities and pressures."""
    s, nf = sim.state, sim.nf
    return {"x": s.x[:nf].copy(), "v": s.v[:nf].copy(), "rho": s.rho[:nf].copy(),
            "p": s.p[:nf].copy(), "m": s.m[:nf].copy()}


def shepard_pressure(sim, point, radius):
    """Fluid pressure at ``point``: the kernel-free Shepard average over fluid particles
    within ``radius``, weighted by 1 - (r / radius)^2."""
    return float(shepard_pressures(sim, np.asarray(point, float)[None, :], radius)[0])


def shepard_pressures(sim, points, radius):
    """:func:`shepard_pressure` at each row of ``points`` (0 where no fluid is in range;
    :func:`validation.probe_loops.shepard_at`)."""
    s, nf = sim.state, sim.nf
    return shepard_at(np.ascontiguousarray(s.x[:nf]), np.ascontiguousarray(s.p[:nf]),
                      np.ascontiguousarray(points, dtype=float), float(radius))


def sensor_pressure(sim, face_x: float, centre: float, diameter: float, radius: float,
                    samples: int = 9):
    """The mean pressure over a circular sensor face of ``diameter`` centred at height
    ``centre`` on the wall x = ``face_x`` (2D: the face is the segment it cuts in the
    plane, each height weighted by the chord of the disc there, 2 sqrt(r^2 - (z - zc)^2)):
    what a flush-mounted transducer reads. Each point's pressure is
    :func:`shepard_pressures` over ``radius``."""
    r = 0.5 * diameter
    u = (np.arange(samples) + 0.5) / samples * 2 - 1  # midpoints across the face
    z = centre + r * u
    weights = np.sqrt(1 - u * u)
    points = np.column_stack([np.full(samples, face_x), z])
    return float((weights * shepard_pressures(sim, points, radius)).sum() / weights.sum())


def probe_series(probes) -> dict:
    """{name: {"t": [...], "y": [...]}} of the time-series probes, for the report."""
    out = {}
    for probe in probes:
        if hasattr(probe, "as_arrays") and getattr(probe, "name", None):
            t, y = probe.as_arrays()
            out[probe.name] = {"t": np.asarray(t).tolist(), "y": np.asarray(y).tolist()}
    return out


@functools.cache
def kernel_values(name: str = FRACTION_KERNEL, dim: int = 2):
    """values(r, h, norm): W(r) of the kernel ``name`` in ``dim`` dimensions at each of
    an array of distances, for the measurements made on particles."""
    from numba import njit

    from sph.kernels import get_kernel

    w = get_kernel(name).impl.w

    @njit
    def values(r, h, norm):
        out = np.empty_like(r)
        for k in range(r.size):
            out[k] = w(r[k], h, norm, dim)
        return out

    return values


def floor_band_fraction(sim, xs, band: float, dx: float, rows: int = 8):
    """The water fraction of the band 0 <= y <= ``band`` above the floor at each x of
    ``xs``: the mean over ``rows`` heights y_k = (k + 1/2) band / rows of the colour
    c(x, y) = sum_j V_j [W(|r - r_j|) + W(|r - r_j'|)], V_j = m_j / rho_j over the fluid
    particles, r_j' the image of particle j in the floor, which fills the kernel's
    support below the floor as the water above it does (c = 1 in the water at the floor,
    1/2 on a flat free surface). The kernel is Wendland C2 with h = 1.3 dx for every
    particle solver, so that the same measurement is made of each."""
    from scipy.spatial import cKDTree

    from sph.kernels import get_kernel

    kernel = get_kernel(FRACTION_KERNEL)
    h = FRACTION_HDX * dx
    reach = kernel.support * h
    s, nf = sim.state, sim.nf
    x, volume = s.x[:nf, :2], s.m[:nf] / s.rho[:nf]
    near = x[:, 1] < band + reach
    x, volume = x[near], volume[near]
    images = np.vstack([x, x * [1.0, -1.0]])
    heights = (np.arange(rows) + 0.5) * band / rows
    points = np.array([(px, y) for px in xs for y in heights])
    if not len(images):
        return np.zeros(len(xs))
    pairs = cKDTree(points).sparse_distance_matrix(cKDTree(images), reach,
                                                   output_type="coo_matrix")
    w = kernel_values()(pairs.data, h, kernel.norm(2, h))
    colour = np.bincount(pairs.row, w * np.tile(volume, 2)[pairs.col], len(points))
    return colour.reshape(len(xs), rows).mean(axis=1)
