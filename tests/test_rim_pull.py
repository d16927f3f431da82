"""The inward pull of the surface force on a drop at rest, per unit length of its rim:
sigma / R by Laplace's law. CSF's curvature, -div(n / |n|), gives it; Müller's eq. (19),
-lap(c) / |n| of a colour field only the fluid carries, gives a pull of order sigma / h
that grows as the support shrinks (the mechanism of its drop's collapse)."""

import numpy as np
import pytest

from validation.case import get_case
from validation.params import build_params
from validation.runner import build_simulation

pytestmark = pytest.mark.unit


def rim_pull(dx: float, options: dict) -> float:
    """sum_i m_i a_i . r^_i / (2 pi R) of the surface force alone (the run with sigma
    less the run without), after the first force evaluation of the drop at rest."""
    case = get_case("droplet_oscillation")
    params = build_params(case.Params, {"dx": dx, "eps": 0.0})
    acc = []
    for sigma in (params.sigma, 0.0):
        sim, _ = build_simulation(case, "muller", params, dict(options, sigma=sigma))
        sim.run(sim.t + 1e-9)
        acc.append(sim.state.acc[: sim.nf].copy())
    s, nf = sim.state, sim.nf
    rhat = s.x[:nf] / np.linalg.norm(s.x[:nf], axis=1)[:, None]
    force = (acc[0] - acc[1]) * s.m[:nf, None]
    return float(-(force * rhat).sum() / (2 * np.pi * params.R)) / (params.sigma / params.R)


def test_csf_pulls_the_rim_with_the_laplace_pressure():
    for dx in (0.1, 0.05):
        assert rim_pull(dx, {"surface_tension": "csf", "eos": "clamped"}) == \
            pytest.approx(1.0, rel=0.3)


def test_the_colour_field_force_pulls_the_rim_as_one_over_the_support():
    paper = {"eos": "clamped", "surface_tension": "colour", "density": "summation",
             "pressure_pair": "mean"}  # the paper's scheme, not the drop's choices
    coarse, fine = (rim_pull(dx, paper) for dx in (0.1, 0.05))
    assert coarse > 3.0 and fine / coarse == pytest.approx(2.0, rel=0.15)
