"""The runs of ``make validate``: every case with every registered solver that can run
it (``validation.solvers``), each at its sizes (this suite's schemes and their variants
at three or more spacings, interFoam at its meshes, Gerris at its levels, the peer SPH
codes at theirs), and the thread-count runs; the stability maps are in
``validation.stability``. The gates count at each solver's gated size and every finer
one (``validation.verdict``).
"""

from __future__ import annotations

from validation.case import case_names, get_case
from validation.case_sets import set_of, split
from validation.job import Job
from validation.solvers.registry import all_solvers, own


def sph_job(case: str, scheme: str, dx: float, options: dict | None = None, **kw) -> Job:
    """A run of ``case`` with this suite's ``scheme`` at spacing ``dx``, with scheme
    ``options`` over the case's own, in its usual folder."""
    return own().job(case, scheme, dx, options, **kw)


def sweep_jobs(quick: bool, cases=None, solvers=None) -> list:
    """Every case (or those named in ``cases``) in every registered solver (or those in
    ``solvers``) that expresses it, at that solver's sizes."""
    return [j for name in cases or job_cases(quick) for s in solvers or all_solvers()
            for j in s.jobs(name, quick)]


def job_cases(quick: bool) -> tuple:
    """The cases a main job runs: every folder, and each named parameter set in a full
    job (in a quick one, the sets that ask for it)."""
    return tuple(n for n in case_names(sets=True)
                 if split(n)[1] is None or not quick or set_of(get_case(n)).quick)


THREAD_CASE, THREAD_COUNTS = "dam_break", (1, 2)


def thread_jobs() -> list:
    """The dam break at twice its default dx with each of this suite's schemes on 1 and
    on 2 threads, so the report can say by how much results differ between thread
    counts."""
    sph = own()
    dx = get_case(THREAD_CASE).Params().dx * 2
    return [Job(**{**sph.job(THREAD_CASE, scheme, dx).__dict__, "group": "threads",
                   "threads": n, "out": str(sph.folder(THREAD_CASE, scheme, dx, f"-t{n}"))})
            for scheme in sph.scheme_names() for n in THREAD_COUNTS]
