"""A case that starts from a pressure field starts from it whatever the scheme options."""

import numpy as np
import pytest

from cases.hydrostatic_column.analytic import hydrostatic_pressure
from sph.eos import density_for, start_at_pressure
from sph.particles import Particles
from sph.schemes import make_scheme
from validation.case import get_case
from validation.params import build_params
from validation.runner import build_simulation

pytestmark = pytest.mark.unit


def test_start_at_pressure_keeps_volumes_and_leaves_walls():
    consts = make_scheme("wcsph", dim=2, dx=0.1, rho0=1000.0, U=2.0).consts
    parts = Particles(x=np.zeros((4, 2)), v=0.0, mass=[10.0, 20.0, 30.0, 40.0],
                      rho=1000.0, p=[0.0, 1e3, 2e3, 5e3], kind=[0, 0, 0, 1])
    volume = parts.mass / parts.rho
    start_at_pressure(parts, consts)
    np.testing.assert_allclose(parts.rho[:3], density_for(np.array([0.0, 1e3, 2e3]), consts))
    np.testing.assert_allclose(parts.mass / parts.rho, volume)
    assert parts.rho[3] == 1000.0 and parts.mass[3] == 40.0
    assert parts.rho[2] > parts.rho[1] > parts.rho[0] == 1000.0


@pytest.mark.parametrize("c0_factor", (5.0, 10.0, 40.0))
def test_hydrostatic_start_follows_the_sound_speed_option(c0_factor):
    """The stability map varies c0_factor: each run must start hydrostatic under its own
    EOS (before the fix the density was always that of c0_factor = 10)."""
    case = get_case("hydrostatic_column")
    p = build_params(case.Params, {"dx": 0.1})
    sim, _ = build_simulation(case, "wcsph", p, {"c0_factor": c0_factor})
    sim.evaluate()
    x = sim.state.x[: sim.nf]
    want = hydrostatic_pressure(x[:, 1], p.rho0, p.g, p.H)
    np.testing.assert_allclose(sim.state.p[: sim.nf], want, rtol=1e-9, atol=1e-9 * want.max())
