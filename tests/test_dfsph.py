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
    """One-sided, e_i = rho_i - rho0 + dt drho_i; two-sided, e_i less its fluid mean, the
    mean density no motion of a fluid filling its domain can change."""
    n, nf, rho0, dt = 40, 30, 1000.0, 1e-3
    rho = rho0 * (1.002 + 0.01 * rng.standard_normal(n))
    drho = 10 * rng.standard_normal(n)
    alpha = rng.random(n) * 1e-6
    total = np.where(rng.random(n) < 0.5, rng.random(n), 0.0)
    before = total.copy()
    full = np.where(rng.random(n) < 0.7, 1.0, 0.0)  # the density solve ignores it
    e = rho[:nf] - rho0 + dt * drho[:nf]
    mean = 0.0 if clamp else e.mean()
    got_mean = solver.mean_error(rho, drho, full, nf, rho0, dt, 1.0, np.empty(n), clamp)
    assert math.isclose(got_mean, mean, rel_tol=1e-12, abs_tol=0.0)
    assert clamp or abs(mean) > 1.0  # the fluid's mean density is 0.2% above rho0
    e = e - mean
    active = (e > 0) | (before[:nf] > 0) | (not clamp)
    want = np.abs(np.where(active, e, 0)).sum() / (nf * rho0)
    got = solver.residual(rho, drho, full, total, nf, rho0, dt, 1.0, clamp=clamp, mean=mean)
    assert math.isclose(got, want, rel_tol=1e-12)
    kappa = np.zeros(n)
    solver.increment(rho, drho, full, alpha, kappa, total, nf, rho0, dt, 1.0, 0.5, clamp, mean)
    new = before[:nf] + 0.5 * e * alpha[:nf] / dt**2
    new = np.maximum(new, 0) if clamp else new
    assert clamp or (new < 0).any()  # unclamped, some totals go negative
    np.testing.assert_allclose(total[:nf], new, rtol=1e-13, atol=1e-300)
    np.testing.assert_allclose(kappa[:nf], new - before[:nf], rtol=1e-12, atol=1e-14)
    assert np.array_equal(total[nf:], before[nf:])


def test_two_sided_divergence_solve_keeps_the_mean_rate():
    """The divergence solve (with_rho = 0) of a two-sided fluid leaves the mean of dt
    drho_i alone too: a uniform rate gives no residual and no stiffness."""
    nf, rho0, dt = 20, 1.0, 1e-2
    rho, drho, full = np.full(nf, 1.3), np.full(nf, 0.5), np.ones(nf)
    mean = solver.mean_error(rho, drho, full, nf, rho0, dt, 0.0, np.empty(nf), False)
    assert math.isclose(mean, dt * 0.5)
    total = np.zeros(nf)
    got = solver.residual(rho, drho, full, total, nf, rho0, dt, 0.0, clamp=False, mean=mean)
    assert got < 1e-15
    kappa = np.ones(nf)
    solver.increment(rho, drho, full, np.ones(nf), kappa, total, nf, rho0, dt, 0.0, 0.5, False,
                     mean)
    assert np.abs(total).max() < 1e-9


def test_a_deficient_particle_takes_no_part_in_the_divergence_solve(rng):
    """With fewer neighbours than SPlisHSPlasH's count (full_i = 0), e_i = 0 in the
    divergence solve (with_rho = 0): no residual, no stiffness, its total cleared by the
    warm start; the density solve (with_rho = 1) is unchanged."""
    n, rho0, dt = 30, 1000.0, 1e-3
    rho, drho = np.full(n, rho0), 50.0 + 10 * rng.random(n)  # every particle compresses
    full = np.where(np.arange(n) % 3 == 0, 0.0, 1.0)
    total, kappa = np.ones(n), np.zeros(n)
    solver.warm_start(rho, drho, full, kappa, total, n, rho0, dt, 0.0, True)
    assert np.array_equal(total == 0.0, full == 0.0)
    solver.increment(rho, drho, full, np.ones(n), kappa, total, n, rho0, dt, 0.0, 0.5, True)
    assert np.all(total[full == 0.0] == 0.0) and np.all(total[full == 1.0] > 1.0)
    want = (dt * drho[full == 1.0]).sum() / (n * rho0)
    got = solver.residual(rho, drho, full, np.zeros(n), n, rho0, dt, 0.0)
    assert math.isclose(got, want, rel_tol=1e-12)
    dense = solver.residual(rho, drho, full, np.zeros(n), n, rho0, dt, 1.0)
    assert math.isclose(dense, (dt * drho).sum() / (n * rho0), rel_tol=1e-12)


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


@pytest.mark.unit
def test_the_start_is_not_judged_for_the_unconverged_share(monkeypatch):
    """Steps at the cap within the first GRACE_STEPS do not count; after them the share
    is over the judged steps only, from step 2 GRACE_STEPS on."""
    from types import SimpleNamespace

    monkeypatch.setattr(solver, "GRACE_STEPS", 10)
    cfg = SimpleNamespace(max_iterations=5, unconverged_fraction=0.2,
                          value=lambda name: True)
    judge = solver.DivergenceFree(cfg)
    sim = SimpleNamespace(step_count=0, failure="")
    for n in range(40):  # every start step capped, then 2 in 10 (the allowed 20%)
        sim.step_count = n
        judge._judge(sim, n >= 10 and n % 5 != 4)
    assert sim.failure == "" and judge.unconverged == 6  # 20% of 30: not above
    sim.step_count = 40
    judge._judge(sim, False)
    assert "7 of the 31 steps after the first 10 (23%, allowed 20%)" in sim.failure


def test_background_pressure_needs_the_two_sided_solve_and_starts_the_stiffness():
    """p_b is added to the start's pressure, kappa = (p + p_b) / rho; with a free
    surface (the one-sided solve) it is refused."""
    with pytest.raises(ValueError, match="background_pressure needs solver_clamp=false"):
        _column(background_pressure=1.0)
    sim, _ = _column(background_pressure=0.5, solver_clamp=False)
    s, nf, cfg = sim.state, sim.nf, sim.scheme.cfg
    pb = 0.5 * cfg.rho0 * cfg.U ** 2
    np.testing.assert_allclose(s.kappa_d[:nf], (s.p[:nf] + pb) / s.rho[:nf], rtol=1e-12)
    assert pb > 0 and s.kappa_d[:nf].min() > 0
