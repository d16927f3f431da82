"""The step of divergence-free SPH (Bender & Koschier 2015; 2017, Algorithm 1):

1. at x^n, with rho^n and alpha^n from the last evaluation, make the velocity field
   divergence-free: iterate the stiffness kappa^v until the mean of dt D rho / Dt / rho0
   is below ``divergence_tolerance``;
2. v* = v^n + dt a_nonpressure (gravity, viscosity, surface tension);
3. make the predicted density constant: iterate kappa until the mean of
   (rho_i + dt D rho_i / Dt - rho0) / rho0 is below ``density_tolerance``;
4. x^{n+1} = x^n + dt v^{n+1}, then evaluate rho, alpha and a_nonpressure there.

Each iteration is one pass for D rho / Dt = sum_j m_j v_ij . grad W_ij (``drho``) and one
for the acceleration of the stiffness increment (``pressure``), with
kappa += omega e_i alpha_i / dt^2, e_i the predicted density error (step 3) or
dt D rho_i / Dt (step 1). The solvers are projected Jacobi iterations: each total
stiffness stays >= 0, so a free surface pulls on nothing, while an over-pressured
particle's total may fall again (its residual counts until it reaches 0). Jacobi converges
only for omega < 2 / lambda_max of the diagonally scaled system; on the 2D lattice at
h = dx (cubic spline) lambda_max = 2.22 by power iteration, so omega = 1 (SPlisHSPlasH's
choice) diverges there, and omega = 0.5 converges. The same system barely sees a
particle-scale pattern of stiffness (Rayleigh quotient 0.012 for a checkerboard, 0.06
for stripes): the iteration neither makes nor damps such a pattern, which is why the
pressure of a column at rest scatters from particle to particle. Each solver starts
from its total of the previous step where the particle is predicted to compress, and
from 0 elsewhere (a warm start in full: kappa = p / rho is the pressure itself, so it is
the answer of the last step; the condition is SPlisHSPlasH's). Without the condition a
droplet that flew off the impact case's surge kept the stiffness it had in the bulk,
which the bulk's mean error never called back, and its next contact multiplied the
kinetic energy by 60 in one step.
With ``solver_clamp`` off, the constraint is two-sided: the totals may fall below 0 and
every particle's error counts, for a fluid that fills its domain (a periodic square,
a closed box), where an expanded particle must be pulled back as a compressed one is
pushed: one-sided, such a fluid only ever pushes, and its density drifts until the
solver hits its cap every step. Two-sided, each error is taken less the fluid's mean
(:func:`mean_error`): the mean density of a fluid that fills its domain is fixed by the
domain, and driving it to rho0 raised a uniform stiffness without bound (the Taylor-
Green vortex at L/25 then lost 80% of its energy by t = 0.1, the solve at its cap from
the third step). The pressure's level is then free; ``background_pressure`` sets it
above the flow's own pressure range, where a negative total would pair the particles
(the tensile instability).
The divergence solve leaves out a particle with fewer neighbours than 20 in 3D (7 in 2D)
within the support of 2 dx (its e_i = 0), the rule of SPlisHSPlasH's TimeStepDFSPH
(``divergence_deficiency``; one-sided solves only, since a two-sided one fills its
domain): the free surface's layer and a splash hold fewer, and their alpha_i comes from a
sparse sum of gradients. Without the rule one splash particle's speed ran away in SPHERIC
Test 2 at dx = 0.075 and 0.05 m (the step fell to 1e-4 of the first); with it both runs
reach 3.2 s.
A solver that ends at ``max_iterations`` above its tolerance counts as unconverged;
when more than ``unconverged_fraction`` of the steps after the first 200 are (judged
from step 400 on), the run ends ``diverged``; the start from the set-up state is not
counted.
"""

import numpy as np
from numba import njit, prange

from sph.config import option
from sph.integrators import INTEGRATORS
from sph.updates import drift, kick

OPTIONS = {"solver_clamp": option(True, "dfsph: each total stiffness stays >= 0, so a free "
                                  "surface pulls on nothing (off: a two-sided constraint, "
                                  "for a fluid that fills its domain)"),
           "divergence_deficiency": option(True, "dfsph: a particle with fewer neighbours "
                                           "than 20 in 3D (7 in 2D) takes no part in the "
                                           "divergence solve, as in SPlisHSPlasH, where "
                                           "the solve is one-sided (off: every particle "
                                           "does)"),
           "background_pressure": option(0.0, "dfsph, two-sided: a uniform pressure added "
                                         "to the start's, in rho0 U^2", lower=">=0")}

RELAXATION = 0.5  # omega above
GRACE_STEPS = 200  # steps not judged for the unconverged share: the start from the
# set-up state (on the column at rest at H/30, 20 of the first 44 steps end at the cap,
# 2 of the next 426)


@njit(cache=True, inline="always")
def error(rho, drho, full, i, rho0, dt, with_rho, mean):
    """e_i = with_rho (rho_i - rho0) + dt drho_i - mean: the predicted density error
    (with_rho = 1) or the density change over the step (with_rho = 0), less the fluid's
    mean of it where the solve is two-sided (:func:`mean_error`; else mean = 0). The
    divergence solve takes e_i = 0 at a particle with too few neighbours (full_i = 0,
    :mod:`sph.terms.dfsph_factor`)."""
    if with_rho == 0.0 and full[i] == 0.0:
        return 0.0
    return with_rho * (rho[i] - rho0) + dt * drho[i] - mean


@njit(cache=True, parallel=True)
def error_terms(rho, drho, full, out, nf, rho0, dt, with_rho):
    for i in prange(nf):
        out[i] = error(rho, drho, full, i, rho0, dt, with_rho, 0.0)


def mean_error(rho, drho, full, nf, rho0, dt, with_rho, scratch, clamp) -> float:
    """0 one-sided; two-sided, the fluid's mean error mean_i e_i, which the solve leaves
    alone. A fluid that fills its domain cannot change its mean density: its volume is
    the domain's, and the mean of the summation density over an arrangement of it is a
    quadrature error that no motion removes. Driven to rho0, that mean would raise a
    uniform stiffness, which moves no particle of a periodic fluid, iteration after
    iteration without bound (the pressure's null space), and the stiffness would then
    push wherever the lattice is out of order. The sum is NumPy's, as in
    :func:`residual`."""
    if clamp:
        return 0.0
    out = scratch[:nf]
    error_terms(rho, drho, full, out, nf, rho0, dt, with_rho)
    return float(np.sum(out)) / max(nf, 1)


@njit(cache=True, parallel=True)
def residual_terms(rho, drho, full, total, out, nf, rho0, dt, with_rho, clamp, mean):
    """out_i = |e_i| / rho0 (:func:`error`) where the constraint is active (e_i > 0, or a
    total stiffness > 0 to give back; everywhere unclamped), else 0."""
    for i in prange(nf):
        e = error(rho, drho, full, i, rho0, dt, with_rho, mean)
        active = e > 0.0 or total[i] > 0.0 or not clamp
        out[i] = abs(e) / rho0 if active else 0.0


def residual(rho, drho, full, total, nf, rho0, dt, with_rho, scratch=None, clamp=True,
             mean=0.0) -> float:
    """The mean of :func:`residual_terms` over the fluid. The sum is NumPy's over the
    array, in the same order on any number of threads, so that the iteration count, and
    with it the run, does not depend on the thread count."""
    out = np.empty(nf) if scratch is None else scratch[:nf]
    residual_terms(rho, drho, full, total, out, nf, rho0, dt, with_rho, clamp, mean)
    return float(np.sum(out)) / max(nf, 1)


@njit(cache=True, parallel=True)
def increment(rho, drho, full, alpha, kappa, total, nf, rho0, dt, with_rho, omega, clamp,
              mean=0.0):
    """kappa_i = the projected increment max(total_i + omega e_i alpha_i / dt^2, 0) - total_i
    (not projected unclamped), added into total_i."""
    inv = omega / (dt * dt)
    for i in prange(nf):
        e = error(rho, drho, full, i, rho0, dt, with_rho, mean)
        new = total[i] + inv * e * alpha[i]
        if clamp:
            new = max(new, 0.0)
        kappa[i] = new - total[i]
        total[i] = new


@njit(cache=True, parallel=True)
def warm_start(rho, drho, full, kappa, total, nf, rho0, dt, with_rho, clamp):
    """kappa_i = total_i where particle i is predicted to compress (e_i > 0), else 0 (and
    its total with it): a particle that moves apart, or is alone, keeps no stiffness
    from the last step that the bulk's mean error would never call back. Unclamped,
    every particle keeps its total."""
    for i in prange(nf):
        e = error(rho, drho, full, i, rho0, dt, with_rho, 0.0)
        if e <= 0.0 and clamp:
            total[i] = 0.0
        kappa[i] = total[i]


@njit(cache=True, parallel=True)
def pressure_of(p, rho, total, nf):
    for i in prange(nf):
        p[i] = total[i] * rho[i]


@INTEGRATORS.add("dfsph")
class DivergenceFree:
    solves_pressure = True  # it iterates the solver passes its scheme builds
    even_steps = True  # its stiffness scales as 1 / dt^2: no sliver of a last step

    def __init__(self, cfg):
        self.cfg = cfg
        self.cap = int(cfg.max_iterations)
        self.clamp = bool(cfg.value("solver_clamp"))
        self.unconverged = 0
        self.scratch = np.empty(0)

    def _apply(self, sim, dt):
        """The acceleration of the increments in ``kappa``, kicked into v."""
        sim.solve("pressure")
        kick(sim.state.v, sim.state.dvp, sim.nf, dt)

    def _solve(self, sim, dt, total, tol, with_rho) -> tuple[int, bool]:
        """Warm start, then Jacobi steps until the error is below ``tol``: (iterations,
        converged)."""
        s, nf, rho0 = sim.state, sim.nf, self.cfg.rho0
        if self.scratch.shape[0] < nf:
            self.scratch = np.empty(nf)
        sim.solve("drho")
        warm_start(s.rho, s.drho, s.dfsph_full, s.kappa, total, nf, rho0, dt, with_rho, self.clamp)
        moved = bool(np.any(total[:nf] != 0.0))
        if moved:
            self._apply(sim, dt)
        it = 0
        while True:
            if moved:
                sim.solve("drho")  # the rate of the velocities the last kick left
            mean = mean_error(s.rho, s.drho, s.dfsph_full, nf, rho0, dt, with_rho, self.scratch,
                              self.clamp)
            if residual(s.rho, s.drho, s.dfsph_full, total, nf, rho0, dt, with_rho, self.scratch,
                        self.clamp, mean) <= tol:
                return it, True
            if it == self.cap:
                return it, False
            increment(s.rho, s.drho, s.dfsph_full, s.alpha, s.kappa, total, nf, rho0, dt, with_rho,
                      RELAXATION, self.clamp, mean)
            self._apply(sim, dt)
            moved = True
            it += 1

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
        """Count the steps after the first ``GRACE_STEPS`` that end above tolerance, and
        end the run once their share exceeds ``unconverged_fraction``, judged from the
        step 2 GRACE_STEPS on: the start from the set-up state is not judged."""
        steps = sim.step_count + 1
        if steps <= GRACE_STEPS:
            return
        self.unconverged += 0 if converged else 1
        judged = steps - GRACE_STEPS
        share = self.unconverged / judged
        if judged >= GRACE_STEPS and share > self.cfg.unconverged_fraction:
            sim.failure = (f"the pressure solvers ended at their cap of {self.cap} "
                           f"iterations above tolerance in {self.unconverged} of the "
                           f"{judged} steps after the first {GRACE_STEPS} ({share:.0%}, "
                           f"allowed {self.cfg.unconverged_fraction:.0%})")
