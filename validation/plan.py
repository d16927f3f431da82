"""The runs of ``make validate``: every case with each SPH scheme (and each variant of a
scheme) at three or more resolutions, in interFoam at three meshes and in Gerris at its
levels where the case has set-ups for them; the stability maps are in
``validation.stability``.

A :class:`Job` is one run, picklable so the suite can hand it to a worker process; its
``out`` folder is where its ``result.json`` lives and is looked up again on a rerun.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from validation.case import case_names, get_case, optional_part
from validation.result import option_suffix, run_folder

SCHEMES = ("wcsph", "muller", "dfsph")
# dx = case default x factor: three doublings' worth of resolution (a factor of 4) in a
# full run; QUICK is the CI size, over a factor of 1.67. A case may set its own SWEEP and
# SWEEP_QUICK (the impact case stops at its default, which already resolves the sensor).
# The gates count at the case default in a full run and at the finest quick level in a
# quick one, and at the finest mesh of interFoam; the other levels feed the convergence
# and cost charts.
SWEEP = (2.0, 1.0, 0.5)
SWEEP_QUICK = (2.5, 2.0, 1.5)
GATED = 1.0
FOAM_QUICK = 0.5  # --quick runs the two coarsest interFoam meshes at half their cells


def levels(name: str, quick: bool) -> tuple:
    """(dx factors of case ``name``, the factor whose gates count)."""
    case = get_case(name)
    if quick:
        factors = getattr(case, "SWEEP_QUICK", SWEEP_QUICK)
        return factors, min(factors)
    return getattr(case, "SWEEP", SWEEP), GATED


@dataclass(frozen=True)
class Job:
    case: str
    solver: str  # "sph" or "interfoam"
    scheme: str
    out: str
    overrides: dict = field(default_factory=dict)  # case parameters
    scheme_overrides: dict = field(default_factory=dict)
    cells: int = 0
    level: int = 0  # Gerris refinement level
    group: str = "sweep"  # "sweep" or "stability:<map>"
    max_steps: int = 0
    gated: bool = False  # its gates count toward the suite's verdict
    threads: int = 1  # Numba threads of the run (the suite's workers use one each)

    @property
    def cores(self) -> int:
        """Cores the run occupies: its Numba threads (an interFoam run of the suite is one
        MPI rank)."""
        return self.threads

    @property
    def label(self) -> str:
        size = {"interfoam": f"{self.cells} cells", "gerris": f"level {self.level}"}.get(
            self.solver, f"dx={self.overrides.get('dx', 0):.4g}")
        extra = " ".join(f"{k}={v:g}" if isinstance(v, float) else f"{k}={v}"
                         for k, v in self.scheme_overrides.items())
        if self.threads != 1:
            extra += f" threads={self.threads}"
        return f"{self.case} {self.scheme} {size} {extra}".strip()


def sph_job(case: str, scheme: str, dx: float, options: dict | None = None, **kw) -> Job:
    """A run of ``case`` with ``scheme`` at spacing ``dx``, with scheme ``options`` over
    the case's own, in its usual folder."""
    options = dict(options or {})
    folder = run_folder(case, "sph", dx, scheme, option_suffix(options))
    return Job(case, "sph", scheme, str(folder), overrides={"dx": dx},
               scheme_overrides=options, **kw)


def variants(name: str, scheme: str) -> dict:
    """{variant: options} of ``scheme`` that apply to case ``name``: those that set no
    option the case sets itself (a case without walls chooses ``walls=none``, so wall
    variants do not apply to it)."""
    from sph.schemes import SCHEMES as REGISTERED

    case = get_case(name)
    own = case.setup(case.Params(), scheme).scheme_options
    return {v: opts for v, opts in REGISTERED.get(scheme).variants.items()
            if not set(opts) & set(own)}


def sweep_jobs(quick: bool, cases=None) -> list:
    """Every case (or those named in ``cases``) with each scheme and each of its variants
    at the sweep's spacings, and with the grid solvers where the case has set-ups."""
    jobs = []
    for name in cases or case_names():
        dx0 = get_case(name).Params().dx
        factors, gated = levels(name, quick)
        for scheme in SCHEMES:
            for options in variants(name, scheme).values():
                jobs += [sph_job(name, scheme, dx0 * f, options, gated=f == gated)
                         for f in factors]
        jobs += foam_jobs(name, quick) + gerris_jobs(name, quick)
    return jobs


def gerris_jobs(name: str, quick: bool) -> list:
    """The Gerris runs of case ``name`` (none when it has no ``gerris.py``); a quick
    suite runs its coarsest level only."""
    part = optional_part(get_case(name), "gerris")
    if part is None:
        return []
    levels = sorted(part.LEVELS)[:1] if quick else part.LEVELS
    return [gerris_job(name, level, gated=level == max(levels)) for level in levels]


def gerris_job(case: str, level: int, **kw) -> Job:
    return Job(case, "gerris", "gerris", str(run_folder(case, "gerris", level)),
               level=int(level), **kw)


def foam_jobs(name: str, quick: bool) -> list:
    """The interFoam runs of case ``name`` (none when it has no ``foam.py``)."""
    foam = optional_part(get_case(name), "foam")
    if foam is None:
        return []
    meshes = foam.CELLS
    if quick:
        meshes = tuple(max(4, round(c * FOAM_QUICK)) for c in sorted(meshes)[:2])
    return [foam_job(name, c, gated=c == max(meshes)) for c in meshes]


def foam_job(case: str, cells: int, **kw) -> Job:
    return Job(case, "interfoam", "interfoam", str(run_folder(case, "interfoam", cells)),
               cells=int(cells), **kw)


THREAD_CASE, THREAD_COUNTS = "dam_break", (1, 2)


def thread_jobs() -> list:
    """The dam break at twice its default dx with each scheme on 1 and on 2 threads, so
    the report can say by how much results differ between thread counts."""
    dx = get_case(THREAD_CASE).Params().dx * 2
    return [Job(THREAD_CASE, "sph", scheme, str(run_folder(THREAD_CASE, "sph", dx, scheme,
                                                           f"-t{n}")),
                overrides={"dx": dx}, group="threads", threads=n)
            for scheme in SCHEMES for n in THREAD_COUNTS]
