"""``python -m validation sweep CASE --solver sph|interfoam|gerris [--scheme S] --dx DX ...``
(``--cells N ...`` for interFoam, ``--level L ...`` for Gerris):
one case at several resolutions, the step ``make validate`` makes for every case,
exposed on its own. Runs go to the same folders as the suite's and are reused the same
way; the table gives each run's primary error, cost and the fitted order of convergence.
"""

from __future__ import annotations

import math
import os

from validation.case import get_case
from validation.params import InputError, build_params
from validation.plan import foam_job, gerris_job, sph_job
from validation.report.analysis import across, error, noise_floor, observed_order


def sweep_jobs(case_name: str, solver: str, scheme: str, sizes: list,
               options: dict | None = None) -> list:
    """Jobs for ``sizes``: spacings (SPH), cells across the length scale (interFoam) or
    refinement levels (Gerris)."""
    if solver == "interfoam":
        return [foam_job(case_name, c) for c in sizes]
    if solver == "gerris":
        return [gerris_job(case_name, level) for level in sizes]
    return [sph_job(case_name, scheme, dx, options) for dx in sizes]


def _integers(solver: str, flag: str, texts: list, low: int, high: int | None) -> list:
    allowed = f"integers >= {low}" if high is None else f"integers from {low} to {high}"
    if not texts:
        raise InputError(f"sweep --solver {solver}: give {flag} N [N ...] ({allowed})")
    bad = [t for t in texts if not t.isdigit() or int(t) < low or (high and int(t) > high)]
    if bad:
        raise InputError(f"{flag} must be {allowed}, got {bad[0]!r}")
    return sorted({int(t) for t in texts})


def _sizes(solver: str, dx: list, cells: list, levels: list) -> list:
    if solver == "interfoam":
        return _integers(solver, "--cells", cells, 4, None)
    if solver == "gerris":
        return _integers(solver, "--level", levels, 3, 12)
    if not dx:
        raise InputError("sweep --solver sph: give --dx DX [DX ...] (positive numbers)")
    out = []
    for text in dx:
        try:
            value = float(text)
        except ValueError:
            value = math.nan
        if not (value > 0 and math.isfinite(value)):
            raise InputError(f"--dx must be positive finite numbers, got {text!r}")
        out.append(value)
    return sorted(set(out), reverse=True)


def run_sweep(case_name: str, solver: str, scheme: str, dx: list, cells: list,
              levels: list | None = None, workers: int = 0, options: dict | None = None,
              max_wall=None, max_memory=None, dry_run: bool = False,
              scheduler: str | None = None) -> int:
    from validation.foam.runner import foam_version, missing_tools
    from validation.suite import preflight, run_all

    case = get_case(case_name)
    if solver not in ("sph", "interfoam", "gerris"):
        raise InputError(f"unknown solver '{solver}'; allowed: sph, interfoam, gerris")
    from sph.schemes import SCHEMES

    if solver == "sph" and scheme not in SCHEMES:
        raise InputError(f"unknown scheme '{scheme}'; allowed: {', '.join(SCHEMES.names())}")
    sizes = _sizes(solver, dx, cells, levels or [])
    if solver == "sph":
        for value in sizes:
            build_params(case.Params, {"dx": value})  # a bad dx is a one-line error here
    jobs = sweep_jobs(case.NAME, solver, scheme, sizes, options)
    version = foam_version() if solver == "interfoam" and not missing_tools() else ""
    jobs, estimates, skipped = preflight(jobs, max_wall, max_memory, dry_run)
    if dry_run:
        return 0
    results = run_all(jobs, None, version, workers or os.cpu_count() or 1,
                      estimates, scheduler) + skipped
    print(f"\n{case.NAME} {solver}{'-' + scheme if solver == 'sph' else ''}: "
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
