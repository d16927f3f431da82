"""The fused pass: one traversal for the density rate and the forces, with the pressure
of a predicted density that is corrected after the pass."""

import numpy as np
import pytest

from sph.schemes import make_scheme
from sph.updates import correct_density, predict_density

pytestmark = pytest.mark.unit


def test_fused_scheme_sums_the_density_rate_in_the_force_pass():
    opts = dict(nu=1e-6, gravity=(0, -9.81))
    two = make_scheme("wcsph", dim=2, dx=0.01, **opts)
    one = make_scheme("wcsph", dim=2, dx=0.01, fused_pass=True, **opts)
    assert [ph for ph, _ in two.passes] == ["density", "walls", "forces"]
    assert [ph for ph, _ in one.passes] == ["walls", "forces"]
    forces = dict(one.passes)["forces"]
    names = [t.name for t in forces.terms]
    assert names[:2] == ["continuity", "density_diffusion"] and "pressure_gradient" in names
    assert "update:predicted_density" in one.parts and "drho_prev" in one.fields


def test_predicted_then_corrected_density_is_rho_plus_dt_times_the_new_rate(rng):
    nf, dt = 50, 1e-3
    rho = 1000 + rng.standard_normal(60)
    old_rate, new_rate = rng.standard_normal(60), rng.standard_normal(60)
    start = rho.copy()
    drho, prev = old_rate.copy(), np.zeros(60)
    predict_density(rho, drho, prev, nf, dt)
    np.testing.assert_allclose(rho[:nf], start[:nf] + dt * old_rate[:nf], rtol=1e-15)
    assert np.array_equal(prev[:nf], old_rate[:nf]) and np.array_equal(rho[nf:], start[nf:])
    drho[:] = new_rate  # the pass writes the new rate
    correct_density(rho, drho, prev, nf, dt)
    np.testing.assert_allclose(rho[:nf], start[:nf] + dt * new_rate[:nf], rtol=1e-13)
