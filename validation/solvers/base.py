"""The protocol every solver of the suite follows, one module per solver in this package
(``validation.solvers.registry`` finds them): this suite's own SPH core, the grid solvers
(interFoam, Gerris) and the peer SPH codes (PySPH, SPlisHSPlasH).

A solver says who it is (``name``, ``label``, :meth:`Solver.version`), what it needs
(:meth:`Solver.missing`), which cases and schemes it runs (:meth:`Solver.expresses`,
:meth:`Solver.schemes`), what its size counts (``size``: a particle spacing, the cells
across the case's length scale, a refinement level) and which sizes a validate runs
(:meth:`Solver.sizes`), what a run will cost (:meth:`Solver.estimate`), and how a
:class:`~validation.job.Job` is run or reused into the common ``result.json``
(:meth:`Solver.execute`). A solver that cannot run here may stand in with a committed
summary of earlier runs (:meth:`Solver.committed`, :meth:`Solver.regenerate`).
"""

from __future__ import annotations

import math
from pathlib import Path

from validation.case import check_gates, get_case
from validation.job import Job
from validation.params import InputError, suggest
from validation.result import option_suffix, particle_folder


class Solver:
    """The defaults of the protocol; a solver module sets ``SOLVER = <its subclass>()``."""

    name = ""  # as in result.json's "solver" and in --solver
    rank = 0  # its place among the solvers of its family (validation.solvers.registry)
    refs_command = ""  # the command that regenerates its committed summary, if any
    label = ""  # as printed and plotted
    family = "particles"  # "particles": SPH at a spacing dx; "grid": a mesh
    own = False  # this suite's own SPH core
    judged = True  # its counted gates make the suite's verdict (a peer's do not)
    size = "dx"  # what a run's size counts: "dx", "cells" or "level" (the CLI flag)
    colour = "tab:gray"
    expected_order = (1.0, "")  # (order, why) expected on these cases
    describes = ""  # one line on the method, for the report

    def version(self) -> str:
        """The solver's version ('' when it is not installed)."""
        return ""

    def missing(self) -> str:
        """What this machine lacks to run the solver, as a sentence ('' when nothing)."""
        return ""

    def expresses(self, case) -> bool:
        """Whether the solver can run ``case``."""
        return True

    def schemes(self, case) -> dict:
        """The schemes (or variants) a validate runs ``case`` with: {name: options}."""
        return {self.name: {}}

    def default_scheme(self) -> str:
        return self.name

    def scheme_names(self) -> tuple:
        """Every scheme the solver can run (``--scheme``)."""
        return (self.name,)

    def check_scheme(self, case, scheme: str | None) -> str:
        """``scheme`` (the default when None), or a one-line error naming those allowed."""
        if scheme is None:
            return self.default_scheme()
        allowed = self.scheme_names()
        if scheme not in allowed:
            raise InputError(f"unknown scheme '{scheme}' for --solver {self.name}"
                             f"{suggest(scheme, list(allowed))}; allowed: {', '.join(allowed)}")
        return scheme

    def sizes(self, case, quick: bool) -> tuple:
        """(the sizes a validate runs ``case`` at, the size whose gates count)."""
        raise NotImplementedError

    def default_size(self, case):
        """The size ``run`` uses when none is given."""
        return self.sizes(case, False)[1]

    def parse_size(self, text: str):
        """A size from the command line, or a one-line ``InputError``."""
        try:
            value = float(text)
        except (TypeError, ValueError):
            value = math.nan
        if not (value > 0 and math.isfinite(value)):
            raise InputError(f"--{self.size} must be a positive finite number, got {text!r}")
        return value

    def folder(self, case_name: str, scheme: str, size, suffix: str = "") -> Path:
        """Where a run keeps its output (``runs/<case>/<solver>-...``)."""
        return particle_folder(case_name, self.name, scheme, size, suffix)

    def job(self, case_name: str, scheme: str, size, options: dict | None = None,
            **kw) -> Job:
        """A run of ``case_name`` at ``size`` with scheme ``options`` over the case's own,
        in its usual folder (the options it sets named in the folder's name)."""
        options = dict(options or {})
        overrides = {"dx": size} if self.family == "particles" else {}
        folder = self.folder(case_name, scheme, size, option_suffix(options))
        return Job(case_name, self.name, scheme, str(folder), overrides=overrides, size=size,
                   scheme_overrides=options, **kw)

    def jobs(self, case_name: str, quick: bool) -> list:
        """The runs of a validate: each scheme at each size, the gated size marked."""
        case = get_case(case_name)
        if not self.expresses(case):
            return []
        sizes, gated = self.sizes(case, quick)
        return [self.job(case_name, scheme, s, options, gated=s == gated)
                for scheme, options in self.schemes(case).items() for s in sizes]

    def size_fields(self, job: Job) -> dict:
        """The keys of a run's size in result.json, for a run that never started."""
        return {}

    def size_label(self, job: Job) -> str:
        return f"{self.size}={job.size:.4g}"

    def across(self, run: dict) -> float:
        """A run's resolution: particles or cells across the case's length scale."""
        if self.family == "grid":
            return float(run["cells_across"])
        case = get_case(run["case"])
        return float(run["params"][case.SCALE] / run["params"]["dx"])

    def method(self, run: dict) -> str:
        """A run's method as the report names it: ``<solver>-<scheme>``."""
        return f"{self.name}-{run['scheme']}"

    def gates(self, case) -> list:
        """The gates that score this solver's runs of ``case``."""
        return list(case.GATES)

    def check(self, case, run: dict) -> list:
        """The gates of :meth:`gates` checked on ``run`` (its metrics and status)."""
        return check_gates(self.gates(case), run["metrics"], status=run["status"])

    def estimate(self, case, params, job: Job) -> dict:
        """What ``job`` will cost (``validation.preflight``'s estimate keys)."""
        raise NotImplementedError

    def execute(self, job: Job, case, params, estimate: dict | None) -> tuple:
        """(result, reused): the finished run of ``job``, reused when its inputs have not
        changed, otherwise run into ``job.out``."""
        raise NotImplementedError

    def check_args(self, args) -> None:
        """Refuse, with ``InputError``, a command-line option of this solver's own that a
        run would refuse (before the estimate: a dry run refuses it too)."""

    def run(self, case, params, job: Job, args, argv, estimate: dict | None) -> tuple:
        """(result, folder) of ``python -m validation run``: ``job`` with the command's
        parameters ``params`` and options ``args``."""
        result, _ = self.execute(job, case, params, estimate)
        return result, job.out

    def committed(self) -> list:
        """The committed summary standing in for runs this machine cannot make."""
        return []

    def regenerate(self, cases=None) -> int:
        """Rerun the committed summary; 2 when the solver cannot run here."""
        print(f"error: {self.label} keeps no committed summary")
        return 2
