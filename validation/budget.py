"""The main job's budget: ``make validate`` finishes in about 50 minutes on a 2-core
machine. It runs this suite's SPH in full (every scheme, variant and resolution: the
verdicts are judged on them), each grid solver's runs whose estimate is within
``RUN_BUDGET_S`` or that are already finished here, and the peer SPH codes at the gate
resolution only. The quick job (``--quick``, the CI's, which ``make test`` runs beside the
tests) holds its grid runs to ``QUICK_RUN_BUDGET_S``. A grid run over the budget is read
from its solver's committed summary (``validation/reference/<solver>``, named with the
tool's version on every page), as when the tool is missing. ``make validate FULL=1``
(``validate --full``) runs everything.
"""

from __future__ import annotations

from validation.case import get_case
from validation.params import build_params
from validation.solvers.registry import solver

RUN_BUDGET_S = 60.0  # the longest estimated grid run the main job makes
# the quick job's: its grid runs check that each tool still runs each case and that its
# reading code reads it, which a case's cheap meshes show as well as its dear ones; over
# 10 s (the drop's and the impact's finer quick meshes, the three-dimensional tank's at 25
# to 40 s on one core) they are read from the committed summary, which holds the quick
# job's meshes too
QUICK_RUN_BUDGET_S = 10.0


def main_job(jobs: list, quick: bool = False) -> tuple:
    """(the jobs the main job (or the quick job) runs, the committed results that stand
    in for the grid runs it does not, one note per solver on what it left out)."""
    budget = QUICK_RUN_BUDGET_S if quick else RUN_BUDGET_S
    keep, stand_ins, left = [], [], {}
    for job in jobs:
        s = solver(job.solver)
        if s.own:
            keep.append(job)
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
    return keep, stand_ins, [_note(s, versions, budget) for s, versions in left.items()]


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
