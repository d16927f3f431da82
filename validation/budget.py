"""The main job's budget: ``make validate`` finishes in about 50 minutes on a 2-core
machine. It runs this suite's SPH in full (every scheme, variant and resolution: the
verdicts are judged on them) down to ``FINEST_SPH`` of each case's gated spacing, each
grid solver's runs whose estimate is within ``RUN_BUDGET_S``, the runs of either kind
that are already finished here, and the peer SPH codes at the gate resolution only. The
quick job (``--quick``, the CI's, which ``make test`` runs beside the tests) holds its grid
runs to ``QUICK_RUN_BUDGET_S``. A grid run over the budget is read from its solver's
committed summary (``validation/reference/<solver>``, named with the tool's version on
every page), as when the tool is missing. An SPH level finer than ``FINEST_SPH`` (the
three-dimensional tank's dx = 0.025 m) has no stand-in: it is judged where it has run,
``make validate FULL=1 CASES=<case>``, and the main job reuses that run while the code
and the case are unchanged. ``make validate FULL=1`` (``validate --full``) runs
everything.
"""

from __future__ import annotations

from validation.case import get_case
from validation.params import as_dict, build_params
from validation.reuse import cached, code_digest
from validation.solvers.registry import solver

RUN_BUDGET_S = 60.0  # the longest estimated grid run the main job makes
# the main job's finest SPH spacing as a fraction of a case's gated one: the gate level
# and one halving beyond it, where every gate is shown to hold at a finer resolution
# too; a run at a quarter of the gated spacing costs 2^(d+1) times one at a half (8 times
# the particles and twice the steps in 3D: the 3D tank's dx = 0.025 m, 43,000 fluid and
# 125,000 particles in all, over half an hour with wcsph on one core)
FINEST_SPH = 0.5
# the quick job's: its grid runs check that each tool still runs each case and that its
# reading code reads it, which a case's cheap meshes show as well as its dear ones; over
# 10 s (the drop's and the impact's finer quick meshes, the three-dimensional tank's at 25
# to 40 s on one core) they are read from the committed summary, which holds the quick
# job's meshes too
QUICK_RUN_BUDGET_S = 10.0


def main_job(jobs: list, quick: bool = False) -> tuple:
    """(the jobs the main job (or the quick job) runs, the committed results that stand
    in for the grid runs it does not, one note per solver on what it left out, the
    (case, method, resolution across) of each SPH run it left out)."""
    budget = QUICK_RUN_BUDGET_S if quick else RUN_BUDGET_S
    keep, stand_ins, left, dear = [], [], {}, []
    for job in jobs:
        s = solver(job.solver)
        if s.own:
            (dear if not quick and _beyond_main_job(s, job) else keep).append(job)
        elif s.family == "grid":
            committed = _over_budget(s, job, budget)
            if committed is None:
                keep.append(job)
            else:
                stand_ins.append(committed)
                left.setdefault(s, []).append(committed[s.version_key()])
        elif job.gated:
            keep.append(job)
        else:
            left.setdefault(s, [])
    notes = [_note(s, versions, budget) for s, versions in left.items()]
    return keep, stand_ins, notes + _sph_notes(dear), [_identity(j) for j in dear]


def _beyond_main_job(s, job) -> bool:
    """Whether SPH ``job`` is finer than ``FINEST_SPH`` of its case's gated spacing with
    no finished run of it here."""
    from validation.solvers.sph import key_of

    case = get_case(job.case)
    if job.size >= FINEST_SPH * s.sizes(case, False)[1] * (1 - 1e-9):
        return False
    params = build_params(case.Params, job.overrides)
    return cached(job.out, key_of(job, params, code_digest(job.case))) is None


def _identity(job) -> tuple:
    """(case, method, resolution across) of SPH ``job``, as its result would have them."""
    from sph.schemes import variant_of

    case = get_case(job.case)
    run = {"case": job.case, "solver": job.solver, "scheme": job.scheme,
           "variant": variant_of(job.scheme, job.scheme_overrides),
           "params": as_dict(build_params(case.Params, job.overrides))}
    s = solver(job.solver)
    return job.case, s.method(run), s.across(run)


def _sph_notes(dear: list) -> list:
    """One note per case on the SPH runs the main job left out."""
    by_case: dict = {}
    for job in dear:
        by_case.setdefault(job.case, []).append(job)
    return [f"{len(runs)} runs of this suite's SPH on {name} at dx "
            f"{', '.join(sorted({f'{j.size:g}' for j in runs}))}, finer than "
            f"{FINEST_SPH:g} of its gated spacing, are not run by the main job; "
            f"make validate FULL=1 CASES={name} runs them, and the main job then "
            "reuses them while the code is unchanged" for name, runs in by_case.items()]


def _over_budget(s, job, budget: float):
    """The committed result that stands in for grid ``job`` when its estimate is over
    ``budget`` and no finished run of it is here; None when the job runs. It is gated
    as the job is (a quick job gates its finest quick mesh)."""
    case = get_case(job.case)
    params = build_params(case.Params, job.overrides)
    if s.estimate(case, params, job)["wall_s"] <= budget or \
            s.reused(case, params, job.size, job.out) is not None:
        return None
    return next((dict(r, reason=r.get("reason", ""), gated=job.gated)
                 for r in s.committed_runs()
                 if r["case"] == job.case and r[s.result_size] == job.size), None)


def _note(s, versions: list, budget: float = RUN_BUDGET_S) -> str:
    """What the main job left out of solver ``s``: the tool's ``versions`` of the
    committed runs that stand in for its runs, none for a peer's finer levels."""
    if not versions:
        return (f"the {s.label} runs are at the gate resolution only (make validate FULL=1 "
                "runs every resolution)")
    return (f"{len(versions)} {s.label} runs estimated over the job's budget of "
            f"{budget:g} s each are read from its committed summary in "
            f"validation/reference/{s.name} ({s.label} {', '.join(sorted(set(versions)))}), "
            "not run here (make validate FULL=1 runs them)")
