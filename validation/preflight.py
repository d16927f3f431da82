"""What a run will cost, said before it starts: particles or cells, steps, peak memory and
wall time, and the refusal of a run that cannot finish.

* Particles: the case is set up at 2 and 3 times the spacing and the count extrapolated
  with the power of dx fitted between them (:func:`_probe`); where the geometry is too
  small for that, at the spacing itself (a piloted run counts its pilot's set-up,
  below). A grid solver estimates its own runs
  (``validation.solvers``): its mesh, and its committed runs' cost per cell-step.
* Steps: t_end over the smallest of the scheme's step limits at the start, with the
  scene's velocity scale U for the flow speed and |g| for the acceleration. A grid run
  steps at its Courant number on U.
* Memory and time: the latest ``make bench`` figures (``reports/bench.json``: bytes and
  seconds per particle-step at the nearest size) when they exist, else the built-in
  defaults below, which are rough figures of a 2-core x86 machine; a particle-step
  costs (h / h_default)^dim times more where h / dx exceeds the scheme's default.
* The set-ups of the estimate take the run's own scheme options, so that the wall
  layers that grow with h are counted.
* Compilation: the generated loops the scheme's passes use that Numba's cache does not
  hold yet (:func:`sph.loops.cache.uncached_lines`), at a cost per line of source.
* An implicit scheme's solve: the mean iterations per step of the latest finished run of
  the same case and scheme, where there is one, each at ``ITERATION_COST`` of a step.
* A run on its own (the run command) that its memory and bounds let start is measured
  instead by a pilot (:func:`pilot`): its own set-up, probes included, for its first
  ``PILOT_STEPS`` steps on this machine. The seconds of a step after the first (which
  loads the compiled loops) replace the bench's rate and the compile estimate (the pilot
  compiles what the run then loads; the run's start, its first evaluation, is then one
  step), and an implicit scheme with no earlier run takes the pilot's iterations. The
  step's cost is scaled by the solve's iterations, (1 + ITERATION_COST k_run) /
  (1 + ITERATION_COST k_pilot). A dry run, and a suite's runs, estimated together before
  any starts, take no pilot (``iterations_from`` says where the iterations came from).

A ``MemoryError`` while the particles are made is a refusal too, with the size asked.
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import resource
from pathlib import Path

from validation.params import InputError, as_dict, build_params

# rough defaults, used when reports/bench.json has no figures: a 2-core x86 machine
BYTES_PER_PARTICLE = 400.0
SECONDS_PER_PARTICLE_STEP = {2: 2.0e-7, 3: 3.0e-7}
BYTES_PER_CELL = 2000.0
START_S = 0.5  # building the run and loading its compiled loops (a warm 138-step column: 0.43 s)
# compiling a generated loop, per line of its source: first runs on 2-core machines of
# this kind with an empty cache took 14 s for wcsph's 438 lines and 2.7 s for dfsph's 195
# on the dam break, 6.5 s for dfsph's 355 on the column (0.02 s a line), and on another
# host about 23 s for wcsph's 437 on the column (0.052 s a line): their geometric mean
COMPILE_S_PER_LINE = 0.032
# an iteration of an implicit scheme's solve in units of an explicit step's cost: fitted to
# the dfsph runs at the gate resolution of a full validate here (the column at 84
# iterations a step, the dam break and the impact at 25, Poiseuille at none)
ITERATION_COST = 0.45
SPIKE = 10.0  # a pilot's step this many times its median is a compilation, not a step
PILOT_STEPS = 10  # a run's pilot: dfsph's column at rest needs 55 iterations on its
# first step and 84 a step over its whole run at H/30; the dam break 20 to 26
BASE_MEMORY = 300 * 2**20  # a process with NumPy, Numba and the compiled passes loaded
PROBE_MEMORY = 2 * 2**30  # at most this much for the coarse set-ups of an estimate
BENCH = Path("reports") / "bench.json"


def available_memory() -> float:
    """Bytes of memory available now (MemAvailable of /proc/meminfo; inf if unknown)."""
    try:
        for line in Path("/proc/meminfo").read_text().splitlines():
            if line.startswith("MemAvailable:"):
                return float(line.split()[1]) * 1024
    except OSError:
        pass
    return math.inf


def _bench_rates(dim: int, n: float) -> tuple[float, float, str]:
    """(seconds per particle-step, bytes per particle, source) for ``n`` particles."""
    try:
        data = json.loads(BENCH.read_text())
        runs = [r for r in data["scaling"]["runs"]
                if r.get("dim", 2) == dim and "error" not in r]
        nearest = min(runs, key=lambda r: abs(math.log(r["particles"] / max(n, 1))))
        per = data["scaling"].get("marginal_bytes_per_particle") or BYTES_PER_PARTICLE
        return float(nearest["s_per_particle_step"]), float(per), str(BENCH)
    except (OSError, KeyError, ValueError, TypeError, json.JSONDecodeError):
        return (SECONDS_PER_PARTICLE_STEP.get(dim, 3e-7), BYTES_PER_PARTICLE,
                "built-in defaults (rough; run make bench for this machine's figures)")


@contextlib.contextmanager
def memory_guard():
    """While the probes are set up, an address-space limit of the process's present size
    plus ``PROBE_MEMORY`` (at most a quarter of the memory available now): an allocation
    beyond it raises ``MemoryError`` at once, where the kernel would otherwise grant it
    and then kill the process as it fills it."""
    previous = None
    try:
        status = Path("/proc/self/status").read_text()
        vm = float(next(li for li in status.splitlines() if li.startswith("VmSize:"))
                   .split()[1]) * 1024
        soft, hard = resource.getrlimit(resource.RLIMIT_AS)
        cap = int(vm + min(available_memory() / 4, PROBE_MEMORY))
        if hard != resource.RLIM_INFINITY:
            cap = min(cap, hard)
        resource.setrlimit(resource.RLIMIT_AS, (cap, hard))
        previous = (soft, hard)
    except (OSError, StopIteration, ValueError, OverflowError):
        pass  # no limit to set here: the probes run unguarded
    try:
        yield
    finally:
        if previous is not None:
            resource.setrlimit(resource.RLIMIT_AS, previous)


def _count(case, params, scheme: str, factor: int, options: dict | None = None):
    """The set-up of ``case`` at ``factor`` times the spacing, or None where the geometry
    is too small for it."""
    try:
        return case.setup(build_params(type(params), {**as_dict(params),
                                                      "dx": factor * params.dx}), scheme,
                          options)
    except InputError:
        return None


def _probe(case, params, scheme: str, options: dict | None = None):
    """(estimated particles, a set-up of the case at a coarser spacing). The case is set up at 2 and
    3 times the spacing, and the count extrapolated as n ~ dx^-p with p fitted between
    them and kept within [1, dim] (a periodic length given in spacings, wall layers and
    the fluid scale differently); with one coarse set-up, n ~ dx^-dim; with none, the
    run's own set-up is counted. Where even the set-up at 2 dx does not fit in memory,
    coarser ones (8, 32, ... dx) give the estimate, with n ~ dx^-dim."""
    try:
        with memory_guard():
            fine = _count(case, params, scheme, 2, options)
            coarse = _count(case, params, scheme, 3, options) if fine is not None else None
            setup = fine or case.setup(params, scheme, options)
    except (MemoryError, ValueError) as exc:  # NumPy: "array is too big" is a ValueError
        if isinstance(exc, InputError):
            raise
        return _coarse_probe(case, params, scheme, options)
    d = setup.domain.dim
    if fine is None:
        return int(setup.particles.n), setup
    p = float(d)
    if coarse is not None and coarse.particles.n > 0:
        p = math.log(fine.particles.n / coarse.particles.n) / math.log(1.5)
        p = min(max(p, 1.0), float(d))
    return int(round(fine.particles.n * 2**p)), setup


def _coarse_probe(case, params, scheme: str, options: dict | None = None):
    for factor in (8, 32, 128, 512, 2048):
        try:
            with memory_guard():
                setup = _count(case, params, scheme, factor, options)
        except (MemoryError, ValueError) as exc:
            if isinstance(exc, InputError):
                raise
            continue
        if setup is not None:
            return int(setup.particles.n * factor**setup.domain.dim), setup
    raise InputError(f"{case.NAME}: its particles do not fit in the "
                     f"{available_memory() / 2**30:.3g} GiB available: a set-up at twice "
                     "the spacing already exceeds it; use a larger dx or a smaller domain")


_SEEN: dict = {}


def _iterations_of(path: Path):
    """The summed mean solver iterations of the finished run in ``path`` (None where it
    did not finish ok or has none), read once per version of the file."""
    stat = path.stat()
    key = (str(path), stat.st_mtime_ns, stat.st_size)
    if key not in _SEEN:
        try:
            result = json.loads(path.read_text())
        except (OSError, ValueError, UnicodeDecodeError):
            result = None
        its = result.get("solver_iterations") if isinstance(result, dict) \
            and result.get("status") == "ok" else None
        means = [v.get("mean") for v in its.values() if isinstance(v, dict)] \
            if isinstance(its, dict) and its else None
        _SEEN[key] = None if means is None else float(sum(
            m for m in means if isinstance(m, int | float) and math.isfinite(m)))
    return _SEEN[key]


def iterations_seen(paths) -> float | None:
    """The mean solver iterations per step (the scheme's own per-step columns summed) of
    the latest finished run among the ``result.json`` files ``paths``; None without one."""
    latest, when = None, -math.inf
    for path in map(Path, paths):
        try:
            mtime, its = path.stat().st_mtime, _iterations_of(path)
        except OSError:
            continue
        if its is not None and mtime > when:
            latest, when = its, mtime
    return latest


def sph_estimate(case, scheme: str, params, options: dict | None = None,
                 history=None, pilot_run: bool = False) -> dict:
    """The estimate of an SPH run (see the module docstring); ``history()``, where the
    scheme iterates a solve, gives the mean solver iterations per step of an earlier run
    of the same case and scheme (None: none); it is not called for the other schemes.
    With ``pilot_run`` (a run on its own, once an estimate without it has let it start)
    the run is measured by :func:`pilot`, whose set-up at the run's own spacing also
    gives the particle count that the coarse set-ups of :func:`_probe` would extrapolate."""
    from sph.schemes import make_scheme

    if pilot_run:
        measured, setup = pilot(case, scheme, params, options)
        n = int(setup.particles.n)
    else:
        measured, (n, setup) = None, _probe(case, params, scheme, options)
    dim, opts = setup.domain.dim, setup.scheme_options
    try:
        built = make_scheme(scheme, dim=dim, dx=params.dx, **{**opts, **(options or {})})
    except ValueError as exc:
        raise InputError(str(exc)) from None
    vmax = built.cfg.U
    amax = math.sqrt(sum(g * g for g in built.cfg.gravity))
    limits = {name: f(vmax, amax) for name, f in built.dt_limits}
    dt = built.cfg.dt or min(limits.values())
    steps = params.t_end / dt if dt > 0 else math.inf
    if not (math.isfinite(steps) and steps < 1e15):
        name = min(limits, key=limits.get)
        raise InputError(f"{case.NAME}: the {name} step limit gives dt = {dt:.3g} s, so "
                         f"t_end = {params.t_end:g} s takes {steps:.3g} steps; check the "
                         "parameters that set it (viscosity, velocity scale, spacing)")
    steps = math.ceil(steps)
    rate, per, source = _bench_rates(dim, n)
    compile_s = COMPILE_S_PER_LINE * uncompiled_lines(built, dim, setup.domain)
    iterations = history() if history and built.solver_passes else None
    origin = {"iterations_from": "history" if iterations is not None else "none"} \
        if built.solver_passes else {}
    step_s = n * rate * _pairs_factor(built, scheme) * _solve(iterations)
    start_s = START_S
    if measured and math.isfinite(measured["pilot_step_s"]):
        if built.solver_passes and iterations is None:
            iterations, origin = measured["pilot_iterations"], {"iterations_from": "pilot"}
        step_s = measured["pilot_step_s"] * _solve(iterations) \
            / _solve(measured["pilot_iterations"])
        start_s, source = step_s, f"a {measured['pilot_steps']}-step pilot of this run"
    return {"particles": n, "steps": steps,
            "memory_bytes": BASE_MEMORY + n * per,
            "wall_s": start_s + compile_s + steps * step_s,
            "compile_s": compile_s, "source": source, **origin, **(measured or {})}


def _solve(iterations) -> float:
    """A step's cost with ``iterations`` of an implicit solve, in explicit steps."""
    return 1.0 + ITERATION_COST * (iterations or 0.0)


def pilot(case, scheme: str, params, options: dict | None = None) -> tuple:
    """The run's own set-up and probes over its first ``PILOT_STEPS`` steps on this
    machine: ({``pilot_iterations`` (the mean solver iterations a step; 0 for an explicit
    scheme or a pilot that stops at once), ``pilot_step_s`` (the mean wall seconds of a
    step after the first; NaN with fewer than two steps), ``pilot_steps``, ``pilot_s``
    (its own seconds, its set-up and compilation included)}, the set-up)."""
    import time

    from validation.build import build_simulation

    t0 = time.perf_counter()
    sim, setup = build_simulation(case, scheme, params, options)
    sim.health.max_steps = PILOT_STEPS
    marks: list[float] = []
    res = sim.run(params.t_end, callbacks=[*setup.probes,
                                           lambda _: marks.append(time.perf_counter())])
    width = len(sim.scheme.log_columns)
    rows = [row[-width:] for row in res.log] if width else []
    mean = sum(map(sum, rows)) / len(rows) if rows else 0.0
    return {"pilot_iterations": float(mean), "pilot_step_s": _step_seconds(marks),
            "pilot_steps": res.steps, "pilot_s": time.perf_counter() - t0}, setup


def _step_seconds(marks: list) -> float:
    """The mean seconds of the steps between the clock ``marks`` (one before the first
    step, one after each), the first step left out and any step over ``SPIKE`` times the
    median too: a loop compiled at its first use (a solver pass, a cell-list rebuild)
    is not a step's cost. NaN with fewer than two steps."""
    import numpy as np

    steps = np.diff(np.asarray(marks[1:], dtype=float))
    if steps.size == 0:
        return math.nan
    kept = steps[steps <= SPIKE * float(np.median(steps))]
    return float(np.mean(kept))


def uncompiled_lines(built, dim: int, domain) -> int:
    """The generated lines of the compiled loops that a run of the scheme ``built`` uses
    and Numba's cache does not hold yet: what a first run compiles before it steps."""
    from sph.loops.cache import uncached_lines
    from sph.loops.compiled import loop_modes

    periodic = tuple(bool(a) for a in domain.periodic) or (False,) * dim
    return sum(uncached_lines(p, dim, mode, periodic if mode == "read" else None)
               for p, mode in loop_modes([p for _, p in built.passes],
                                         [p for _, p in built.solver_passes]))


def _pairs_factor(built, scheme: str) -> float:
    """The cost of a particle-step grows with its neighbours, (h / h_default)^dim: the
    rates are measured at the scheme's default h / dx."""
    from sph.schemes import SCHEMES

    default = SCHEMES.get(scheme).defaults.get("hdx", built.cfg.hdx)
    return max(built.cfg.hdx / default, 1.0) ** built.cfg.dim


def refusal(estimate: dict, max_wall: float | None = None,
            max_memory_gb: float | None = None) -> str:
    """Why a run with ``estimate`` must not start ('' when it may)."""
    mem, free = estimate["memory_bytes"], available_memory()
    if mem > free:
        return (f"needs about {mem / 2**30:.3g} GiB of memory, {free / 2**30:.3g} GiB are "
                "available")
    if max_memory_gb is not None and mem > max_memory_gb * 2**30:
        return f"needs about {mem / 2**30:.3g} GiB, over --max-memory {max_memory_gb:g}"
    if max_wall is not None and estimate["wall_s"] > max_wall:
        return f"would take about {estimate['wall_s']:.3g} s, over --max-wall {max_wall:g}"
    return ""


def describe(estimate: dict) -> str:
    """The one line printed before a run."""
    size = (f"{estimate['particles']:,} particles" if "particles" in estimate
            else f"{estimate['cells']:,} cells")
    steps = f"{estimate['steps']:,} steps, " if estimate["steps"] else ""
    return (f"estimate: {size}, {steps}"
            f"{estimate['memory_bytes'] / 2**20:.4g} MiB, about {estimate['wall_s']:.3g} s "
            f"on this machine ({estimate['source']})")


def measured_over_estimated(result: dict, estimate: dict) -> dict:
    """The ratios that show whether the estimates hold, for ``result.json``."""
    size = result.get("particles") or result.get("cells") or 0
    est_size = estimate.get("particles") or estimate.get("cells") or 0
    peak = _peak_rss()
    return {"size": size / est_size if est_size else math.nan,
            "steps": result.get("steps", 0) / estimate["steps"] if estimate["steps"] else
            math.nan,
            "wall_s": (result.get("wall_s") or 0.0) / estimate["wall_s"],
            "memory": peak / estimate["memory_bytes"] if estimate["memory_bytes"] else
            math.nan}


def _peak_rss() -> float:
    """This process's peak resident memory in bytes (a pool worker's covers its earlier
    runs too, so the ratio is an upper bound there)."""
    kb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return float(kb) * 1024 if os.uname().sysname == "Linux" else float(kb)
