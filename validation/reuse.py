"""Whether a run must be done again: the digest of the sources a case's results depend
on, and the finished ``result.json`` of an unchanged run. A solver's reuse key joins the
digest with its own inputs (parameters, options, generated files, tool version).
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
FINISHED = ("ok", "diverged", "failed", "over_budget")


# what no run's numbers depend on: the report, the benchmark, the grid solvers' summaries,
# where and in what order runs execute, the command line, the estimates and the progress
# bar, the solvers' own modules (each solver's key adds its own), and what is redone on
# every validate from the results (the scoring against a grid reference, the verdicts
# and their ledgers, the regression tier's comparison), and how the grid solvers' own
# files are written and run
NOT_INPUTS = ("validation/report/", "validation/bench/", "validation/reference/interfoam",
              "validation/reference/gerris", "validation/executor.py", "validation/solvers/",
              "validation/rescore.py", "validation/verdict.py", "validation/ledger.py",
              "validation/ledger_update.py", "validation/regression.py", "validation/cli.py",
              "validation/plan.py", "validation/suite.py", "validation/sweep.py",
              "validation/job.py", "validation/reuse.py", "validation/preflight.py",
              "validation/progress.py", "validation/schemes_doc.py",
              "validation/foam/tool.py", "validation/foam/generate.py", "validation/foam/tank.py",
              "validation/foam/templates/", "validation/gerris/")


CASE_NOT_INPUTS = ("plots.py",)  # files of a case folder that no run reads


def _hash_files(h, paths) -> None:
    for path in sorted(paths):
        rel = path.relative_to(ROOT).as_posix()
        if path.suffix in (".py", ".csv", ".j2") and not rel.startswith(NOT_INPUTS) \
                and not (rel.startswith("cases/") and path.name in CASE_NOT_INPUTS):
            h.update(rel.encode())
            h.update(path.read_bytes())


def code_digest(case: str | None = None) -> str:
    """Hash of the sources a result depends on: the SPH core and the harness, with the
    folder of ``case`` (less its plots; no case imports another), or with every case
    folder when ``case`` is None (the suite's digest, for the report). So adding a case,
    or editing another case or a case's plots, redoes no run of ``case``."""
    h = hashlib.sha1()
    for folder in ("sph", "validation"):
        _hash_files(h, (ROOT / folder).rglob("*"))
    names = [p.name for p in (ROOT / "cases").iterdir() if p.is_dir()] if case is None \
        else [case]
    top = list((ROOT / "cases").glob("*.py"))
    _hash_files(h, top + [p for n in sorted(names) for p in (ROOT / "cases" / n).rglob("*")])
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
