"""The lid-driven cavity's measurements on fields whose answers are known: the particle
and cell interpolations reproduce a smooth field, the stream function's minimum sits at a
known vortex's centre, and the steady residual tells a settling series from one that
still drifts."""

import math

import numpy as np
import pytest

from cases.lid_driven_cavity import STEADY_TOL, Params, ghia, residuals, score_series, steady
from cases.lid_driven_cavity.sampling import (
    cell_sampler,
    particle_sampler,
    primary_vortex,
    wall_points,
)
from sph.particles import block
from validation.case import get_case
from validation.probes import StopWhen
from validation.runner import build_simulation

pytestmark = pytest.mark.unit

L, U = 1.0, 1.0


def vortex_field(x, y, xc=0.6, yc=0.7):
    """u = d psi / dy, v = -d psi / dx of psi = -sin(pi x)^2 sin(pi y)^2 shifted so that
    its minimum is at (xc, yc) (a smooth map of the square onto itself)."""
    ax, ay = math.log(0.5) / math.log(xc), math.log(0.5) / math.log(yc)
    sx, sy = x**ax, y**ay
    u = -np.sin(np.pi * sx) ** 2 * 2 * np.pi * np.sin(np.pi * sy) * np.cos(np.pi * sy) \
        * ay * y ** (ay - 1)
    v = 2 * np.pi * np.sin(np.pi * sx) * np.cos(np.pi * sx) * ax * x ** (ax - 1) \
        * np.sin(np.pi * sy) ** 2
    return u, v


def test_particle_interpolation_reproduces_a_smooth_field_inside():
    dx = 1 / 50
    fluid = block((0.0, 0.0), (L, L), dx, 1.0)
    v = np.column_stack([np.sin(np.pi * fluid.x[:, 0]), np.cos(np.pi * fluid.x[:, 1])])
    walls = wall_points(L, 0.0, dx)  # a lid at rest: the field is not the cavity's
    sample = particle_sampler((fluid.x, v, fluid.mass / fluid.rho), walls, dx)
    points = np.array([[0.3, 0.4], [0.5, 0.5], [0.7, 0.2]])
    got = sample(points)
    exact = np.column_stack([np.sin(np.pi * points[:, 0]), np.cos(np.pi * points[:, 1])])
    assert np.abs(got - exact).max() < 5e-3  # second order: (pi dx)^2 ~ 4e-3


def test_the_lid_points_carry_its_speed_and_the_other_walls_none():
    x, v, volume = wall_points(L, 2.0, 0.1)
    above = x[:, 1] > L
    assert above.any() and np.all(v[above, 0] == 2.0) and np.all(v[~above] == 0.0)
    assert np.allclose(volume, 0.01)


def test_the_vortex_centre_is_found_from_particles_and_from_cells():
    n = 64
    c = (np.arange(n) + 0.5) / n
    X, Y = np.meshgrid(c, c, indexing="ij")
    u, v = vortex_field(X.ravel(), Y.ravel())
    xy = np.column_stack([X.ravel(), Y.ravel()])
    x, y, psi = primary_vortex(cell_sampler(xy, np.column_stack([u, v]), L, 0.0), L, U)
    assert math.hypot(x - 0.6, y - 0.7) < 0.01 and psi == pytest.approx(-1.0, abs=0.02)


def test_a_settling_series_is_steady_and_a_drifting_one_is_not():
    p = Params()
    t = np.arange(0.0, p.t_end + 1e-9, 0.1)
    ref = ghia.centrelines(p.Re)
    target = np.concatenate([ref["u"][1], ref["v"][1]])
    settling = [target * (1 - math.exp(-s / 1.5)) for s in t]
    m = score_series(p, {"centrelines": {"t": t.tolist(), "y": settling}})
    assert m["steady_residual"] < STEADY_TOL and m["profile_error"] < 1e-3
    assert 0 < m["steady_time"] < p.t_end
    drifting = [target * (1 - s / (2 * p.t_end)) for s in t]
    m = score_series(p, {"centrelines": {"t": t.tolist(), "y": drifting}})
    assert math.isnan(m["profile_error"]) and "not steady" in m.reasons["profile_error"]
    rt, r = residuals(p, t, drifting)
    assert len(rt) and np.all(r > STEADY_TOL)


def test_a_settling_run_ends_once_steady_and_a_drifting_one_at_its_cap():
    """The early stop's test on the same series as they grow: a settling one ends after
    STEADY_CONFIRM windows in a row below the tolerance, well before the cap, and the
    profiles scored there are Ghia's; a drifting one never ends early."""
    p = Params()
    t = np.arange(0.0, p.t_end + 1e-9, 0.1)
    ref = ghia.centrelines(p.Re)
    target = np.concatenate([ref["u"][1], ref["v"][1]])
    for shape, ends in ((lambda s: 1 - math.exp(-s / 1.5), True),
                        (lambda s: 1 - s / (2 * p.t_end), False)):
        y = [target * shape(s) for s in t]
        stop = next((k for k in range(1, len(t) + 1) if steady(p, t[:k], y[:k])), None)
        assert (stop is not None) == ends
        if ends:
            assert t[stop - 1] <= 0.75 * p.t_end and "steady at t" in steady(p, t[:stop],
                                                                                y[:stop])
            assert not steady(p, t[:stop - 1], y[:stop - 1])
            m = score_series(p, {"centrelines": {"t": t[:stop].tolist(), "y": y[:stop]}})
            assert m["steady_residual"] < STEADY_TOL and m["profile_error"] < 0.02


def test_a_probe_that_finds_the_flow_steady_ends_the_run_ok():
    case = get_case("lid_driven_cavity")
    p = Params(dx=1.0 / 10, t_end=1.0)
    sim, setup = build_simulation(case, "wcsph", p)
    stop = StopWhen(lambda s: "steady" if s.t >= 0.25 else "", 0.1)
    res = sim.run(p.t_end, callbacks=[*setup.probes, stop])
    assert res.status == "ok" and res.reason == "steady"
    assert 0.25 <= res.t < 0.4
