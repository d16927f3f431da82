"""The cavity's velocity at fixed points, from particles or from cells, and the primary
vortex's centre from it.

Particles: the Shepard-normalised kernel interpolation
v(x) = sum_j V_j v_j W(|x - x_j|, h) / sum_j V_j W(|x - x_j|, h), V_j = m_j / rho_j,
with Wendland C2 at h = ``SAMPLE_HDX`` dx, over the fluid particles and a lattice of wall
points (:func:`wall_points`), each carrying its wall's prescribed velocity (the lid's U,
the others' zero): near a wall the sum then reaches across the wall as a grid's
boundary value does, rather than averaging the fluid on one side only.
Cells: bilinear interpolation of the cell-centred field, padded with the walls' values
on the cavity's sides.
Vortex: the stream function psi(x, y) = int_0^y u dy' (psi = 0 on the walls), on a
lattice of points; its minimum, refined by a parabola through its neighbours along each
axis (Ghia et al. 1982, Table V, locate the centre the same way on their grid).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.interpolate import RegularGridInterpolator
from scipy.spatial import cKDTree

from sph.kernels import get_kernel
from sph.particles import wall_layers
from validation.probes import kernel_values

SAMPLE_KERNEL = "wendland_c2"
SAMPLE_HDX = 1.5  # the interpolation's h / dx: about 28 particles inside a support
VORTEX_POINTS = 65  # lattice points across L of the stream function


def wall_points(L: float, U: float, dx: float) -> tuple:
    """(x, v, volume) of the walls the interpolation sums over: lattice rows of spacing
    dx outside the four sides, a full support deep, each of volume dx^2 with its wall's
    velocity (U along x above y = L, corners included; zero elsewhere). The same for
    every particle solver, whatever walls it runs with."""
    layers = math.ceil(get_kernel(SAMPLE_KERNEL).support * SAMPLE_HDX - 1e-9)
    walls = wall_layers((0.0, 0.0), (L, L), dx, layers, 1.0,
                        [(0, -1), (0, 1), (1, -1), (1, 1)])
    v = np.zeros_like(walls.x)
    v[walls.x[:, 1] > L, 0] = U
    return walls.x, v, np.full(len(walls.x), dx * dx)


def particle_sampler(fluid, walls, dx: float):
    """points (n, 2) -> velocities (n, 2), interpolated from the fluid (a state with
    x, v, m, rho; its first ``nf`` rows) and the walls' (x, v, volume) (see the
    module's docstring)."""
    k = get_kernel(SAMPLE_KERNEL)
    h = SAMPLE_HDX * dx
    values, norm = kernel_values(SAMPLE_KERNEL), k.norm(2, h)
    x, v, volume = (np.concatenate([a, b]) for a, b in zip(fluid, walls, strict=True))
    tree = cKDTree(x)

    def sample(points):
        points = np.asarray(points, float)
        pairs = cKDTree(points).sparse_distance_matrix(tree, k.support * h,
                                                       output_type="coo_matrix")
        weight = values(pairs.data, h, norm) * volume[pairs.col]
        total = np.bincount(pairs.row, weight, len(points))
        out = np.stack([np.bincount(pairs.row, weight * v[pairs.col, c], len(points))
                        for c in range(2)], axis=1)
        return out / np.where(total > 0, total, 1.0)[:, None]

    return sample


def cell_sampler(xy, v, L: float, U: float):
    """points -> velocities, bilinear in the cell-centred field v at xy of a uniform
    mesh over the cavity [0, L]^2, with u = U on the lid (y = L) and zero on the other
    walls."""
    xs, ys = np.unique(np.round(xy[:, 0], 12)), np.unique(np.round(xy[:, 1], 12))
    ix = np.searchsorted(xs, np.round(xy[:, 0], 12))
    iy = np.searchsorted(ys, np.round(xy[:, 1], 12))
    grid = np.zeros((xs.size + 2, ys.size + 2, 2))
    grid[ix + 1, iy + 1] = v[:, :2]
    grid[:, -1, 0] = U  # the lid, its corners included
    axes = (np.concatenate([[0.0], xs, [L]]), np.concatenate([[0.0], ys, [L]]))
    interp = [RegularGridInterpolator(axes, grid[..., c]) for c in range(2)]

    def sample(points):
        points = np.clip(np.asarray(points, float), 0.0, L)
        return np.stack([f(points) for f in interp], axis=1)

    return sample


def centreline_values(sample, L: float, ys, xs) -> tuple:
    """u at (L/2, y) for each of ``ys`` and v at (x, L/2) for each of ``xs`` (in L)."""
    u = sample(np.column_stack([np.full(len(ys), 0.5 * L), np.asarray(ys) * L]))[:, 0]
    v = sample(np.column_stack([np.asarray(xs) * L, np.full(len(xs), 0.5 * L)]))[:, 1]
    return u, v


def _vertex(f, k: int) -> float:
    """The offset in (-1, 1) of the vertex of the parabola through f[k-1], f[k], f[k+1]."""
    if k <= 0 or k >= len(f) - 1:
        return 0.0
    curv = f[k - 1] - 2 * f[k] + f[k + 1]
    return float(np.clip(0.5 * (f[k - 1] - f[k + 1]) / curv, -1, 1)) if curv > 0 else 0.0


def primary_vortex(sample, L: float, U: float) -> tuple:
    """(x, y, psi) of the stream function's minimum, in L and U L."""
    n = VORTEX_POINTS
    c = np.linspace(0.0, L, n)
    X, Y = np.meshgrid(c, c, indexing="ij")
    u = sample(np.column_stack([X.ravel(), Y.ravel()]))[:, 0].reshape(n, n)
    dy = c[1] - c[0]
    psi = np.concatenate([np.zeros((n, 1)), np.cumsum(0.5 * (u[:, 1:] + u[:, :-1]) * dy,
                                                     axis=1)], axis=1)
    i, j = np.unravel_index(np.argmin(psi[1:-1, 1:-1]), (n - 2, n - 2))
    i, j = i + 1, j + 1
    x = c[i] + _vertex(psi[:, j], i) * dy
    y = c[j] + _vertex(psi[i, :], j) * dy
    return x / L, y / L, float(psi[i, j] / (U * L))
