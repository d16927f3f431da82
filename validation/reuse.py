"""Whether a run must be done again: the digest of the sources a case's results depend
on, and the finished ``result.json`` of an unchanged run. A solver's reuse key joins the
digest with its own inputs (parameters, options, generated files, tool version).

The digest of a case holds the SPH core (all of ``sph/``: its parts are discovered, not
imported by name), the case's own folder less its plots, and the harness modules a run
goes through: those that the runner and the case's module reach through their imports
(:mod:`validation.imports`), less the few that change no number of a result. So adding
a case, editing another case, a case's plots, the report or a harness module no run
imports redoes no run.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

from validation.case_sets import split
from validation.imports import closure, graph, modules

ROOT = Path(__file__).resolve().parents[1]
FINISHED = ("ok", "diverged", "failed", "over_budget")
RUN_PATH = ("validation.runner",)  # where every run of this suite's SPH core starts
# harness modules on a run's path whose code changes no number of its result: the
# estimate, the progress bar and the record of where and when it ran
NOT_NUMBERS = ("validation.preflight", "validation.progress", "validation.provenance")
CASE_NOT_INPUTS = ("plots.py",)  # files of a case folder that no run reads
SOURCES = (".py", ".csv", ".j2")


def _hash_files(h, paths) -> None:
    for path in sorted(paths):
        if path.suffix in SOURCES:
            h.update(path.relative_to(ROOT).as_posix().encode())
            h.update(path.read_bytes())


def harness_files(cases: list) -> list:
    """The files of the harness modules that a run of ``cases`` goes through."""
    packages = ("sph", "validation", "cases")
    paths = modules(ROOT, packages)
    reached = closure(graph(ROOT, packages, paths),
                      [*RUN_PATH, *(f"cases.{c}" for c in cases)])
    return [paths[m] for m in sorted(reached)
            if m.startswith("validation.") and m not in NOT_NUMBERS]


def case_files(name: str) -> list:
    """The files of case folder ``name`` that its runs read: all but its plots."""
    return [p for p in (ROOT / "cases" / name).rglob("*")
            if p.is_file() and p.name not in CASE_NOT_INPUTS]


def code_digest(case: str | None = None) -> str:
    """Hash of the sources a result of ``case`` depends on (module docstring), or of
    every case's when ``case`` is None (the suite's digest, for the report)."""
    names = sorted(p.name for p in (ROOT / "cases").iterdir() if (p / "__init__.py").exists()) \
        if case is None else [split(case)[0]]  # a parameter set's: its folder's
    h = hashlib.sha1()
    _hash_files(h, (ROOT / "sph").rglob("*.py"))
    _hash_files(h, harness_files(names))
    _hash_files(h, list((ROOT / "cases").glob("*.py")) + [p for n in names
                                                          for p in case_files(n)])
    return h.hexdigest()[:16]


def cached(out: Path, key: str):
    """The finished result in ``out`` when its input key is ``key``, else None (also for a
    damaged ``result.json``: not an object, not JSON, not text)."""
    path = Path(out) / "result.json"
    try:
        result = json.loads(path.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError):
        return None  # absent, unreadable or damaged: the run is done again
    if not isinstance(result, dict):
        return None
    return result if result.get("status") in FINISHED and result.get("input_key") == key \
        else None
