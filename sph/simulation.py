"""The public driver: ``Simulation(particles, scheme, domain).run(t_end, ...)``.

The step loop is plain Python around compiled stages: choose dt from the limits, advance
with the scheme's integrator, check the run's health, call the probes, write snapshots.
Nothing in it depends on which scheme it runs.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from sph.domain import Domain
from sph.neighbours import CellList
from sph.particles import Particles
from sph.state import make_state
from sph.updates import fluid_stats

LOG_COLUMNS = ("step", "t", "dt", "limiter", "kinetic_energy", "max_density_deviation")


@dataclass
class Health:
    """Bounds that end a run with status ``diverged``. Compression is bounded, not the
    density deficit, which summation density shows at every free surface by design.
    Particles leaving the domain are checked every ``every`` steps."""

    max_compression: float = 0.5
    escape_margin: float = 0.0  # 0 means one kernel support
    every: int = 10
    max_steps: int = 0  # a step budget; 0 means none (status "over_budget" when hit)


@dataclass
class RunResult:
    status: str
    reason: str
    steps: int
    t: float
    wall_s: float
    log: list = field(repr=False, default_factory=list)
    limiter_counts: dict = field(default_factory=dict)
    dt_over_limits: dict = field(default_factory=dict)


class Simulation:
    """A set of particles in a domain, advanced by a scheme."""

    def __init__(self, particles: Particles, scheme, domain: Domain, health: Health | None = None):
        if particles.dim != domain.dim or scheme.cfg.dim != domain.dim:
            raise ValueError(
                f"dimension mismatch: particles {particles.dim}D, domain {domain.dim}D, "
                f"scheme {scheme.cfg.dim}D"
            )
        self.particles = particles
        self.scheme = scheme
        self.domain = domain
        self.health = health or Health()
        self.stop_reason = ""  # set (by a signal handler) to end the run as interrupted
        self.nf = particles.n_fluid
        self.state = make_state(particles, scheme.fields)
        pad = float(np.max(np.abs(particles.x - np.clip(particles.x, domain.lo, domain.hi))))
        self.cells = CellList.for_domain(domain, scheme.cutoff, pad + scheme.cutoff)
        self._stages = scheme.stages(domain.dim)
        self._constraints = scheme.constraints
        self.t = 0.0
        self.dt = 0.0
        self.step_count = 0
        self.timings: dict[str, float] = {}  # wall seconds by phase, see :meth:`phase_times`
        for init in scheme.inits:
            init(self)

    def stage_of(self, phase: str):
        """The compiled pass of ``phase``."""
        return self._stages[phase][0]

    def evaluate(self, dt: float = 0.0) -> None:
        """Neighbours, then every stage of the scheme, at the current state. ``dt`` is the
        step being taken, for stages that advance a field (continuity density)."""
        self.dt = dt
        clock, tm = time.perf_counter, self.timings
        t0 = clock()
        self.cells.build(self.state.x)
        t1 = clock()
        tm["neighbours"] = tm.get("neighbours", 0.0) + t1 - t0
        for phase, stages in self._stages.items():
            for stage in stages:
                stage(self)
            t0, t1 = t1, clock()
            tm[phase] = tm.get(phase, 0.0) + t1 - t0

    def constrain(self) -> None:
        t0 = time.perf_counter()
        for c in self._constraints:
            c(self)
        self._add_time("constraints", t0)

    def _add_time(self, phase: str, t0: float) -> None:
        self.timings[phase] = self.timings.get(phase, 0.0) + time.perf_counter() - t0

    def phase_times(self) -> dict[str, float]:
        """Wall seconds spent so far in each phase: ``neighbours`` (cell-list builds), the
        scheme's phases (``density``, ``eos``, ``walls``, ``forces``, ...), ``constraints``
        (reflecting walls), ``integration`` (the integrator's own kicks and drifts),
        ``checks`` (health reductions), ``probes`` and ``output`` (snapshots)."""
        tm = dict(self.timings)
        inside = sum(v for k, v in tm.items() if k not in ("step", "checks", "probes", "output"))
        step = tm.pop("step", 0.0)
        if step:
            tm["integration"] = max(step - inside, 0.0)
        return tm

    def choose_dt(self, vmax: float, amax: float) -> tuple[float, str, dict]:
        limits = {name: fn(vmax, amax) for name, fn in self.scheme.dt_limits}
        fixed = self.scheme.cfg.dt
        if fixed > 0:
            return fixed, "fixed", limits
        name = min(limits, key=limits.get)
        return limits[name], name, limits

    def _escaped(self) -> bool:
        margin = self.health.escape_margin or self.scheme.cutoff
        return not bool(np.all(self.domain.contains(self.state.x[: self.nf], margin)))

    def run(self, t_end: float, callbacks=(), writer=None, output_times=(), progress=None):
        """Advance to ``t_end``. ``callbacks`` are called as ``cb(sim)`` after every step;
        ``writer.write(sim)`` is called at each of ``output_times`` (and at the end, or at a
        failure). Returns a :class:`RunResult`."""
        if not t_end > 0:
            raise ValueError(f"t_end must be > 0, got {t_end!r}")
        start = time.perf_counter()
        s, rho0 = self.state, self.scheme.cfg.rho0
        pending = sorted(t for t in output_times if t <= t_end + 1e-12)
        log, counts, worst = [], {}, {}
        self.evaluate()
        self.timings = {}
        status, reason = "ok", ""
        if writer is not None and pending and pending[0] <= 0.0:
            writer.write(self)
            pending.pop(0)
        for cb in callbacks:
            cb(self)
        while self.t < t_end * (1 - 1e-12):
            t0 = time.perf_counter()
            vmax, amax, ke, dev, comp, finite = fluid_stats(s.v, s.acc, s.m, s.rho, self.nf, rho0)
            self._add_time("checks", t0)
            if not finite:
                status, reason = "diverged", "non-finite velocity, acceleration or density"
                break
            if comp > self.health.max_compression:
                status, reason = "diverged", (
                    f"compression (rho - rho0) / rho0 = {comp:.3g} exceeds "
                    f"{self.health.max_compression:g}"
                )
                break
            if self.step_count % self.health.every == 0 and self._escaped():
                status, reason = "diverged", "fluid particles left the domain"
                break
            if self.stop_reason:
                status, reason = "interrupted", self.stop_reason
                break
            if self.health.max_steps and self.step_count >= self.health.max_steps:
                status, reason = "over_budget", f"step budget {self.health.max_steps} spent"
                break
            dt, limiter, limits = self.choose_dt(vmax, amax)
            dt = min(dt, t_end - self.t)
            for name, lim in limits.items():
                if lim > 0 and math.isfinite(lim):
                    worst[name] = max(worst.get(name, 0.0), dt / lim)
            t0 = time.perf_counter()
            self.scheme.integrator.step(self, dt)
            self._add_time("step", t0)
            self.t += dt
            self.step_count += 1
            counts[limiter] = counts.get(limiter, 0) + 1
            log.append((self.step_count, self.t, dt, limiter, ke, dev))
            t0 = time.perf_counter()
            for cb in callbacks:
                cb(self)
            self._add_time("probes", t0)
            t0 = time.perf_counter()
            while writer is not None and pending and self.t >= pending[0] - 1e-12:
                writer.write(self)
                pending.pop(0)
            self._add_time("output", t0)
            if progress is not None:
                progress(self)
        if writer is not None and (status != "ok" or not writer.written_at(self.t)):
            writer.write(self)
        wall = time.perf_counter() - start
        return RunResult(
            status=status,
            reason=reason,
            steps=self.step_count,
            t=self.t,
            wall_s=wall,
            log=log,
            limiter_counts=counts,
            dt_over_limits=worst,
        )
