"""The dfsph scheme: its solver's compiled steps against NumPy, its start (masses, boundary
volumes, a fresh acceleration every evaluation), the per-step iteration log, and a solver
that keeps hitting its cap ending the run as diverged."""

import csv
import math

import numpy as np
import pytest

from sph.integrators import dfsph as solver
from validation.case import get_case
from validation.params import build_params
from validation.runner import build_simulation, run_sph

pytestmark = pytest.mark.unit


@pytest.mark.parametrize("clamp", (True, False))
def test_projected_jacobi_step_matches_numpy(rng, clamp):
    n, nf, rho0, dt = 40, 30, 1000.0, 1e-3
    rho = rho0 * (1 + 0.01 * rng.standard_normal(n))
    drho = 10 * rng.standard_normal(n)
    alpha = rng.random(n) * 1e-6
    total = np.where(rng.random(n) < 0.5, rng.random(n), 0.0)
    before = total.copy()
    e = rho[:nf] - rho0 + dt * drho[:nf]
    active = (e > 0) | (before[:nf] > 0) | (not clamp)
    want = np.abs(np.where(active, e, 0)).sum() / (nf * rho0)
    assert math.isclose(solver.residual(rho, drho, total, nf, rho0, dt, 1.0, clamp=clamp),
                        want, rel_tol=1e-12)
    kappa = np.zeros(n)
    solver.increment(rho, drho, alpha, kappa, total, nf, rho0, dt, 1.0, 0.5, clamp)
    new = before[:nf] + 0.5 * e * alpha[:nf] / dt**2
    new = np.maximum(new, 0) if clamp else new
    assert clamp or (new < 0).any()  # unclamped, some totals go negative
    np.testing.assert_allclose(total[:nf], new, rtol=1e-13, atol=1e-300)
    np.testing.assert_allclose(kappa[:nf], new - before[:nf], rtol=1e-12, atol=1e-14)
    assert np.array_equal(total[nf:], before[nf:])


def _column(**options):
    case = get_case("hydrostatic_column")
    params = build_params(case.Params, {"dx": "0.1", "t_end": "0.2"})
    sim, _ = build_simulation(case, "dfsph", params, options, None)
    return sim, params


def test_start_has_rho0_inside_and_beside_the_walls():
    """Masses from the lattice's kernel sum, boundary volumes of a lattice cell: every
    particle below the surface row starts at rho0, the ones beside the walls too."""
    sim, p = _column()
    s, nf = sim.state, sim.nf
    below = s.x[:nf, 1] < p.H - 1.5 * p.dx
    np.testing.assert_allclose(s.rho[:nf][below], 1000.0, rtol=1e-12)
    akinci, _ = _column(wall_volume="akinci")
    # eq. 4 over two lattice layers gives the layer next to the fluid too much volume
    assert akinci.state.rho[:nf][below].max() > 1010.0


def test_acceleration_is_fresh_each_evaluation_without_a_force_pass():
    """With no viscosity and no surface tension no pass writes the acceleration: it must
    still be gravity alone after any number of evaluations, not gravity times their
    count."""
    sim, _ = _column(nu=0.0)
    for _ in range(3):
        sim.evaluate(1e-3)
    np.testing.assert_allclose(sim.state.acc[: sim.nf], [[0.0, -9.81]] * sim.nf)


@pytest.mark.smoke
def test_iterations_are_logged_per_step_and_summarised(tmp_path):
    case = get_case("hydrostatic_column")
    params = build_params(case.Params, {"dx": "0.1", "t_end": "0.3"})
    result = run_sph(case, "dfsph", params, tmp_path, show_progress=False)
    assert result["status"] == "ok", result["reason"]
    with open(tmp_path / "log.csv") as fh:
        rows = list(csv.DictReader(fh))
    iters = [float(r["density_iterations"]) for r in rows]
    assert len(rows) == result["steps"] and "divergence_iterations" in rows[0]
    stats = result["solver_iterations"]["density_iterations"]
    assert stats["max"] == max(iters) and math.isclose(stats["mean"], np.mean(iters))
    assert stats["max"] >= 1  # the column needs its pressure: some steps iterate


@pytest.mark.smoke
def test_a_solver_at_its_cap_too_often_ends_the_run_diverged(tmp_path, monkeypatch):
    monkeypatch.setattr(solver, "GRACE_STEPS", 3)
    case = get_case("hydrostatic_column")
    params = build_params(case.Params, {"dx": "0.1", "t_end": "0.3"})
    result = run_sph(case, "dfsph", params, tmp_path, show_progress=False,
                     scheme_overrides={"max_iterations": 1, "density_tolerance": 1e-9,
                                       "unconverged_fraction": 0.2})
    assert result["status"] == "diverged"
    assert "ended at their cap of 1 iterations" in result["reason"]
    assert 3 < result["steps"] < 10 and result["metrics"]["unfinished"] > 0
    assert (tmp_path / "snapshots.pvd").exists()  # partial results are kept
