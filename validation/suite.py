"""``python -m validation validate``: the sweeps, the interFoam runs and the stability
maps of :mod:`validation.plan`, run in parallel over the cores, gates checked, every
result collected in ``reports/results.json`` and the HTML report written.

A run whose inputs (parameters, scheme options and code; for interFoam the generated
case files and the OpenFOAM version) have not changed since its finished
``result.json`` is reused. When OpenFOAM is not installed, the committed summary in
``validation/reference/interfoam`` stands in for the interFoam runs, and the report
says so.
"""

from __future__ import annotations

import hashlib
import json
import os
import re
import time
from dataclasses import replace
from pathlib import Path

from sph.loops import cache_dir
from validation.case import get_case
from validation.params import as_dict, build_params
from validation.plan import Job, sweep_jobs, thread_jobs
from validation.stability import stability_jobs

ROOT = Path(__file__).resolve().parents[1]
FINISHED = ("ok", "diverged", "failed", "over_budget")


# what no run's numbers depend on: the report, the benchmark, the grid solvers' summaries,
# where runs execute, the command line, and what is redone on every validate from the
# results (the scoring against a grid reference, the verdicts and their ledgers, the
# regression tier's comparison)
NOT_INPUTS = ("validation/report/", "validation/bench/", "validation/reference/interfoam",
              "validation/reference/gerris", "validation/executor.py",
              "validation/rescore.py", "validation/verdict.py", "validation/ledger.py",
              "validation/ledger_update.py",
              "validation/regression.py", "validation/cli.py")


CASE_NOT_INPUTS = ("plots.py",)  # files of a case folder that no run reads


def _hash_files(h, paths) -> None:
    for path in sorted(paths):
        rel = path.relative_to(ROOT).as_posix()
        if path.suffix in (".py", ".csv", ".j2") and not rel.startswith(NOT_INPUTS) \
                and not (rel.startswith("cases/") and path.name in CASE_NOT_INPUTS):
            h.update(rel.encode())
            h.update(path.read_bytes())


def case_folders(case: str) -> list:
    """The case folder of ``case`` and those of the cases its files import, recursively
    (a case may take its tank or its column from another)."""
    found, todo = [], [case]
    while todo:
        name = todo.pop()
        if name in found or not (ROOT / "cases" / name).is_dir():
            continue
        found.append(name)
        for path in (ROOT / "cases" / name).rglob("*.py"):
            todo += re.findall(r"\bcases\.(\w+)", path.read_text())
    return sorted(found)


def code_digest(case: str | None = None) -> str:
    """Hash of the sources a result depends on: the SPH core and the harness, with the
    folder of ``case`` and of the cases it imports (less their plots), or with every
    case folder when ``case`` is None (the suite's digest, for the report). So adding a
    case, or editing another case or a case's plots, redoes no run of ``case``."""
    h = hashlib.sha1()
    for folder in ("sph", "validation"):
        _hash_files(h, (ROOT / folder).rglob("*"))
    names = [p.name for p in (ROOT / "cases").iterdir() if p.is_dir()] if case is None \
        else case_folders(case)
    top = list((ROOT / "cases").glob("*.py"))
    _hash_files(h, top + [p for n in sorted(names) for p in (ROOT / "cases" / n).rglob("*")])
    return h.hexdigest()[:16]


def sph_key(job: Job, params, digest: str) -> str:
    blob = json.dumps([job.case, job.scheme, as_dict(params), job.scheme_overrides,
                       job.max_steps, digest] + ([job.threads] if job.threads != 1 else []),
                      sort_keys=True)
    return hashlib.sha1(blob.encode()).hexdigest()[:16]


def cached(out: Path, key: str):
    """The finished result in ``out`` when its input key is ``key``, else None (also for a
    damaged ``result.json``: not an object, not JSON, not text)."""
    path = Path(out) / "result.json"
    try:
        result = json.loads(path.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError):
        return None  # absent, unreadable or damaged: the run is done again
    if not isinstance(result, dict):
        return None
    return result if result.get("status") in FINISHED and result.get("input_key") == key \
        else None


def estimate_job(job: Job) -> dict:
    """The pre-flight estimate of ``job`` (:mod:`validation.preflight`)."""
    from validation.preflight import foam_estimate, gerris_estimate, sph_estimate

    case = get_case(job.case)
    params = build_params(case.Params, job.overrides)
    if job.solver == "gerris":
        return gerris_estimate(case, params, job.level)
    if job.solver == "interfoam":
        return foam_estimate(case, params, job.cells)
    return sph_estimate(case, job.scheme, params, job.scheme_overrides)


def preflight(jobs: list, max_wall=None, max_memory=None, dry_run=False):
    """(jobs to run, their estimates, skipped results) after the estimates and bounds;
    with ``dry_run`` the estimates of every run and their total are printed and no job
    is returned."""
    from validation.preflight import describe, refusal

    estimates = [estimate_job(j) for j in jobs]
    run, kept, skipped = [], [], []
    for job, est in zip(jobs, estimates, strict=True):
        why = refusal(est, max_wall, max_memory)
        if dry_run:
            print(f"{job.label:48s} {describe(est)}{'; refused: ' + why if why else ''}")
        if why:
            skipped.append(dict(_crashed(job, RuntimeError(why)), status="skipped",
                                reason=f"refused before it started: {why}", estimate=est))
        elif not dry_run:
            run.append(job)
            kept.append(est)
    if dry_run:
        total = sum(e["wall_s"] for e in estimates)
        print(f"total: {len(jobs)} runs, about {total:.4g} s of work "
              f"({total / max(1, os.cpu_count() or 1):.4g} s on {os.cpu_count() or 1} "
              f"cores), {len(skipped)} refused")
    return run, kept, skipped


def execute(job: Job, digest: str | None, foam_version: str,
            estimate: dict | None = None) -> dict:
    """Run ``job`` unless an up-to-date result exists; returns its result with
    ``reused`` and ``group`` added. An SPH run's key holds ``digest``, by default (None)
    the code digest of its own case (:func:`code_digest`)."""
    case = get_case(job.case)
    params = build_params(case.Params, job.overrides)
    if job.solver == "gerris":
        return _execute_gerris(job, case, params)
    if job.solver == "interfoam":
        from validation.foam.runner import reused as foam_reused
        from validation.foam.runner import run_interfoam

        result = foam_reused(case, params, job.cells, job.out, foam_version)
        reused = result is not None
        if not reused:
            result = run_interfoam(case, params, job.cells, job.out, estimate=estimate)
    else:
        import numba

        from validation.runner import run_sph

        key = sph_key(job, params, digest or code_digest(job.case))
        result = cached(job.out, key)
        reused = result is not None
        if not reused:
            before = numba.get_num_threads()
            numba.set_num_threads(min(job.threads, numba.config.NUMBA_NUM_THREADS))
            try:
                result = run_sph(case, job.scheme, params, job.out, show_progress=False,
                                 extra={"input_key": key},
                                 scheme_overrides=job.scheme_overrides,
                                 max_steps=job.max_steps, estimate=estimate)
            finally:
                numba.set_num_threads(before)
    return dict(result, reused=reused, group=job.group, out=str(job.out), gated=job.gated)


def _execute_gerris(job: Job, case, params) -> dict:
    """A Gerris job: reused when its rendered file and Gerris's version are unchanged
    (read again when only the reading code changed)."""
    from validation.gerris import runner as G

    result = G.reused(case, params, job.level, job.out)
    reused = result is not None
    if not reused:
        result = G.run_gerris(case, params, job.level, job.out)
    return dict(result, reused=reused, group=job.group, out=str(job.out), gated=job.gated)


def run_job(job: Job, digest: str | None, foam_version: str,
            estimate: dict | None = None) -> dict:
    """One job on a Dask worker: :func:`execute`, its start counted so that a job whose
    worker was lost is retried once and then given up (``validation.executor``)."""
    from validation.executor import ATTEMPTS, MAX_STARTS, counted_start, record_retry

    starts = counted_start(job.out)
    if starts > MAX_STARTS:
        (Path(job.out) / ATTEMPTS).unlink(missing_ok=True)
        return _crashed(job, RuntimeError(f"its worker was lost {starts - 1} times"))
    return record_retry(job.out, execute(job, digest, foam_version, estimate), starts)


def run_all(jobs: list, digest: str | None, foam_version: str, workers: int,
            estimates: list | None = None, scheduler: str | None = None,
            cores: int = 1) -> list:
    """Every job on a Dask cluster (a local one of ``workers`` single-threaded processes
    with ``cores`` cores each, unless ``scheduler`` or ``$SPH_SUITE_SCHEDULER`` names one);
    a progress line per finished run."""
    from distributed import as_completed

    from validation import executor as X

    if not jobs:
        return []
    estimates = estimates or [None] * len(jobs)
    results = [None] * len(jobs)
    address = X.scheduler_address(scheduler)
    if address:  # workers elsewhere: absolute folders, on storage they share
        jobs = [replace(j, out=str(Path(j.out).resolve())) for j in jobs]
    X.clear_attempts(jobs)
    start = time.perf_counter()
    with X.open_client(address, workers, cores) as client:
        if address:
            X.check_shared(client, [Path("runs"), cache_dir()])
        most = X.advertised_cores(client)
        futures, done = {}, 0
        for i, j in enumerate(jobs):
            if most and j.cores > most:
                results[i] = _crashed(j, RuntimeError(
                    f"no worker offers {j.cores} cores (start one with --resources "
                    f"cores={j.cores})"))
                done += 1
                print(_progress(done, len(jobs), start, j, results[i], None), flush=True)
                continue
            futures[client.submit(run_job, j, digest, foam_version, estimates[i], pure=False,
                                  key=f"run-{i}-{X.secrets.token_hex(4)}",
                                  resources={"cores": j.cores} if most else None)] = i
        for fut in as_completed(futures):
            i, done = futures[fut], done + 1
            try:
                results[i] = fut.result()
            except Exception as exc:  # one broken run must not end the suite
                results[i] = _crashed(jobs[i], X.explain(exc))
            print(_progress(done, len(jobs), start, jobs[i], results[i], estimates[i]),
                  flush=True)
    return results


def _progress(done: int, total: int, start: float, job: Job, r: dict, estimate) -> str:
    cost = "reused" if r.get("reused") else f"{r.get('wall_s') or 0.0:.1f} s"
    if estimate and not r.get("reused"):
        cost += f" (estimated {estimate['wall_s']:.1f} s)"
    return (f"[{done:3d}/{total} {time.perf_counter() - start:6.0f} s] "
            f"{job.label:48s} {r['status']:11s} {cost}")


def _crashed(job: Job, exc: Exception) -> dict:
    params = {**as_dict(get_case(job.case).Params()), **job.overrides}
    return {"case": job.case, "solver": job.solver, "scheme": job.scheme, "status": "failed",
            "params": params, "cells_across": job.cells, "steps": 0,
            "scheme_overrides": job.scheme_overrides, "max_steps": job.max_steps,
            "reason": f"{type(exc).__name__}: {exc}", "metrics": {}, "gates": [],
            "group": job.group, "out": job.out, "wall_s": 0.0, "reused": False,
            "gated": job.gated}


def validate(quick: bool = False, report_dir: Path = Path("reports"), workers: int = 0,
             stability: bool = True, cases=None, max_wall=None, max_memory=None,
             dry_run: bool = False, scheduler: str | None = None) -> int:
    """Every run of the plan (only those of ``cases`` when given), the gates judged against
    the known-failure ledgers and the report written; 1 on a new failure, a known failure
    beyond its bound or a ledger entry that now passes (:mod:`validation.verdict`)."""
    from validation.foam.refs import foam_results
    from validation.foam.runner import foam_version, missing_tools

    digest = code_digest()
    from validation.gerris.refs import gerris_results
    from validation.gerris.runner import gerris_version

    have_foam, have_gerris = not missing_tools(), bool(gerris_version())
    jobs = [j for j in sweep_jobs(quick, cases) if (have_foam or j.solver != "interfoam")
            and (have_gerris or j.solver != "gerris")]
    if stability:
        jobs += stability_jobs(quick)
    jobs += thread_jobs()
    jobs = [j for j in jobs if cases is None or j.case in cases]
    jobs, estimates, skipped = preflight(jobs, max_wall, max_memory, dry_run)
    if dry_run:
        return 0
    workers = workers or os.cpu_count() or 1
    print(f"validate: {len(jobs)} runs on {workers} worker(s)"
          f"{' (quick)' if quick else ''}", flush=True)
    version = foam_version() if have_foam else ""

    def subset(keep):
        picked = [k for k, j in enumerate(jobs) if keep(j)]
        return [jobs[k] for k in picked], [estimates[k] for k in picked]

    single, single_est = subset(lambda j: j.threads == 1)
    multi, multi_est = subset(lambda j: j.threads > 1)  # alone: their threads get the cores
    results = run_all(single, None, version, workers, single_est, scheduler)
    if multi:  # one at a time, on a worker with the cores they use
        results += run_all(multi, None, version, 1, multi_est, scheduler,
                           cores=max(j.cores for j in multi))
    results += skipped
    foam_note = ""
    if not have_foam:
        foam_note = ("OpenFOAM is not installed: the interFoam results are the committed "
                     "summary in validation/reference/interfoam, not runs on this machine")
        print(f"note: {foam_note}")
        results += [r for r in foam_results() if cases is None or r["case"] in cases]
    if not have_gerris:
        note = ("Gerris is not installed: the Gerris results are the committed summary in "
                "validation/reference/gerris, not runs on this machine")
        print(f"note: {note}")
        foam_note = f"{foam_note}; {note}" if foam_note else note
        results += [r for r in gerris_results() if cases is None or r["case"] in cases]
    from validation.rescore import against_grid_runs
    from validation.verdict import finish

    return finish(against_grid_runs(results), digest, quick, report_dir, foam_note)
