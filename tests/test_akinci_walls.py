"""Akinci et al. (2012) boundary particles: the wall volumes and the wall velocity the
viscous term sees against NumPy, and a fluid layer on a wall that sees no density
deficit with them (0.70 rho0 without, at h = 3 dx)."""

import numpy as np
import pytest
from terms.common import cubic_spline, pairs, poly6, random_state, run_pass

from sph.kernels import get_kernel
from sph.walls.akinci import wall_volumes
from validation.case import get_case
from validation.params import build_params
from validation.runner import build_simulation

pytestmark = pytest.mark.unit


@pytest.mark.parametrize("dim", (2, 3))
def test_wall_volumes_match_numpy(dim, rng):
    nf, nw, h = 20, 80, 0.12
    x = rng.random((nf + nw, dim)) * 0.5
    k = get_kernel("poly6")
    got = wall_volumes(x, nf, h, k.impl.w, h, k.norm(dim, h), dim)
    _, r, mask = pairs(x[nf:], h, include_self=True)
    want = 1.0 / np.where(mask, poly6(r, h, dim)[0], 0.0).sum(1)
    np.testing.assert_allclose(got, want, rtol=1e-12)


@pytest.mark.parametrize("free_slip", (0.0, 1.0))
@pytest.mark.parametrize("dim", (2, 3))
def test_wall_velocity_is_extrapolated_from_the_fluid(dim, free_slip, rng):
    """v~_b = 2 v_b - v_f (no-slip) or v_f (free-slip), v_f the Shepard mean of the fluid
    velocity around b (Adami et al. 2012, eq. 23), for boundary particles under Morris
    viscosity."""
    from sph.schemes import make_scheme

    parts, state, domain = random_state(rng, dim)
    nf = parts.n_fluid
    scheme = make_scheme("dfsph", dim=dim, dx=0.05, nu=1e-3,
                         wall_velocity="free_slip" if free_slip else "no_slip")
    walls = dict(scheme.passes)["walls"]
    [term] = walls.terms
    assert term.name == "akinci_wall_velocity"
    before = state.vt[nf:].copy()
    run_pass(term, state, domain, scheme.consts, nf, dim, targets="wall", sources="fluid",
             finisher=walls.finisher)
    _, r, mask = pairs(state.x, scheme.consts["cutoff"])
    w = np.where(mask[nf:, :nf], cubic_spline(r[nf:, :nf], scheme.consts["h"], dim)[0], 0.0)
    total = w.sum(1)
    near = total > 0
    vf = (w @ state.v[:nf])[near] / total[near, None]
    want = vf if free_slip else 2 * state.v[nf:][near] - vf
    np.testing.assert_allclose(state.vt[nf:][near], want, rtol=1e-12, atol=1e-12)
    # with no fluid within the support, the wall keeps its own velocity
    np.testing.assert_allclose(state.vt[nf:][~near], state.v[nf:][~near], rtol=1e-12)
    assert not np.array_equal(state.vt[nf:], before)


def _bottom_density(walls: str) -> float:
    """Mean summation density / rho0 of the hydrostatic column's first fluid row, the
    column started at rho0 everywhere."""
    case = get_case("hydrostatic_column")
    params = build_params(case.Params, {"dx": 0.1, "start": "uniform"})
    sim, _ = build_simulation(case, "muller", params, {"walls": walls, "hdx": 3.0})
    sim.evaluate()
    s = sim.state
    x, rho = s.x[: sim.nf], s.rho[: sim.nf] / 1000.0
    bottom = x[:, 1] < x[:, 1].min() + 1e-9
    centre = bottom & (np.abs(x[:, 0] - 0.5) < 0.25)
    return float(rho[centre].mean()), int(s.x.shape[0] - sim.nf)


def test_boundary_particles_fill_the_density_deficit_at_a_wall():
    plain, walls_plain = _bottom_density("reflect")
    akinci, walls_akinci = _bottom_density("akinci")
    assert walls_plain == 0 and walls_akinci > 0
    assert plain < 0.9  # the deficit of a reflecting wall
    assert abs(akinci - 1.0) < 0.05 and akinci > plain + 0.1
