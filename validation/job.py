"""A :class:`Job` is one run of the suite: a case, a solver and its scheme, at one size
(a particle spacing, a mesh, a refinement level: what the solver's ``size`` counts),
picklable so that the suite can hand it to a worker process. Its ``out`` folder is where
its ``result.json`` lives and is looked up again on a rerun.
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class Job:
    case: str
    solver: str  # a registered solver's name (validation.solvers.registry)
    scheme: str
    out: str
    overrides: dict = field(default_factory=dict)  # case parameters
    scheme_overrides: dict = field(default_factory=dict)
    size: float = 0.0  # the solver's size: dx, cells across, or a refinement level
    group: str = "sweep"  # "sweep", "threads" or "stability:<map>"
    max_steps: int = 0
    gated: bool = False  # its gates count toward the suite's verdict
    threads: int = 1  # threads of the run (the suite's workers use one each)
    # a run on its own that may start (the run command): a particle run's estimate is
    # measured by a short pilot of its own set-up on this machine
    pilot: bool = False

    @property
    def cores(self) -> int:
        """Cores the run occupies: its threads (an interFoam run of the suite is one MPI
        rank)."""
        return self.threads
