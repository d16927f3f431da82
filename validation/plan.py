"""The runs of ``make validate``: every case with both SPH schemes at three or more
resolutions, in interFoam at three meshes and in Gerris at its levels where the case has
set-ups for them, and the stability-map grids.

A :class:`Job` is one run, picklable so the suite can hand it to a worker process; its
``out`` folder is where its ``result.json`` lives and is looked up again on a rerun.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from validation.case import case_names, get_case, optional_part
from validation.result import option_suffix, run_folder

SCHEMES = ("wcsph", "muller")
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
        extra = " ".join(f"{k}={v:g}" for k, v in self.scheme_overrides.items())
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


def sweep_jobs(quick: bool, cases=None) -> list:
    """Every case (or those named in ``cases``) with each scheme at the sweep's
    spacings, and with interFoam where the case has a set-up for it."""
    jobs = []
    for name in cases or case_names():
        dx0 = get_case(name).Params().dx
        factors, gated = levels(name, quick)
        for scheme in SCHEMES:
            for f in factors:
                jobs.append(sph_job(name, scheme, dx0 * f, gated=f == gated))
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


@dataclass(frozen=True)
class StabilityMap:
    """A grid of short runs of one scheme on a coarse case, over two scheme options."""

    name: str
    case: str
    scheme: str
    x: tuple  # (option, values)
    y: tuple
    dx_factor: float
    t_end: float
    max_steps: int
    accuracy: tuple  # (metric, limit, why): "accurate" means metric <= limit
    title: str = ""

    def params(self):
        from validation.params import build_params

        case = get_case(self.case)
        return build_params(case.Params, {"dx": case.Params().dx * self.dx_factor,
                                          "t_end": self.t_end})

    def support(self) -> float:
        """The scheme's kernel support radius h at the map's dx."""
        from sph.schemes import make_scheme

        p = self.params()
        opts = get_case(self.case).setup(p, self.scheme).scheme_options
        return make_scheme(self.scheme, dim=2, dx=p.dx, **opts).cutoff

    def limit_curve(self):
        """(x, y, label) of the theoretical limit over the map."""
        if self.x[0] == "cfl":
            y = self.y[1]
            return ([1.0, 1.0], [y[0] / 2, y[-1] * 2], "acoustic CFL: dt = h / c0")
        h = self.support()
        dts = np.geomspace(self.x[1][0] / 2, self.x[1][-1] * 2, 50)
        return (dts, (h / dts) ** 2, "dt = h / sqrt(k)")

    def jobs(self) -> list:
        p = self.params()
        out = []
        for xv in self.x[1]:
            for yv in self.y[1]:
                opts = {self.x[0]: xv, self.y[0]: yv}
                tag = "-".join(f"{k}{v:.4g}" for k, v in opts.items())
                folder = Path("runs") / "stability" / self.name / tag
                out.append(Job(self.case, "sph", self.scheme, str(folder),
                               overrides={"dx": p.dx, "t_end": p.t_end},
                               scheme_overrides=opts, group=f"stability:{self.name}",
                               max_steps=self.max_steps))
        return out


def _geom(lo, hi, n):
    return tuple(float(v) for v in
                 (lo * (hi / lo) ** (i / (n - 1)) for i in range(n)))


ACCURACY = ("pressure_l2", 0.03,
            "3% of rho0 g H: three times the full-size gate, since the map's runs are at "
            "twice the case's dx and stop 0.1 s after the damping ends")

STABILITY_MAPS = (
    StabilityMap("wcsph_cfl_c0", "hydrostatic_column", "wcsph",
                 ("cfl", _geom(0.1, 3.2, 8)), ("c0_factor", _geom(2.5, 40.0, 8)),
                 dx_factor=2.0, t_end=0.6, max_steps=4000, accuracy=ACCURACY,
                 title="wcsph, hydrostatic column: CFL coefficient against c0 / U"),
    StabilityMap("muller_dt_k", "hydrostatic_column", "muller",
                 ("dt", _geom(2.5e-4, 0.02, 8)), ("stiffness", _geom(1.0, 3000.0, 8)),
                 dx_factor=2.0, t_end=0.6, max_steps=4000, accuracy=ACCURACY,
                 title="muller, hydrostatic column: fixed dt against stiffness k"),
)


def stability_jobs() -> list:
    return [j for m in STABILITY_MAPS for j in m.jobs()]




THREAD_CASE, THREAD_COUNTS = "dam_break", (1, 2)


def thread_jobs() -> list:
    """The dam break at twice its default dx with each scheme on 1 and on 2 threads, so
    the report can say by how much results differ between thread counts."""
    dx = get_case(THREAD_CASE).Params().dx * 2
    return [Job(THREAD_CASE, "sph", scheme, str(run_folder(THREAD_CASE, "sph", dx, scheme,
                                                           f"-t{n}")),
                overrides={"dx": dx}, group="threads", threads=n)
            for scheme in SCHEMES for n in THREAD_COUNTS]
