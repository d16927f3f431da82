"""The registered solvers: every module of ``validation/solvers/`` that sets ``SOLVER``,
discovered at import: this suite's SPH first, then the grid solvers, then the peer SPH
codes, each kind in the order of its ``rank`` and then by name (the first grid solver is
the reference the others are scored against). Nothing outside a solver's
module compares its name: the harness asks the solver (``family``, ``own``, ``label``,
:meth:`~validation.solvers.base.Solver.method` and the rest of the protocol).
"""

from __future__ import annotations

import importlib
import pkgutil
from functools import cache
from pathlib import Path

from validation.params import InputError, suggest


@cache
def _solvers() -> dict:
    found = []
    for info in pkgutil.iter_modules([str(Path(__file__).parent)]):
        module = importlib.import_module(f"validation.solvers.{info.name}")
        solver = getattr(module, "SOLVER", None)
        if solver is not None:
            found.append(solver)
    found.sort(key=lambda s: (0 if s.own else 1 if s.family == "grid" else 2, s.rank, s.name))
    return {s.name: s for s in found}


def names() -> tuple:
    return tuple(_solvers())


def all_solvers() -> tuple:
    return tuple(_solvers().values())


def solver(name: str):
    """The solver registered as ``name``; a one-line error naming the allowed ones."""
    known = _solvers()
    if name not in known:
        raise InputError(f"unknown solver '{name}'{suggest(name, list(known))}; "
                         f"allowed: {', '.join(known)}")
    return known[name]


def of(run: dict):
    """The solver that made ``run`` (a result dictionary or a job)."""
    return solver(run["solver"] if isinstance(run, dict) else run.solver)


def own():
    """This suite's own SPH core."""
    return next(s for s in all_solvers() if s.own)


def grid_solvers() -> tuple:
    return tuple(s for s in all_solvers() if s.family == "grid")


def peers() -> tuple:
    """The peer SPH codes: SPH solvers that are not this suite's."""
    return tuple(s for s in all_solvers() if s.family == "particles" and not s.own)
