"""``python -m validation validate``: the runs of :mod:`validation.plan` in every
registered solver and the stability maps, run in parallel over the cores, gates checked,
every result collected in ``reports/results.json`` and the HTML report written.

A run whose inputs (parameters, scheme options and code; for a grid solver the generated
case files and the tool's version) have not changed since its finished ``result.json``
is reused (each solver's reuse key). A solver that is not installed here stands in with
its committed summary (``validation/reference/<solver>``) where it has one, and the
report says so.
"""

from __future__ import annotations

import os
import sys
import time
from dataclasses import replace
from pathlib import Path

from sph.loops import cache_dir
from validation.budget import main_job
from validation.case import get_case
from validation.job import Job
from validation.params import as_dict, build_params
from validation.plan import sweep_jobs, thread_jobs
from validation.result import write_json
from validation.reuse import code_digest
from validation.solvers.registry import all_solvers, of
from validation.stability import stability_jobs


def label(job: Job) -> str:
    """A run's line in the progress and the estimates: case, scheme, size, options."""
    extra = " ".join(f"{k}={v:g}" if isinstance(v, float) else f"{k}={v}"
                     for k, v in job.scheme_overrides.items())
    if job.threads != 1:
        extra += f" threads={job.threads}"
    solver = of(job)
    name = solver.method({"solver": job.solver, "scheme": job.scheme})
    return f"{job.case} {name} {solver.size_label(job)} {extra}".strip()


def estimate_job(job: Job) -> dict:
    """The pre-flight estimate of ``job``, by its solver."""
    case = get_case(job.case)
    return of(job).estimate(case, build_params(case.Params, job.overrides), job)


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
            print(f"{label(job):48s} {describe(est)}{'; refused: ' + why if why else ''}")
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


def execute(job: Job, estimate: dict | None = None) -> dict:
    """Run ``job`` by its solver unless an up-to-date result exists; returns its result
    with ``reused``, ``group``, ``out`` and ``gated`` added."""
    case = get_case(job.case)
    params = build_params(case.Params, job.overrides)
    result, reused = of(job).execute(job, case, params, estimate)
    return dict(result, reused=reused, group=job.group, out=str(job.out), gated=job.gated)


def run_job(job: Job, estimate: dict | None = None) -> dict:
    """One job on a Dask worker: :func:`execute`, its start counted so that a job whose
    worker was lost is retried once and then given up (``validation.executor``)."""
    from validation.executor import ATTEMPTS, MAX_STARTS, counted_start, record_retry

    starts = counted_start(job.out)
    if starts > MAX_STARTS:
        (Path(job.out) / ATTEMPTS).unlink(missing_ok=True)
        return _crashed(job, RuntimeError(f"its worker was lost {starts - 1} times"))
    return record_retry(job.out, execute(job, estimate), starts)


def run_all(jobs: list, workers: int, estimates: list | None = None,
            scheduler: str | None = None, cores: int = 1) -> list:
    """Every job on a Dask cluster (a local one of ``workers`` single-threaded processes
    with ``cores`` cores each, unless ``scheduler`` or ``$SPH_SUITE_SCHEDULER`` names one);
    a progress line per finished run."""
    from validation import executor as X
    from validation import interrupt as I

    if not jobs:
        return []
    estimates = estimates or [None] * len(jobs)
    results = [None] * len(jobs)
    address = X.scheduler_address(scheduler)
    if address:  # workers elsewhere: absolute folders, on storage they share
        jobs = [replace(j, out=str(Path(j.out).resolve())) for j in jobs]
    X.clear_attempts(jobs)
    try:
        return _run_on(jobs, workers, estimates, address, cores, results)
    except (KeyboardInterrupt, I.Interrupted) as exc:  # results holds what finished
        why = I.as_interrupted(exc)
        why.left = I.record(jobs, results, _crashed, why)
        raise why from None


def _run_on(jobs, workers, estimates, address, cores, results) -> list:
    """The loop of :func:`run_all` on its client: each result into ``results`` as it
    finishes."""
    from distributed import as_completed

    from validation import executor as X
    from validation import interrupt as I

    start = time.perf_counter()
    with X.open_client(address, workers, cores, on_signal=I.quiet) as client:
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
            futures[client.submit(run_job, j, estimates[i], pure=False,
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
            f"{label(job):48s} {r['status']:11s} {cost}")


def _crashed(job: Job, exc: Exception) -> dict:
    params = {**as_dict(get_case(job.case).Params()), **job.overrides}
    return {"case": job.case, "solver": job.solver, "scheme": job.scheme, "status": "failed",
            "params": params, **of(job).size_fields(job), "steps": 0,
            "scheme_overrides": job.scheme_overrides, "max_steps": job.max_steps,
            "reason": f"{type(exc).__name__}: {exc}", "metrics": {}, "gates": [],
            "group": job.group, "out": job.out, "wall_s": 0.0, "reused": False,
            "gated": job.gated}


def validate(quick: bool = False, report_dir: Path | None = None, workers: int = 0,
             stability: bool = True, cases=None, max_wall=None, max_memory=None,
             dry_run: bool = False, scheduler: str | None = None, full: bool = False,
             threads: int = 1) -> int:
    """Every run of the plan (only those of ``cases`` when given), the gates judged against
    the known-failure ledgers and the report written; 1 on a new failure, a known failure
    beyond its bound or a ledger entry that now passes (:mod:`validation.verdict`). A
    solver that cannot run here stands in with its committed summary, or is left out,
    and the report says which; without ``full``, the main job's budget applies
    (:mod:`validation.budget`). The report goes to ``report_dir``: by default
    ``reports/``, or ``reports/<case>+<case>/`` for a validate of some ``cases``, which so
    leaves the whole suite's report as it is. ``workers`` runs at a time (default: one per
    ``threads`` cores), each on ``threads`` threads."""
    report_dir = Path(report_dir) if report_dir else Path("reports") / (
        "+".join(sorted(cases)) if cases else "")
    here = [s for s in all_solvers() if not s.missing()]
    jobs = sweep_jobs(quick, cases, here)
    if stability:
        jobs += stability_jobs(quick)
    jobs += thread_jobs()
    jobs = [j for j in jobs if cases is None or j.case in cases]
    if threads > 1:
        jobs = [replace(j, threads=threads) if j.threads == 1 else j for j in jobs]
    stand_ins, notes, outside = [], [], []
    if not full:
        jobs, stand_ins, notes, outside = main_job(jobs, quick)
        for note in notes:
            print(f"note: {note}")
    jobs, estimates, skipped = preflight(jobs, max_wall, max_memory, dry_run)
    if dry_run:
        return 0
    workers = workers or max(1, (os.cpu_count() or 1) // threads)
    print(f"validate: {len(jobs)} runs on {workers} worker(s)"
          f"{' (quick)' if quick else ''}", flush=True)

    def subset(keep):
        picked = [k for k, j in enumerate(jobs) if keep(j)]
        return [jobs[k] for k in picked], [estimates[k] for k in picked]

    single, single_est = subset(lambda j: j.threads <= threads)
    multi, multi_est = subset(lambda j: j.threads > threads)  # alone: all the cores
    results = run_all(single, workers, single_est, scheduler, cores=threads)
    if multi:  # one at a time, on a worker with the cores they use
        results += run_all(multi, 1, multi_est, scheduler, cores=max(j.cores for j in multi))
    results += skipped + stand_ins
    for absent in (s for s in all_solvers() if s not in here):
        stand_in = [r for r in absent.committed() if cases is None or r["case"] in cases]
        notes.append(f"{absent.missing()}: " + (
            f"the {absent.label} results are the committed summary in "
            f"validation/reference/{absent.name}, not runs on this machine" if stand_in
            else f"the {absent.label} runs are left out"))
        print(f"note: {notes[-1]}")
        results += stand_in
    from validation.rescore import against_grid_runs

    return finish(against_grid_runs(results), code_digest(), quick, report_dir,
                  "; ".join(notes), outside)


def finish(results: list, digest: str, quick: bool, report_dir: Path, foam_note: str,
           outside: list = ()) -> int:
    """Judge ``results``, write ``results.json`` and the report, print the gates that
    make the suite fail; 1 when any does. ``outside``: the (case, method, resolution)
    of the runs the job's budget left out, whose ledger levels it does not judge."""
    from validation.report import write_report
    from validation.verdict import RED, counted, failure_table, judge, stale, tally

    results, cross, second = judge(results, quick)
    found = tally(results)
    red, unmet = counted(results, RED), stale(results, quick, outside)
    summary = {"code": digest, "quick": quick, "runs": len(results),
               "gates": sum(found.values()), "verdicts": found,
               "gates_failed": sum(v for k, v in found.items() if k != "pass"),
               "gates_red": len(red), "stale_ledger": unmet,
               "interfoam_source": foam_note or "runs",
               "command": " ".join(sys.argv)}
    write_json(Path(report_dir) / "results.json", {"runs": results, "summary": summary,
                                                    "cross_check": cross,
                                                    "peer_check": second})
    index = write_report(results, summary, Path(report_dir), cross, second)
    print(f"wrote {Path(report_dir) / 'results.json'} and {index}")
    print("gates: " + ", ".join(f"{v} {k}" for k, v in sorted(found.items())))
    if red:
        print("\ngates that fail the suite:")
        print(failure_table(red))
    if unmet:
        print("\nledger levels that no counted gate meets (remove them):")
        print("\n".join(f"  {line}" for line in unmet))
    return 1 if red or unmet else 0
