"""``python -m validation sweep CASE --solver NAME [--scheme S] --dx DX ...`` (``--cells N
...`` for interFoam, ``--level L ...`` for Gerris: each solver's own size):
one case at several resolutions, the step ``make validate`` makes for every case,
exposed on its own. Runs go to the same folders as the suite's and are reused the same
way; the table gives each run's primary error, cost and the fitted order of convergence.
"""

from __future__ import annotations

import os

from validation.case import get_case
from validation.params import InputError, build_params
from validation.report.analysis import across, error, noise_floor, observed_order
from validation.solvers.registry import solver as solver_named


def sweep_sizes(solver, texts: list) -> list:
    """The sizes of a sweep from the command line, each checked by the solver (finest
    last: spacings fall, meshes and levels grow)."""
    if not texts:
        raise InputError(f"sweep --solver {solver.name}: give --{solver.size} "
                         f"{solver.size.upper()} [...]")
    sizes = sorted({solver.parse_size(t) for t in texts})
    return sizes[::-1] if solver.family == "particles" else sizes


def run_sweep(case_name: str, solver_name: str, scheme: str, texts: list, workers: int = 0,
              options: dict | None = None, max_wall=None, max_memory=None,
              dry_run: bool = False, scheduler: str | None = None) -> int:
    """Case ``case_name`` in one solver at the sizes ``texts``, with the table of its
    primary error, cost and fitted order of convergence; 1 when a run did not end ok."""
    from validation.suite import preflight, run_all

    case = get_case(case_name)
    solver = solver_named(solver_name)
    scheme = solver.check_scheme(case, scheme)
    sizes = sweep_sizes(solver, texts)
    if solver.family == "particles":
        for value in sizes:
            build_params(case.Params, {"dx": value})  # a bad dx is a one-line error here
    jobs = [solver.job(case.NAME, scheme, size, options) for size in sizes]
    jobs, estimates, skipped = preflight(jobs, max_wall, max_memory, dry_run)
    if dry_run:
        return 0
    results = run_all(jobs, workers or os.cpu_count() or 1, estimates, scheduler) + skipped
    print(f"\n{case.NAME} {solver.method({'scheme': scheme, 'solver': solver.name})}: "
          f"{case.PRIMARY} by resolution ({case.SCALE} / spacing)")
    print(f"  {'across':>8} {'status':>10} {case.PRIMARY:>20} {'wall s':>9} {'steps':>7}")
    for r in results:
        print(f"  {across(r):8.3g} {r['status']:>10} {error(r):20.5g} "
              f"{r.get('wall_s') or 0.0:9.2f} {r.get('steps') or 0:7d}")
    conv = observed_order(sorted(results, key=across), noise_floor(case)[0])
    verdict = (f"order not shown: {conv['reason']}" if conv["reason"] else
               f"observed order {conv['order']:.2f} ± {conv['stderr']:.2f}"
               + ("" if conv["converges"] else ", too low to call convergence"))
    print(f"  {verdict}")
    return 0 if all(r["status"] == "ok" for r in results) else 1
