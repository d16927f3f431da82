"""The main job's budget (``validation.budget``): ``make validate`` runs this suite's SPH
in full, the grid runs estimated within the budget (the others read from the committed
summaries, which the notes name with their version) and the peers at the gate
resolution; ``FULL=1`` runs everything."""

import pytest

from validation.budget import RUN_BUDGET_S, main_job
from validation.case import get_case
from validation.params import build_params
from validation.plan import sweep_jobs
from validation.solvers.registry import solver

pytestmark = pytest.mark.unit


def _estimate(job) -> float:
    case = get_case(job.case)
    return solver(job.solver).estimate(case, build_params(case.Params, job.overrides),
                                       job)["wall_s"]


def test_the_main_job_reads_the_dear_grid_runs_from_the_committed_summaries(
        tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # no finished run here to reuse
    jobs = sweep_jobs(False, ["droplet_oscillation"])
    keep, stand_ins, notes = main_job(jobs)
    own = [j for j in jobs if solver(j.solver).own]
    assert [j for j in keep if solver(j.solver).own] == own  # the verdicts' runs, all
    grid = [j for j in jobs if solver(j.solver).family == "grid"]
    dear = [j for j in grid if _estimate(j) > RUN_BUDGET_S]
    assert dear, "the drop's finest meshes are over the budget"
    assert all(_estimate(j) <= RUN_BUDGET_S for j in keep if j in grid)
    assert len(stand_ins) == len(dear)
    assert all(r["source"].startswith("committed summary") and r["gated"] is not None
               for r in stand_ins)
    assert {(r["solver"], r["case"]) for r in stand_ins} <= {(j.solver, j.case) for j in dear}
    peers = [j for j in keep if solver(j.solver).family == "particles"
             and not solver(j.solver).own]
    assert peers and all(j.gated for j in peers)
    assert any("interFoam v1912" in n and "FULL=1" in n for n in notes)
