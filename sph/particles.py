"""Particles as a structure of float64 arrays, in 2D or 3D, and lattice builders."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

FLUID = 0
WALL = 1
OUTER = 2  # a surrounding fluid phase, for a peer code whose equations need one


def _owned(a, shape, dtype) -> np.ndarray:
    return np.array(np.broadcast_to(a, shape), dtype=dtype, order="C", copy=True)


@dataclass
class Particles:
    """Structure of arrays: position ``x`` (n, dim), velocity ``v`` (n, dim), ``mass``,
    ``rho`` (density), ``p`` (pressure) and ``kind`` (0 = fluid, 1 = wall, 2 = a
    surrounding fluid phase, which this core does not run).

    Fluid particles are kept first: ``x[:n_fluid]`` is the fluid, the rest are walls
    (then the surrounding phase).
    """

    x: np.ndarray
    v: np.ndarray
    mass: np.ndarray
    rho: np.ndarray
    p: np.ndarray = field(default=None)
    kind: np.ndarray = field(default=None)

    def __post_init__(self):
        self.x = np.ascontiguousarray(self.x, dtype=np.float64)
        n, dim = self.x.shape
        if dim not in (2, 3):
            raise ValueError(f"particles: positions must be (n, 2) or (n, 3), got {self.x.shape}")
        self.v = _owned(self.v, (n, dim), np.float64)
        self.mass = _owned(self.mass, (n,), np.float64)
        self.rho = _owned(self.rho, (n,), np.float64)
        self.p = _owned(0.0 if self.p is None else self.p, (n,), np.float64)
        self.kind = _owned(0 if self.kind is None else self.kind, (n,), np.int64)
        order = np.argsort(self.kind, kind="stable")
        if np.any(order != np.arange(n)):
            for name in ("x", "v", "mass", "rho", "p", "kind"):
                setattr(self, name, np.ascontiguousarray(getattr(self, name)[order]))

    @property
    def n(self) -> int:
        return len(self.x)

    @property
    def dim(self) -> int:
        return self.x.shape[1]

    @property
    def n_fluid(self) -> int:
        return int(np.count_nonzero(self.kind == FLUID))

    def permuted(self, perm: np.ndarray) -> Particles:
        """The same particles in the order ``perm`` (fluid must stay first)."""
        return Particles(x=self.x[perm], v=self.v[perm], mass=self.mass[perm],
                         rho=self.rho[perm], p=self.p[perm], kind=self.kind[perm])

    @classmethod
    def concat(cls, *parts: Particles) -> Particles:
        return cls(
            x=np.concatenate([q.x for q in parts]),
            v=np.concatenate([q.v for q in parts]),
            mass=np.concatenate([q.mass for q in parts]),
            rho=np.concatenate([q.rho for q in parts]),
            p=np.concatenate([q.p for q in parts]),
            kind=np.concatenate([q.kind for q in parts]),
        )


def lattice(lo, hi, dx: float) -> np.ndarray:
    """Cell-centred square (cubic) lattice filling the box [lo, hi] with spacing ``dx``."""
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    counts = np.maximum(np.rint((hi - lo) / dx).astype(int), 0)
    out = np.empty((math.prod(int(c) for c in counts), len(lo)))  # asked for first: a
    # lattice too large for memory fails here, before its axes are filled
    axes = [lo[d] + dx * (np.arange(counts[d]) + 0.5) for d in range(len(lo))]
    for d, g in enumerate(np.meshgrid(*axes, indexing="ij", copy=False)):
        out[:, d] = g.ravel()
    return out


def disc_rings(radius: float, dx: float, beyond: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """A 2D disc as a centre particle and concentric rings: ring k at k dr with
    round(2 pi k) particles (every other ring turned by half a spacing), dr chosen so the
    outer ring lies dr/2 inside the rim. Returns the positions and each particle's area
    (its share of the annulus, so the areas of the disc's own particles sum to
    pi radius^2). Unlike a cut lattice the rim is smooth, with no steps of one spacing.
    ``beyond`` more rings continue the same spacing outside the rim, after the disc's
    particles."""
    rings = max(int(round(radius / dx)), 1)
    dr = radius / (rings - 0.5) if rings > 1 else 2 * radius
    xs, areas = [np.zeros((1, 2))], [np.array([np.pi * (0.5 * dr) ** 2])]
    for k in range(1, rings + beyond):
        count = int(round(2 * np.pi * k))
        theta = (np.arange(count) + 0.5 * (k % 2)) * 2 * np.pi / count
        xs.append(k * dr * np.c_[np.cos(theta), np.sin(theta)])
        areas.append(np.full(count, 2 * np.pi * k * dr * dr / count))
    return np.vstack(xs), np.concatenate(areas)


def block(lo, hi, dx: float, rho0: float, kind: int = FLUID) -> Particles:
    """A lattice block of particles at rest density ``rho0``; mass = rho0 dx^dim."""
    x = lattice(lo, hi, dx)
    dim = x.shape[1]
    return Particles(x=x, v=0.0, mass=rho0 * dx**dim, rho=rho0, kind=kind)


def wall_layers(lo, hi, dx: float, layers: int, rho0: float, walls) -> Particles:
    """Dummy wall particles: ``layers`` lattice rows just outside the faces of [lo, hi].

    ``walls`` lists the faces to build, as (axis, side) pairs with side -1 (low) or +1 (high).
    Rows on a face extend over the corners so that a corner is fully supported.
    """
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    pad = layers * dx
    big_lo, big_hi = lo.copy(), hi.copy()
    for axis, side in walls:
        if side < 0:
            big_lo[axis] -= pad
        else:
            big_hi[axis] += pad
    x = lattice(big_lo, big_hi, dx)
    inside = np.all((x > lo) & (x < hi), axis=1)
    x = x[~inside]
    dim = x.shape[1]
    return Particles(x=x, v=0.0, mass=rho0 * dx**dim, rho=rho0, kind=WALL)
