"""``python -m validation sweep CASE --solver NAME [--scheme S] --dx DX ...`` (``--cells N
...`` for interFoam, ``--level L ...`` for Gerris: each solver's own size):
one case at several resolutions, the step ``make validate`` makes for every case,
exposed on its own. Runs go to the same folders as the suite's and are reused the same
way; the table gives each run's primary error, cost and the fitted order of convergence.
"""

from __future__ import annotations

import os
from dataclasses import replace
from pathlib import Path

from validation.case import get_case
from validation.params import InputError, build_params
from validation.report.analysis import across, error, noise_floor, observed_order
from validation.result import params_suffix
from validation.solvers.registry import solver as solver_named


def sweep_sizes(solver, texts: list) -> list:
    """The sizes of a sweep from the command line, each checked by the solver (finest
    last: spacings fall, meshes and levels grow)."""
    if not texts:
        raise InputError(f"sweep --solver {solver.name}: give --{solver.size} "
                         f"{solver.size.upper()} [...]")
    parsed = [solver.parse_size(t) for t in texts]
    sizes = sorted(set(parsed))
    if len(sizes) < len(parsed):
        twice = sorted({t for t, v in zip(texts, parsed, strict=True) if parsed.count(v) > 1})
        raise InputError(f"--{solver.size}: each size once; {', '.join(twice)} given more "
                         "than once")
    return sizes[::-1] if solver.family == "particles" else sizes


def sweep_jobs(case, solver, scheme: str, sizes: list, options: dict | None,
               overrides: dict | None = None, out: str | None = None,
               threads: int = 1) -> list:
    """The sweep's runs: ``overrides`` (``--set``, ``--t-end``) over the case's parameters,
    each checked here and named in the run's folder (:func:`validation.result.params_suffix`),
    under ``out`` when given, each run on ``threads`` threads."""
    jobs = []
    for size in sizes:
        job = solver.job(case.NAME, scheme, size, options, threads=threads)
        given = {**job.overrides, **(overrides or {})}
        folder = job.out + params_suffix(case, build_params(case.Params, given))
        if out:
            folder = str(Path(out) / Path(folder).name)
        jobs.append(replace(job, overrides=given, out=folder))
    return jobs


def run_sweep(case_name: str, solver_name: str, scheme: str, texts: list, workers: int = 0,
              options: dict | None = None, max_wall=None, max_memory=None,
              dry_run: bool = False, scheduler: str | None = None,
              overrides: dict | None = None, out: str | None = None, threads: int = 1) -> int:
    """Case ``case_name`` in one solver at the sizes ``texts``, with the table of its
    primary error, cost and fitted order of convergence; 1 when a run did not end ok.
    ``workers`` runs at a time (default: one per ``threads`` cores)."""
    from validation.suite import preflight, run_all

    case = get_case(case_name)
    solver = solver_named(solver_name)
    scheme = solver.check_scheme(case, scheme)
    jobs = sweep_jobs(case, solver, scheme, sweep_sizes(solver, texts), options, overrides,
                      out, threads)
    jobs, estimates, skipped = preflight(jobs, max_wall, max_memory, dry_run)
    if dry_run:
        return 0
    workers = workers or max(1, (os.cpu_count() or 1) // threads)
    results = run_all(jobs, workers, estimates, scheduler, cores=threads) + skipped
    return _table(case, solver, scheme, results, skipped)


def _table(case, solver, scheme: str, results: list, skipped: list) -> int:
    """The sweep's table and what its levels show; 1 when a run did not end ok."""
    print(f"\n{case.NAME} {solver.method({'scheme': scheme, 'solver': solver.name})}: "
          f"{case.PRIMARY} by resolution ({case.SCALE} / spacing)")
    print(f"  {'across':>8} {'status':>10} {case.PRIMARY:>20} {'wall s':>9} {'steps':>7}")
    for r in results:
        print(f"  {across(r):8.3g} {r['status']:>10} {error(r):20.5g} "
              f"{r.get('wall_s') or 0.0:9.2f} {r.get('steps') or 0:7d}")
    made = [r for r in results if not any(r is s for s in skipped)]
    if skipped:
        print(f"  {len(skipped)} of {len(results)} runs refused before they started (over "
              "the memory available, --max-wall or --max-memory)")
    if not made:
        print("  order not shown: no run was made")
        return 1
    if len(made) == 1:
        print("  order not shown: one resolution")
        return 0 if made[0]["status"] == "ok" else 1
    conv = observed_order(sorted(made, key=across), noise_floor(case)[0])
    verdict = (f"order not shown: {conv['reason']}" if conv["reason"] else
               f"observed order {conv['order']:.2f} ± {conv['stderr']:.2f}"
               + ("" if conv["converges"] else ", too low to call convergence"))
    print(f"  {verdict}")
    return 0 if all(r["status"] == "ok" for r in results) else 1
