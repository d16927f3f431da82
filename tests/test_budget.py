"""The main job's budget (``validation.budget``): ``make validate`` runs this suite's SPH
in full down to half each case's gated spacing (a finer level only when finished here),
the grid runs estimated within the budget (the others read from the committed summaries,
which the notes name with their version) and the peers at the gate resolution;
``FULL=1`` runs everything."""

from pathlib import Path

import pytest

from validation.budget import FINEST_SPH, QUICK_RUN_BUDGET_S, RUN_BUDGET_S, main_job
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
    keep, stand_ins, notes, outside = main_job(jobs)
    own = [j for j in jobs if solver(j.solver).own]
    assert [j for j in keep if solver(j.solver).own] == own  # the verdicts' runs, all
    assert outside == []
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


def test_the_quick_job_reads_its_dear_grid_runs_from_the_committed_summaries(
        tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    jobs = sweep_jobs(True, ["spheric_dam_break_3d", "poiseuille"])
    keep, stand_ins, notes, outside = main_job(jobs, quick=True)
    assert outside == []  # the quick job's SPH levels are all cheap
    grid = [j for j in jobs if solver(j.solver).family == "grid"]
    dear = [j for j in grid if _estimate(j) > QUICK_RUN_BUDGET_S]
    assert {(j.case, j.solver) for j in dear} == {("spheric_dam_break_3d", "interfoam"),
                                                 ("spheric_dam_break_3d", "gerris")}
    assert all(j in keep for j in grid if j not in dear)  # the cheap meshes run here
    assert len(stand_ins) == len(dear) and all(r["gated"] for r in stand_ins)
    assert sorted(r[solver(r["solver"]).result_size] for r in stand_ins) == \
        sorted(j.size for j in dear)
    assert any(f"budget of {QUICK_RUN_BUDGET_S:g} s" in n for n in notes)


def test_the_main_job_leaves_out_the_finest_sph_level_unless_it_is_finished_here(
        tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    jobs = [j for j in sweep_jobs(False, ["spheric_dam_break_3d"]) if solver(j.solver).own]
    keep, stand_ins, notes, outside = main_job(jobs)
    gated = get_case("spheric_dam_break_3d").Params().dx
    dear = [j for j in jobs if j.size < FINEST_SPH * gated * 0.999]
    assert {round(j.size, 6) for j in dear} == {0.025}  # the finest level only
    assert {j.scheme for j in dear} == {"wcsph", "dfsph", "muller"}
    assert [j for j in jobs if j not in dear] == keep and stand_ins == []
    assert ("spheric_dam_break_3d", "sph-wcsph", pytest.approx(22.0)) in outside
    assert ("spheric_dam_break_3d", "sph-wcsph+shifting", pytest.approx(22.0)) in outside
    [note] = notes
    assert "FULL=1 CASES=spheric_dam_break_3d" in note and "dx 0.025" in note
    # a finished run of it here is reused, so the main job keeps it
    from validation.result import write_json
    from validation.reuse import code_digest
    from validation.solvers.sph import key_of

    job = dear[0]
    case = get_case(job.case)
    key = key_of(job, build_params(case.Params, job.overrides), code_digest(job.case))
    write_json(Path(job.out) / "result.json", {"status": "ok", "input_key": key})
    keep, _, _, outside = main_job(jobs)
    assert job in keep and len(outside) == len(dear) - 1
