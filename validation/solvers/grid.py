"""What the grid solvers (interFoam, Gerris) share: a case's set-up for them is a file
of its folder (``cases/<case>/<part>.py``, with the sizes, metrics and gates); a
finished run is reused when its generated input files and the tool's version are
unchanged, and read again from its case folder when only the code that reads it
changed; and a committed summary of the runs, one JSON file per case in
``validation/reference/<solver>/``, stands in for them where the tool is not installed.
"""

from __future__ import annotations

import hashlib
import importlib.util
import json
from pathlib import Path

from validation.case import (
    case_names,
    get_case,
    optional_part,
    solver_part,
    split_metrics,
)
from validation.job import Job
from validation.params import InputError, build_params
from validation.result import grid_folder, write_json
from validation.reuse import cached
from validation.solvers.base import Solver

REFERENCE = Path(__file__).resolve().parents[1] / "reference"
_COMMITTED: dict = {}  # solver name: its committed runs


class GridSolver(Solver):
    family = "grid"
    part = ""  # the case's file for this solver: cases/<case>/<part>.py
    readers = ()  # the modules, besides the case's part, that read a finished run
    summary_sizes = ""  # the header key of the committed summary's sizes
    command = ""  # what regenerates the committed summary

    def module(self, case):
        """``cases.<case>.<part>``; a one-line error when the case has none."""
        return solver_part(case, self.part, self.label)

    def expresses(self, case) -> bool:
        return optional_part(case, self.part) is not None

    def gates(self, case) -> list:
        return list(getattr(optional_part(case, self.part), "GATES", []))

    def folder(self, case_name: str, scheme: str, size, suffix: str = "") -> Path:
        return grid_folder(case_name, self.name, size, suffix=suffix)

    def size_label(self, job: Job) -> str:
        return f"{int(job.size)} {self.size}"

    def parse_size(self, text: str) -> int:
        low, high = self.size_range
        if not str(text).isdigit() or not low <= int(text) <= (high or int(text)):
            allowed = f"an integer >= {low}" if high is None else \
                f"an integer from {low} to {high}"
            raise InputError(f"--{self.size} must be {allowed}, got {text!r}")
        return int(text)

    def post_key(self, case) -> str:
        """Hash of the code that reads a finished run (the case's part, the readers, the
        metrics, the case's own modules and tables, which score the series): when it
        changes, a reused run is read again, not rerun."""
        from validation.case_sets import split
        from validation.reuse import case_files

        h = hashlib.sha1()
        for mod in (self.module(case).__name__, *self.readers, "validation.metrics"):
            h.update(Path(importlib.util.find_spec(mod).origin).read_bytes())
        for path in sorted(case_files(split(case.NAME)[0])):  # its metrics' own code
            if path.suffix in (".py", ".csv"):
                h.update(path.read_bytes())
        return h.hexdigest()[:16]

    def input_key(self, case, params, size) -> str:
        """Hash of the generated input files and the tool's version."""
        raise NotImplementedError

    def reread(self, case, params, result: dict, case_dir: Path) -> dict:
        """``result`` with its metrics read again from ``case_dir``."""
        raise NotImplementedError

    def completed(self, case, params, result: dict, out: Path) -> dict:
        """A finished result brought up to date with what the solver adds to it."""
        return result

    def run_one(self, case, params, size, out: Path, estimate=None, argv=None) -> dict:
        raise NotImplementedError

    def reused(self, case, params, size, out) -> dict | None:
        """The finished run in ``out`` when its inputs are unchanged (read again when only
        the reading code changed); None otherwise."""
        result = cached(out, self.input_key(case, params, size))
        return self.refresh(case, params, result, Path(out)) if result else None

    def refresh(self, case, params, result: dict, out: Path) -> dict:
        """A reused result whose reading code changed, read again from its case folder
        (and rewritten); otherwise the result as it is."""
        case_dir = Path(out) / result.get("case_dir", "case")
        if result.get("status") == "ok" and result.get("post_key") != self.post_key(case) \
                and case_dir.is_dir():
            result = self.reread(case, params, result, case_dir)
            result["post_key"] = self.post_key(case)
            result["gates"] = self.check(case, result)
            write_json(Path(out) / "result.json", result)
        return self.completed(case, params, result, Path(out))

    def execute(self, job: Job, case, params, estimate: dict | None) -> tuple:
        result = self.reused(case, params, job.size, job.out)
        if result is not None:
            return result, True
        return self.run_one(case, params, job.size, Path(job.out), estimate=estimate), False

    def method(self, run: dict) -> str:
        return self.name

    def check_scheme(self, case, scheme: str | None) -> str:
        return self.name  # one method: --scheme does not apply

    def run(self, case, params, job: Job, args, argv, estimate: dict | None) -> tuple:
        if not args.quiet:
            print(f"{case.NAME}: {self.label}, {self.size_label(job)}, in {job.out}/case")
        return self.run_one(case, params, job.size, Path(job.out), estimate=estimate,
                            argv=argv), job.out

    # the committed summary

    @property
    def summary_folder(self) -> Path:
        return REFERENCE / self.name

    def summary_header(self, case, runs: list) -> dict:
        part = self.module(case)
        return {"case": case.NAME, self.version_key(): self.version(),
                self.summary_sizes: list(self.sizes(case, False)[0]),
                "cells_across": [r.get("cells_across") for r in runs],
                "command": self.command, "machine": runs[0]["provenance"]["cpu"],
                "date": runs[0]["provenance"]["date"], **self.header_extra(part, runs)}

    def header_extra(self, part, runs: list) -> dict:
        return {}

    def version_key(self) -> str:
        """The summary header's key of the tool's version."""
        return self.name

    def regenerate(self, cases=None) -> int:
        """Run every case with a set-up for this solver (or those in ``cases``) at its
        sizes and its quick job's (which that job may read from the summary,
        :mod:`validation.budget`), reusing unchanged finished runs, and write its summary.
        0 when every run finished, 1 otherwise (the summary is still written), 2 without
        the tool."""
        if self.missing():
            print(f"error: {self.missing()}")
            return 2
        bad = 0
        for name in cases or case_names(sets=True):
            case = get_case(name)
            if not self.expresses(case):
                continue
            params = build_params(case.Params, {})
            runs = []
            for size in sorted({*self.sizes(case, False)[0], *self.sizes(case, True)[0]}):
                out = self.folder(name, self.name, size)
                r = self.reused(case, params, size, out) or self.run_one(case, params, size,
                                                                         out)
                print(f"{name:22s} {self.size} {size:4d}  {r['status']:7s} "
                      f"{r['wall_s']:7.1f} s")
                bad += r["status"] != "ok"
                runs.append({k: v for k, v in r.items() if k != "reason" or v})
            write_json(self.summary_folder / f"{name}.json",
                       {"header": self.summary_header(case, runs), "runs": runs})
        return 1 if bad else 0

    def committed_runs(self) -> tuple:
        """:meth:`committed`, read once per process (every run's estimate uses it)."""
        if self.name not in _COMMITTED:
            _COMMITTED[self.name] = tuple(self.committed())
        return _COMMITTED[self.name]

    def committed(self) -> list:
        """The committed results, scored again from their series as the case defines its
        metrics now, with this solver's gates; the run of the largest of the header's
        sizes is the gated one."""
        out = []
        for path in sorted(self.summary_folder.glob("*.json")):
            data = json.loads(path.read_text())
            case = get_case(data["header"]["case"])
            finest = max(data["header"][self.summary_sizes])
            for r in data["runs"]:
                r = rescored(case, r)
                out.append(dict(r, reused=True, group="sweep", gates=self.check(case, r),
                                gated=r[self.result_size] == finest,
                                source=f"committed summary {path.name} "
                                       f"({data['header'][self.version_key()]})"))
        return out


def rescored(case, run: dict, grid: dict | None = None) -> dict:
    """``run`` with its metrics computed again from its stored probe series by the case's
    ``score_series`` (as the case defines them now; ``grid`` is the grid reference's
    series), unchanged when the case scores fields rather than series. The metrics the
    series do not give are kept with their notes: those every run has (``RUN_METRICS``,
    such as ``unfinished``) and those a case measures on the fields at the end."""
    score = getattr(case, "score_series", None)
    if score is None or run.get("status") != "ok" or not run.get("series"):
        return run
    names = set(case.Params.__dataclass_fields__)
    params = build_params(case.Params, {k: v for k, v in run["params"].items() if k in names})
    metrics, notes = split_metrics(score(params, run["series"], grid))
    own = {k: v for k, v in run.get("metrics", {}).items() if k not in metrics}
    kept = {k: v for k, v in run.get("metric_notes", {}).items() if k in own}
    return dict(run, metrics={**metrics, **own}, metric_notes={**notes, **kept})
