"""The three-dimensional probes (:mod:`validation.probes3d`) against what they must read
on scenes whose answer is known."""

from types import SimpleNamespace

import numpy as np
import pytest

from sph.particles import lattice
from validation.probe_loops import FRACTION_HDX, FRACTION_KERNEL, line_fraction, shepard_at
from validation.probes3d import column_height, face_points, face_pressure

pytestmark = pytest.mark.unit


def _sim(x, p=None, rho0=1000.0, dx=0.1):
    n = len(x)
    state = SimpleNamespace(x=x, m=np.full(n, rho0 * dx**3), rho=np.full(n, rho0),
                            p=np.zeros(n) if p is None else p)
    return SimpleNamespace(state=state, nf=n)


@pytest.mark.parametrize("depth", (0.5, 1.0))
def test_a_still_layer_reads_its_depth(depth):
    """A lattice layer of ``depth`` on the floor: the gauge reads the depth to a tenth of
    a spacing, in the middle and at no cost of the floor (its images fill the support);
    a point off the water reads 0."""
    dx = 0.1
    sim = _sim(lattice((0, 0, 0), (1.0, 1.0, depth), dx), dx=dx)
    assert column_height(sim, (0.5, 0.5), dx, 2.0) == pytest.approx(depth, abs=0.1 * dx)
    assert column_height(sim, (3.0, 0.5), dx, 2.0) == 0.0


def test_the_face_points_cover_the_disc():
    """Their areas sum to pi R^2, and their second moment is the disc's, R^2 / 4."""
    points, areas = face_points((0.0, 0.0, 0.0), 0, 0.2, rings=4)
    assert areas.sum() == pytest.approx(np.pi * 0.1**2)
    assert np.all(points[:, 0] == 0.0)
    second = (areas * points[:, 2] ** 2).sum() / areas.sum()
    assert second == pytest.approx(0.1**2 / 4, rel=0.05)


def test_a_face_in_hydrostatic_water_reads_the_pressure_at_its_centre():
    """Linear pressure in z over a symmetric face: the mean is the centre's value."""
    dx = 0.02
    x = lattice((0, 0, 0), (0.4, 0.4, 0.4), dx)
    p = 1000.0 * 9.81 * (0.4 - x[:, 2])
    sim = _sim(x, p, dx=dx)
    got = face_pressure(sim, (0.2, 0.2, 0.2), 0, 0.06, 2 * dx)
    assert got == pytest.approx(1000.0 * 9.81 * 0.2, rel=1e-3)


def _numpy_fraction(x, volume, points, dx):
    """c = sum_j V_j [W(|r - r_j|) + W(|r - r_j'|)] by a k-d tree, in NumPy."""
    from scipy.spatial import cKDTree

    from sph.kernels import get_kernel
    from validation.probes import kernel_values

    kernel, h = get_kernel(FRACTION_KERNEL), FRACTION_HDX * dx
    images = np.vstack([x, x * [1.0, 1.0, -1.0]])
    pairs = cKDTree(points).sparse_distance_matrix(cKDTree(images), kernel.support * h,
                                                   output_type="coo_matrix")
    w = kernel_values(dim=3)(pairs.data, h, kernel.norm(3, h))
    return np.bincount(pairs.row, w * np.tile(volume, 2)[pairs.col], len(points))


def _numpy_shepard(x, p, points, radius):
    d = np.linalg.norm(x[None, :, :] - points[:, None, :], axis=2)
    w = np.clip(1 - (d / radius) ** 2, 0, None)
    total = w.sum(axis=1)
    return np.where(total > 0, (w * p[None, :]).sum(axis=1) / np.where(total > 0, total, 1),
                    0.0)


@pytest.mark.parametrize("seed", (0, 1))
def test_the_compiled_probe_loops_match_numpy(seed):
    """Random particles near a line and a face: the one-pass loops give the NumPy sums."""
    from sph.kernels import get_kernel

    rng = np.random.default_rng(seed)
    dx = 0.05
    x = rng.uniform((0.2, 0.2, 0.0), (0.5, 0.5, 0.4), (400, 3))
    volume, p = rng.uniform(0.5, 1.5, 400) * dx**3, rng.normal(size=400)
    z = (np.arange(40) + 0.5) * 0.25 * dx
    kernel, h = get_kernel(FRACTION_KERNEL), FRACTION_HDX * dx
    got = line_fraction(x, volume, 0.33, 0.36, z, h, kernel.norm(3, h), kernel.support * h)
    line = np.column_stack([np.full_like(z, 0.33), np.full_like(z, 0.36), z])
    want = _numpy_fraction(x, volume, line, dx)
    assert want.max() > 0.1 and got == pytest.approx(want, rel=1e-12, abs=1e-14)
    points, _ = face_points((0.3, 0.35, 0.2), 0, 0.1)
    points = np.vstack([points, [[5.0, 5.0, 5.0]]])  # and one point out of range
    got = shepard_at(x, p, points, 2 * dx)
    want = _numpy_shepard(x, p, points, 2 * dx)
    assert got[-1] == 0.0 and got == pytest.approx(want, rel=1e-12, abs=1e-14)
