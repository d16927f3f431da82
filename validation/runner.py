"""Runs a case with an SPH scheme and writes ``result.json``, ``log.csv`` and snapshots."""

from __future__ import annotations

import contextlib
import dataclasses
import functools
import math
import signal
import threading
import traceback
from pathlib import Path

import numpy as np

from sph import SnapshotWriter
from sph.output import write_log
from sph.schemes import variant_of
from sph.simulation import LOG_COLUMNS, Health
from validation.build import build_simulation
from validation.case import CompanionRun, case_metrics, check_gates
from validation.diagnosis import diagnose
from validation.params import InputError
from validation.probes import dampings, probe_series
from validation.progress import Progress
from validation.result import envelope, with_estimate, write_json

N_SNAPSHOTS = 40


def check_writable(out_dir: Path) -> Path:
    out_dir = Path(out_dir)
    try:
        out_dir.mkdir(parents=True, exist_ok=True)
        probe = out_dir / ".write_test"
        probe.write_text("")
        probe.unlink()
    except OSError as exc:
        raise InputError(f"--out: cannot write to {out_dir} ({exc.strerror or exc})") from None
    for stale in out_dir.glob(".*.tmp*"):  # left by a writer that was killed mid-write
        stale.unlink(missing_ok=True)
    return out_dir


@contextlib.contextmanager
def stop_on_signals(sim):
    """SIGINT and SIGTERM end the run at the next step as ``interrupted`` (its partial
    results are then written as usual); the previous handlers come back afterwards."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def handler(signum, frame):
        sim.stop_reason = f"{signal.Signals(signum).name} received"

    old = {s: signal.signal(s, handler) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield
    finally:
        for s, h in old.items():
            signal.signal(s, h)


def score_run(case, params, sim, setup, status: str, reason: str, out_dir: Path,
              run_companion):
    """(metrics, profiles, status, reason) at the end of a run, the case's companion
    runs made by ``run_companion`` (:func:`validation.case.case_metrics`). A metric that
    cannot be computed makes the run ``failed`` (with the traceback in
    ``metrics_error.txt``); it is never a crash of the command."""
    try:
        metrics = case_metrics(case, params, sim, setup, run_companion)
        profiles = case.profiles(params, sim, setup) if hasattr(case, "profiles") else {}
    except Exception as exc:
        (Path(out_dir) / "metrics_error.txt").write_text(traceback.format_exc())
        return {}, {}, "failed" if status == "ok" else status, reason or f"metrics: {exc!r}"
    return metrics, profiles, status, reason


def run_companion(case, scheme_name: str, scheme_overrides, health, name: str, companion):
    """A companion run of ``case`` (:class:`validation.case.Companion`) with this
    suite's scheme, built as the main run was, with its set-up's velocity damping (a peer
    applies it the same way)."""
    sim, setup = build_simulation(case, scheme_name, companion.params, scheme_overrides,
                                  health)
    damping = dampings(setup.probes)
    res = sim.run(companion.t_end, callbacks=damping + list(companion.probes))
    return CompanionRun(sim, res.status, res.reason, companion.probes)


def unfinished(status: str, t_reached: float, t_end: float) -> float:
    """The fraction of ``t_end`` a run did not reach (``RUN_METRICS``): 0 when it ended
    ``ok``, and never 0 when it did not."""
    if status == "ok":
        return 0.0
    return max(1.0 - t_reached / t_end, 1e-12) if t_end > 0 else 1.0


def solver_stats(log: list, columns: tuple) -> dict:
    """{column: {"mean", "max"}} over the steps of the run log, for each of the scheme's
    own per-step columns (``Scheme.log_columns``, e.g. a solver's iterations)."""
    out = {}
    first = len(LOG_COLUMNS)
    for k, name in enumerate(columns):
        values = np.array([row[first + k] for row in log], dtype=float)
        out[name] = ({"mean": float(values.mean()), "max": float(values.max())}
                     if values.size else {"mean": math.nan, "max": math.nan})
    return out


def run_sph(case, scheme_name: str, params, out_dir: Path, argv=None, show_progress=True,
            extra: dict | None = None, scheme_overrides: dict | None = None,
            max_steps: int = 0, health: Health | None = None, estimate: dict | None = None):
    """Run one case with one SPH scheme; returns the result dictionary (also on disk).
    ``scheme_overrides`` replace the case's scheme options; ``health`` holds the
    divergence bounds (``max_steps`` overrides its step budget)."""
    out_dir = check_writable(out_dir)
    health = health or Health()
    if max_steps:
        health = dataclasses.replace(health, max_steps=max_steps)
    sim, setup = build_simulation(case, scheme_name, params, scheme_overrides, health)
    bar = Progress(params.t_end, f"{case.NAME}/{scheme_name}") if show_progress else None
    with stop_on_signals(sim):
        res = sim.run(params.t_end, callbacks=setup.probes, writer=SnapshotWriter(out_dir),
                      output_times=np.linspace(0.0, params.t_end, N_SNAPSHOTS + 1),
                      progress=bar)
    if bar:
        bar.close()
    write_log(out_dir / "log.csv", res.log, LOG_COLUMNS + sim.scheme.log_columns)
    metrics, profiles, status, reason = score_run(
        case, params, sim, setup, res.status, res.reason, out_dir,
        functools.partial(run_companion, case, scheme_name, scheme_overrides, health))
    metrics["unfinished"] = unfinished(status, res.t, params.t_end)
    variant = variant_of(scheme_name, scheme_overrides)
    result = envelope(
        case, "sph", scheme_name, params, status, reason, metrics,
        check_gates(case.GATES, metrics, scheme_name, variant, status), argv, variant=variant,
        scheme_parts=sim.scheme.describe(), scheme_overrides=dict(scheme_overrides or {}),
        particles=int(sim.state.x.shape[0]), fluid_particles=int(sim.nf), steps=res.steps,
        t_end=params.t_end, t_reached=res.t, wall_s=res.wall_s,
        series=probe_series(setup.probes), profiles=profiles,
        diagnosis=diagnose(sim, res.log), dt_limiter_counts=res.limiter_counts,
        dt_over_limits=res.dt_over_limits,
        solver_iterations=solver_stats(res.log, sim.scheme.log_columns),
        health=dataclasses.asdict(health), phase_s=sim.phase_times(), notes=setup.notes,
        snapshots="snapshots.pvd", **(extra or {}))
    write_json(out_dir / "result.json", with_estimate(result, estimate))
    return result
