"""The step of divergence-free SPH (Bender & Koschier 2015; 2017, Algorithm 1):

1. at x^n, with rho^n and alpha^n from the last evaluation, make the velocity field
   divergence-free: iterate the stiffness kappa^v until the mean of dt D rho / Dt / rho0
   is below ``divergence_tolerance``;
2. v* = v^n + dt a_nonpressure (gravity, viscosity, surface tension);
3. make the predicted density constant: iterate kappa until the mean of
   (rho_i + dt D rho_i / Dt - rho0) / rho0 is below ``density_tolerance``;
4. x^{n+1} = x^n + dt v^{n+1}, then evaluate rho, alpha and a_nonpressure there.

Each iteration is one pass for D rho / Dt = sum_j m_j v_ij . grad W_ij (``drho``) and one
for the acceleration of the stiffness increment (``pressure``), a Jacobi step
kappa_i += e_i alpha_i / dt^2 with e_i = max(rho_i + dt D rho_i / Dt - rho0, 0) (step 3)
or max(dt D rho_i / Dt, 0) (step 1): only compression is corrected, so a free surface
pulls on nothing. The error is the mean of e_i / rho0 over the fluid; each solver makes
at least ``MIN_ITERATIONS``. Each starts from half its stiffness of the previous step,
where the particle is predicted to compress, and from 0 elsewhere (the warm start of
Bender & Koschier 2017, sec. 4.3, as SPlisHSPlasH applies it). kappa = p / rho is
the pressure itself, independent of dt. A solver that ends at ``max_iterations`` above
its tolerance counts as unconverged; when more than ``unconverged_fraction`` of the
steps (after the first 100) are, the run ends ``diverged``.
"""

import numpy as np
from numba import njit, prange

from sph.integrators import INTEGRATORS
from sph.updates import drift, kick

WARM = 0.5  # share of the last step's stiffness a solver starts from
MIN_ITERATIONS = 2
GRACE_STEPS = 100  # steps before the unconverged share is judged (a start-up transient)


@njit(cache=True, parallel=True)
def warm_start(rho, drho, kappa, total, nf, rho0, dt, with_rho):
    """kappa_i = total_i = WARM total_i where the particle is predicted to compress, else 0."""
    for i in prange(nf):
        e = with_rho * (rho[i] - rho0) + dt * drho[i]
        total[i] = WARM * total[i] if e > 0.0 else 0.0
        kappa[i] = total[i]


@njit(cache=True, parallel=True)
def residual(rho, drho, nf, rho0, dt, with_rho):
    """The mean over the fluid of e_i / rho0, e_i = max(with_rho (rho_i - rho0) + dt drho_i, 0)."""
    err = 0.0
    for i in prange(nf):
        err += max(with_rho * (rho[i] - rho0) + dt * drho[i], 0.0)
    return err / (max(nf, 1) * rho0)


@njit(cache=True, parallel=True)
def increment(rho, drho, alpha, kappa, total, nf, rho0, dt, with_rho):
    """kappa_i = e_i alpha_i / dt^2 (e_i as in :func:`residual`), added into total_i."""
    inv = 1.0 / (dt * dt)
    for i in prange(nf):
        e = max(with_rho * (rho[i] - rho0) + dt * drho[i], 0.0)
        kappa[i] = inv * e * alpha[i]
        total[i] += kappa[i]


@njit(cache=True, parallel=True)
def pressure_of(p, rho, total, nf):
    for i in prange(nf):
        p[i] = total[i] * rho[i]


@INTEGRATORS.add("dfsph")
class DivergenceFree:
    def __init__(self, cfg):
        self.cfg = cfg
        self.cap = int(cfg.max_iterations)
        self.unconverged = 0

    def _apply(self, sim, dt):
        """The acceleration of the increments in ``kappa``, kicked into v."""
        sim.solve("pressure")
        kick(sim.state.v, sim.state.dvp, sim.nf, dt)

    def _solve(self, sim, dt, total, tol, with_rho) -> tuple[int, bool]:
        """Warm start, then Jacobi steps until the error is below ``tol``: (iterations,
        converged)."""
        s, nf, rho0 = sim.state, sim.nf, self.cfg.rho0
        sim.solve("drho")
        warm_start(s.rho, s.drho, s.kappa, total, nf, rho0, dt, with_rho)
        if np.any(total[:nf]):
            self._apply(sim, dt)
            sim.solve("drho")
        for it in range(1, self.cap + 1):
            increment(s.rho, s.drho, s.alpha, s.kappa, total, nf, rho0, dt, with_rho)
            self._apply(sim, dt)
            sim.solve("drho")
            if it >= MIN_ITERATIONS and residual(s.rho, s.drho, nf, rho0, dt, with_rho) <= tol:
                return it, True
        return self.cap, False

    def step(self, sim, dt):
        s, nf, cfg = sim.state, sim.nf, self.cfg
        n_div, ok_div = self._solve(sim, dt, s.kappa_v, cfg.divergence_tolerance, 0.0)
        kick(s.v, s.acc, nf, dt)
        n_rho, ok_rho = self._solve(sim, dt, s.kappa_d, cfg.density_tolerance, 1.0)
        pressure_of(s.p, s.rho, s.kappa_d, nf)
        drift(s.x, s.v, nf, dt, sim.cells.lo, sim.cells.box, sim.cells.periodic)
        sim.constrain()
        sim.evaluate(dt)
        sim.step_info = {"density_iterations": n_rho, "divergence_iterations": n_div}
        self._judge(sim, ok_div and ok_rho)

    def _judge(self, sim, converged: bool) -> None:
        self.unconverged += 0 if converged else 1
        steps = sim.step_count + 1
        share = self.unconverged / steps
        if steps > GRACE_STEPS and share > self.cfg.unconverged_fraction:
            sim.failure = (f"the pressure solvers ended at their cap of {self.cap} "
                           f"iterations above tolerance in {self.unconverged} of {steps} "
                           f"steps ({share:.0%}, allowed "
                           f"{self.cfg.unconverged_fraction:.0%})")
