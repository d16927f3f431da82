"""The concentric-ring disc, and the free-surface curvature measured on it."""

import math

import numpy as np
import pytest
from scipy.spatial import cKDTree

from sph import Domain, Simulation
from sph.particles import Particles, disc_rings
from sph.schemes import make_scheme

pytestmark = pytest.mark.unit


@pytest.mark.parametrize("radius, dx", ((1.0, 0.05), (1.0, 0.1), (0.3, 0.011)))
def test_disc_rings_area_and_spacing(radius, dx):
    x, area = disc_rings(radius, dx)
    rings = round(radius / dx)
    dr = radius / (rings - 0.5)
    assert area.sum() == pytest.approx(math.pi * radius**2, rel=1e-12)
    assert np.linalg.norm(x, axis=1).max() == pytest.approx(radius - 0.5 * dr, rel=1e-12)
    nearest = cKDTree(x).query(x, k=2)[0][:, 1]
    assert nearest.min() > 0.8 * dr and nearest.max() < 1.2 * dr
    assert area[0] == pytest.approx(0.25 * math.pi * dr * dr)  # the centre particle
    assert area[1:].min() > 0.95 * dr * dr and area[1:].max() < 1.05 * dr * dr


def test_band_curvature_of_a_ring_disc_is_one_over_its_radius():
    """A disc of radius 1 at R/20: every rim particle, and only the rim, carries a
    curvature, and the band value there averages 1 / (R - dr/2), the radius of the rim ring,
    to 0.1% (so the mean pressure offset is the Laplace jump of that circle). Particle by
    particle it is within 5%: the inner rings, turned against the rim, leave a ripple of
    about 2.7% rms."""
    x, area = disc_rings(1.0, 0.05)
    scheme = make_scheme("wcsph", dim=2, dx=0.05, sigma=1.0, nu=0.0, rho0=1.0, walls="none")
    sim = Simulation(Particles(x=x, v=0.0, mass=area, rho=1.0), scheme,
                     Domain(lo=(-3, -3), hi=(3, 3)))
    sim.evaluate()
    r = np.linalg.norm(x, axis=1)
    rim = r > r.max() - 1e-9
    kappa = sim.state.curv[: sim.nf]
    band = sim.state.curv_band[: sim.nf]
    assert np.all(kappa[rim] != 0) and np.all(kappa[~rim] == 0)
    assert band[rim].mean() == pytest.approx(1.0 / r.max(), rel=1e-3)
    np.testing.assert_allclose(band[rim], 1.0 / r.max(), rtol=0.05)


def test_a_drop_in_a_surrounding_fluid_keeps_its_own_particles_and_areas():
    from cases.droplet_oscillation import WALL_RINGS, Params, ellipse
    from sph.particles import FLUID, OUTER, WALL

    p = Params(dx=0.1)
    alone, surrounded = ellipse(p, 0.05), ellipse(p, 0.05, rho_out=0.5)
    nf = alone.n
    assert surrounded.n_fluid == nf and np.array_equal(surrounded.x[:nf], alone.x)
    area = surrounded.mass / surrounded.rho
    rings = round(p.R / p.dx)
    dr = p.R / (rings - 0.5)
    last = int(3 * p.R / dr - 0.5)
    assert np.isclose(area[surrounded.kind == FLUID].sum(), np.pi * p.R**2)
    assert np.isclose(area.sum(), np.pi * ((last + 0.5) * dr) ** 2)  # out to the box
    assert np.isclose(area[surrounded.kind == WALL].sum(),
                      np.pi * (last + 0.5) ** 2 * dr**2
                      - np.pi * (last + 0.5 - WALL_RINGS) ** 2 * dr**2)
    outer = surrounded.kind == OUTER
    assert np.all(surrounded.rho[outer] == 0.5) and np.all(surrounded.p[outer] == 0.0)
