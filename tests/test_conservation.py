"""Momentum conservation of the symmetric forms, and a periodic lattice at rest stays still."""

import json

import numpy as np
import pytest

from sph import Domain, Health, Simulation, block, make_scheme

pytestmark = pytest.mark.unit
DX = 0.05


def _periodic_box(rng, scheme_name, perturb, steps, vel=0.0, **opts):
    domain = Domain(lo=(0, 0), hi=(1.0, 1.0), periodic=(True, True))
    fluid = block(domain.lo, domain.hi, DX, 1000.0)
    fluid.x += perturb * DX * (rng.random(fluid.x.shape) - 0.5)
    fluid.v[:] = vel * rng.standard_normal(fluid.v.shape)
    probe = make_scheme(scheme_name, dim=2, dx=DX, U=1.0, walls="none", **opts)
    dt = 0.2 * probe.h_eff / probe.cfg.c0
    scheme = make_scheme(scheme_name, dim=2, dx=DX, U=1.0, walls="none", dt=dt, **opts)
    sim = Simulation(fluid, scheme, domain, Health(max_compression=10.0))
    p0 = (sim.state.m[:, None] * sim.state.v).sum(0)
    scale = (sim.state.m * np.linalg.norm(sim.state.v, axis=1)).sum() + 1e-300
    res = sim.run(steps * dt * (1 - 1e-9))
    assert res.status == "ok", res.reason
    p1 = (sim.state.m[:, None] * sim.state.v).sum(0)
    return float(np.abs(p1 - p0).max() / scale), sim


def test_muller_paper_form_conserves_momentum(rng):
    drift, _ = _periodic_box(rng, "muller", 0.3, 50, 0.05, nu=1e-4, pressure_form="rho_j")
    assert drift < 1e-12


def test_muller_rho_i_form_momentum_drift_is_recorded(rng, record_property, capsys):
    drift, _ = _periodic_box(rng, "muller", 0.3, 50, 0.05, nu=1e-4, pressure_form="rho_i")
    record_property("rho_i_form_relative_momentum_drift", drift)
    with capsys.disabled():
        print("\n" + json.dumps({"muller_rho_i_form_relative_momentum_drift": drift}))
    assert np.isfinite(drift)


def test_wcsph_conserves_momentum(rng):
    drift, _ = _periodic_box(rng, "wcsph", 0.3, 50, 0.05, nu=1e-4, diffusion="none")
    assert drift < 1e-12


@pytest.mark.parametrize("name", ("wcsph", "muller"))
def test_periodic_lattice_at_rest_stays_still(name, rng):
    _, sim = _periodic_box(rng, name, 0.0, 100, nu=1e-6)
    assert sim.step_count == 100
    assert np.abs(sim.state.v).max() < 1e-10 * 1.0
