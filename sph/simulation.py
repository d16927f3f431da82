"""The public driver: ``Simulation(particles, scheme, domain).run(t_end, ...)``.

The step loop is plain Python around compiled stages: choose dt from the limits, advance
with the scheme's integrator, check the run's health, call the probes, write snapshots.
Nothing in it depends on which scheme it runs.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, fields

import numpy as np

from sph.domain import Domain
from sph.neighbours import CellList
from sph.particles import Particles
from sph.state import make_state
from sph.updates import fluid_stats

LOG_COLUMNS = ("step", "t", "dt", "limiter", "kinetic_energy", "max_density_deviation")


TIME_ROUNDOFF = 1e-12


def reached(t: float, target: float) -> bool:
    """Whether simulated time ``t`` has reached ``target``, to a round-off of 1e-12 of
    max(1, |target|): the run loop stops at ``t_end (1 - 1e-12)``, so a probe or output at
    ``t_end`` is always taken, whatever the size of ``t_end``."""
    return t >= target - TIME_ROUNDOFF * max(1.0, abs(target))


def even_step(dt: float, remaining: float) -> float:
    """The step towards ``t_end`` of an integrator that asks for even steps
    (``even_steps``): the time that remains over the whole number of steps of
    at most ``dt`` that cover it, remaining / ceil(remaining / dt) (a count within 1e-9 of
    a whole number is taken as that number, so a step may exceed ``dt`` by that much
    rather than leave a sliver of a step at the end). A run whose limits do
    not change takes equal steps to land on t_end, instead of full steps and a last one
    cut to what is left. A constant-density solver removes each step's density error
    within the step, with a stiffness alpha e / dt^2 and a velocity change of order
    e h / dt, so a sliver of a last step multiplied both at t_end (dfsph's column at H/20,
    a last step of 0.21 dt: its pressure error 8.7 rho0 g H, its largest speed
    0.21 sqrt(g H) against 0.07 in the steps before)."""
    if remaining <= dt:
        return remaining
    return remaining / math.ceil(remaining / dt - 1e-9)


@dataclass
class Health:
    """Bounds that end a run with status ``diverged``. Compression is bounded, not the
    density deficit, which summation density shows at every free surface by design.
    Non-finite values, compression and kinetic energy are checked every step (they come
    from one reduction the step makes anyway); particles leaving the domain or passing
    through a wall are checked every ``every`` steps."""

    max_compression: float = 0.5  # bound on (rho - rho0) / rho0
    max_kinetic_energy: float = 0.0  # bound on sum m v^2 / 2 (J, J/m in 2D); 0 means none
    escape_margin: float = 0.0  # 0 means one kernel support
    wall_tolerance: float = 0.5  # in dx: how far past a wall face a fluid particle may be
    # (any fluid particle past a face is flagged: ``Simulation.past_wall``)
    every: int = 10
    min_step_ratio: float = 1e-4  # bound on dt over the first dt (``_step_collapse``)
    max_steps: int = 0  # a step budget; 0 means none (status "over_budget" when hit)

    @classmethod
    def from_options(cls, options: dict) -> Health:
        """Health from ``{name: text}``; unknown names and bad values raise a one-line
        ValueError naming the field and what is allowed."""
        names = {f.name: f.type for f in fields(cls)}
        values = {}
        for key, text in options.items():
            if key not in names:
                raise ValueError(f"unknown health bound '{key}'; allowed: {', '.join(names)}")
            kind = int if names[key] == "int" else float
            try:
                values[key] = kind(text)
            except ValueError:
                what = "an integer" if kind is int else "a number"
                raise ValueError(f"health bound {key} must be {what} >= 0, got {text!r}") from None
            if not (values[key] >= 0 and math.isfinite(values[key])):
                raise ValueError(f"health bound {key} must be >= 0 and finite, "
                                 f"got {text!r}")
        return cls(**values)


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
    """A set of particles in a domain, advanced by a scheme.

    Every ``reorder_every`` steps of the scheme (and before the first) the particles are
    permuted into cell order, fluid first and walls after, so that neighbours are near in
    memory and a block of consecutive targets reads one block of neighbour data: by tiles
    of ``reorder_tile`` cells a side (a thread's targets then lie in a compact patch, not
    in a band of cell rows across the domain), or by rows of cells with 0; ``ids``
    holds each particle's index in the set-up, and snapshots carry it as ``id``. Sets of
    fewer than ``REORDER_MIN`` particles, whose arrays sit in cache anyway, are reordered
    only when the scheme's passes need it (:attr:`sph.builder.Scheme.cell_ordered`);
    ``make bench`` measures what the order is worth at 1e6 particles.
    """

    REORDER_MIN = 20_000

    def __init__(self, particles: Particles, scheme, domain: Domain, health: Health | None = None):
        if particles.dim != domain.dim or scheme.cfg.dim != domain.dim:
            raise ValueError(
                f"dimension mismatch: particles {particles.dim}D, domain {domain.dim}D, "
                f"scheme {scheme.cfg.dim}D"
            )
        self.particles = particles
        self.scheme = scheme
        # an integrator whose state depends on the step's length asks to land on t_end in
        # even steps (:func:`even_step`); the others take full steps and what is left
        self.even_steps = bool(getattr(scheme.integrator, "even_steps", False))
        self.domain = domain
        self.health = health or Health()
        self.stop_reason = ""  # set (by a signal handler) to end the run as interrupted
        self.finished = ""  # set (by a probe: the flow is steady) to end the run as ok
        self.reorder_every = int(scheme.cfg.reorder_every)
        self.reorder_tile = int(scheme.cfg.reorder_tile)
        self._reorders = scheme.cell_ordered or particles.n >= self.REORDER_MIN
        self.nf = particles.n_fluid
        self.ids = np.arange(particles.n)
        self.state = make_state(particles, scheme.fields)
        pad = float(np.max(np.abs(particles.x - np.clip(particles.x, domain.lo, domain.hi))))
        self.cells = CellList.for_domain(
            domain, scheme.reach, pad + scheme.reach, skin=scheme.reach - scheme.cutoff,
            relative=scheme.cfg.position_precision == "float32")
        self._stages = scheme.stages(domain.dim)
        self._solvers = scheme.solver_stages(domain.dim)
        self.step_info: dict[str, float] = {}  # the integrator's figures of the last step
        self.failure = ""  # set by an integrator whose solver failed too often: diverged
        self._constraints = scheme.constraints
        self.t = 0.0
        self.dt = 0.0
        self.step_count = 0
        self._first_dt = 0.0  # the first step's length, for the health bound on the step
        self.timings: dict[str, float] = {}  # wall seconds by phase, see :meth:`phase_times`
        self._walls = self._walled_faces()
        self.past_wall: dict = {}  # the first and the deepest fluid particle past a face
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
        self.update_neighbours()
        t1 = clock()
        tm["neighbours"] = tm.get("neighbours", 0.0) + t1 - t0
        for phase, stages in self._stages.items():
            for stage in stages:
                stage(self)
            t0, t1 = t1, clock()
            tm[phase] = tm.get(phase, 0.0) + t1 - t0

    def update_neighbours(self) -> None:
        """The neighbour record at the current positions: binned afresh where a particle
        has moved past the skin, else the positions it reads refreshed."""
        x = self.state.x
        if self.cells.stale(x):
            self.build_neighbours()
        else:
            self.cells.refresh(x)

    def build_neighbours(self) -> CellList:
        """Bin the particles into cells afresh (the next fluid pass records neighbours)."""
        return self.cells.build(self.state.x)

    @property
    def builds(self) -> int:
        """Cell-list builds so far."""
        return self.cells.builds

    def solve(self, name: str) -> None:
        """Run the scheme's solver pass ``name`` once at the current state."""
        t0 = time.perf_counter()
        self._solvers[name](self.state, self.cells, self.nf)
        self._add_time(f"solver_{name}", t0)

    def reorder(self) -> None:
        """Permute every per-particle array into cell order, or by tiles of cells with
        ``reorder_tile`` (a stable counting sort, so the same state always gives the same
        order), fluid before walls."""
        order = self.cells.build(self.state.x).order
        if self.reorder_tile:
            order = self.cells.tiled_order(self.reorder_tile)
        self.cells.x_built = None  # the record and the cells are of the order before
        perm = np.concatenate([order[order < self.nf], order[order >= self.nf]])
        n = len(perm)
        for arr in self.state:
            if arr.shape[0] == n:
                arr[:] = arr[perm]
        self.ids = self.ids[perm]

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
        ``checks`` (health reductions), ``reorder`` (cell sorting), ``probes`` and
        ``output`` (snapshots)."""
        tm = dict(self.timings)
        outside = ("step", "checks", "probes", "output", "reorder")
        inside = sum(v for k, v in tm.items() if k not in outside)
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

    def _walled_faces(self) -> list[tuple[int, int, float]]:
        """(axis, side, face) of every non-periodic face with wall particles behind it."""
        x, dom = self.state.x[self.nf:], self.domain
        out = []
        for d in range(dom.dim):
            if dom.periodic[d] or len(x) == 0:
                continue
            if np.any(x[:, d] < dom.lo[d]):
                out.append((d, -1, dom.lo[d]))
            if np.any(x[:, d] > dom.hi[d]):
                out.append((d, 1, dom.hi[d]))
        return out

    def _through_wall(self) -> str:
        """A reason if a fluid particle lies more than ``wall_tolerance`` dx past a face
        that has wall particles behind it, else ''. Any depth past a face is flagged in
        ``past_wall``: the step and time it was first seen, the deepest (in dx) and its
        face; a sound wall model keeps every fluid particle on its side of the face."""
        dx = self.scheme.cfg.dx
        x = self.state.x[: self.nf]
        for d, side, face in self._walls:
            beyond = (face - x[:, d]) if side < 0 else (x[:, d] - face)
            worst = float(beyond.max(initial=-np.inf))
            if worst > 0.0:
                self._flag_past_wall(d, face, worst / dx, int(np.count_nonzero(beyond > 0)))
            if worst > self.health.wall_tolerance * dx:
                return (f"a fluid particle passed through the wall at x{d} = {face:g} "
                        f"({worst:.3g} beyond the face, allowed "
                        f"{self.health.wall_tolerance * dx:.3g})")
        return ""

    def _flag_past_wall(self, axis: int, face: float, depth: float, count: int) -> None:
        flag = self.past_wall
        if not flag:
            flag.update(first_step=self.step_count, first_t=self.t, depth=0.0, particles=0)
        if depth > flag["depth"]:
            flag.update(depth=depth, face=f"x{axis} = {face:g}", at_t=self.t)
        flag["particles"] = max(flag["particles"], count)

    def health_check(self, comp: float, ke: float, finite: bool) -> tuple[str, str]:
        """("", "") while the run may go on, else its (status, reason): non-finite values,
        compression or kinetic energy beyond the bounds, particles that left the domain
        or passed a wall (every ``health.every`` steps), a stop request, the step budget."""
        h = self.health
        if self.failure:
            return "diverged", self.failure
        if not finite:
            return "diverged", "non-finite velocity, acceleration or density"
        if comp > h.max_compression:
            return "diverged", (f"compression (rho - rho0) / rho0 = {comp:.3g} exceeds "
                                f"{h.max_compression:g}")
        if 0 < h.max_kinetic_energy < ke:
            return "diverged", f"kinetic energy {ke:.4g} exceeds {h.max_kinetic_energy:g}"
        if self.step_count % h.every == 0:
            if self._escaped():
                return "diverged", "fluid particles left the domain"
            reason = self._through_wall()
            if reason:
                return "diverged", reason
        if self.stop_reason:
            return "interrupted", self.stop_reason
        if h.max_steps and self.step_count >= h.max_steps:
            return "over_budget", f"step budget {h.max_steps} spent"
        return "", ""

    def _step_collapse(self, dt: float, limiter: str) -> str:
        """Why the run ends when the step falls below ``health.min_step_ratio`` of the
        first step's, a particle run away (no main-job run goes below 1.3e-3); else ''."""
        self._first_dt = self._first_dt or dt
        ratio = self.health.min_step_ratio
        if dt >= ratio * self._first_dt:
            return ""
        return (f"the time step ({limiter} limit) fell to {dt:.3g} s, below {ratio:g} of the "
                f"first step's {self._first_dt:.3g} s: a particle's speed or acceleration "
                "ran away")

    def _advance(self, dt: float, limiter: str, callbacks, writer, pending) -> None:
        """One step of ``dt``, then the probes and the snapshots that fall due."""
        t0 = time.perf_counter()
        self.scheme.integrator.step(self, dt)
        self._add_time("step", t0)
        self.t += dt
        self.step_count += 1
        t0 = time.perf_counter()
        for cb in callbacks:
            cb(self)
        self._add_time("probes", t0)
        t0 = time.perf_counter()
        while writer is not None and pending and reached(self.t, pending[0]):
            writer.write(self)
            pending.pop(0)
        self._add_time("output", t0)

    def run(self, t_end: float, callbacks=(), writer=None, output_times=(), progress=None):
        """Advance to ``t_end``, or until a callback sets ``finished`` (the reason the run
        may end early: ok). ``callbacks`` are called as ``cb(sim)`` after every step;
        ``writer.write(sim)`` is called at each of ``output_times`` (and at the end, or at a
        failure). Returns a :class:`RunResult`."""
        if not t_end > 0:
            raise ValueError(f"t_end must be > 0, got {t_end!r}")
        start = time.perf_counter()
        s, rho0 = self.state, self.scheme.cfg.rho0
        pending = sorted(t for t in output_times if t <= t_end + 1e-12)
        log, counts, worst = [], {}, {}
        self.finished = ""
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
            stop, why = self.health_check(comp, ke, finite)
            if stop:
                status, reason = stop, why
                break
            if (self._reorders and self.reorder_every
                    and self.step_count % self.reorder_every == 0):
                t0 = time.perf_counter()
                self.reorder()
                self._add_time("reorder", t0)
            dt, limiter, limits = self.choose_dt(vmax, amax)
            collapse = self._step_collapse(dt, limiter)
            if collapse:
                status, reason = "diverged", collapse
                break
            dt = (even_step(dt, t_end - self.t) if self.even_steps
                  else min(dt, t_end - self.t))
            for name, lim in limits.items():
                if lim > 0 and math.isfinite(lim):
                    worst[name] = max(worst.get(name, 0.0), dt / lim)
            self._advance(dt, limiter, callbacks, writer, pending)
            counts[limiter] = counts.get(limiter, 0) + 1
            log.append((self.step_count, self.t, dt, limiter, ke, dev)
                       + tuple(self.step_info.get(c, 0) for c in self.scheme.log_columns))
            if progress is not None:
                progress(self)
            if self.finished:
                reason = self.finished
                break
        if writer is not None and (status != "ok" or not writer.written_at(self.t)):
            writer.write(self)
        return RunResult(status=status, reason=reason, steps=self.step_count, t=self.t,
                         wall_s=time.perf_counter() - start, log=log, limiter_counts=counts,
                         dt_over_limits=worst)
