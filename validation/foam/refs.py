"""The committed summary of the interFoam runs, ``validation/reference/interfoam/``: one
JSON file per case, with a header (OpenFOAM version, meshes, command, machine, date) and
each mesh's result (metrics, series, cost). ``make openfoam-refs`` regenerates it; the
suite reads it when OpenFOAM is not installed.
"""

from __future__ import annotations

import functools
import json
import math
from pathlib import Path

from validation.case import RUN_METRICS, case_names, get_case, optional_part
from validation.params import build_params
from validation.result import write_json

FOLDER = Path(__file__).resolve().parents[1] / "reference" / "interfoam"
COMMAND = "make openfoam-refs  (python -m validation openfoam-refs)"


def regenerate(nprocs: int = 1, cases=None) -> int:
    """Run every case (or those named in ``cases``) at its meshes (``CELLS`` of its
    ``foam`` module), reusing unchanged finished runs, and write its summary. Returns 0
    when every run finished, 1 otherwise (the summary is still written)."""
    from validation.foam.runner import (
        default_foam_dir,
        foam_version,
        missing_tools,
        reused,
        run_interfoam,
    )

    missing = missing_tools(nprocs)
    if missing:
        print(f"error: OpenFOAM tools not found: {', '.join(missing)} "
              "(install with: apt-get install -y openfoam)")
        return 2
    version, bad = foam_version(), 0
    for name in cases or case_names():
        case = get_case(name)
        foam = optional_part(case, "foam")
        if foam is None:
            continue
        params = build_params(case.Params, {})
        runs = []
        for cells in foam.CELLS:
            out = default_foam_dir(name, cells, nprocs)
            r = (reused(case, params, cells, out, version) if nprocs == 1 else None) or \
                run_interfoam(case, params, cells, out, nprocs=nprocs)
            print(f"{name:22s} {cells:4d} cells across  {r['status']:7s} {r['wall_s']:7.1f} s")
            bad += r["status"] != "ok"
            runs.append({k: v for k, v in r.items() if k != "reason" or v})
        header = {"case": name, "openfoam": version, "meshes": list(foam.CELLS),
                  "cells": [r["cells"] for r in runs], "nprocs": nprocs, "command": COMMAND,
                  "machine": runs[0]["provenance"]["cpu"],
                  "date": runs[0]["provenance"]["date"]}
        write_json(FOLDER / f"{name}.json", {"header": header, "runs": runs})
    return 1 if bad else 0


def foam_results() -> list:
    """The committed interFoam results, marked as such, for the report."""
    return committed_results(FOLDER, "foam", "meshes", "cells_across", "openfoam")


def committed_results(folder: Path, part: str, sizes: str, size: str, tool: str) -> list:
    """The committed results of a grid solver in ``folder`` (one JSON file per case),
    scored again from their series as the case defines its metrics now, with the gates of
    the case's ``part`` module; the run whose ``size`` is the largest of the header's
    ``sizes`` is the gated one."""
    from validation.case import check_gates

    out = []
    for path in sorted(Path(folder).glob("*.json")):
        data = json.loads(path.read_text())
        case = get_case(data["header"]["case"])
        gates = getattr(optional_part(case, part), "GATES", [])
        for r in data["runs"]:
            r = rescored(case, r)
            metrics = {k: math.nan if v is None else v for k, v in r["metrics"].items()}
            out.append(dict(r, reused=True, group="sweep",
                            gates=check_gates(gates, metrics, status=r["status"]),
                            gated=r[size] == max(data["header"][sizes]),
                            source=f"committed summary {path.name} "
                                   f"({data['header'][tool]})"))
    return out


@functools.cache
def grid_series(case: str) -> dict | None:
    """The probe series of the finest mesh in the committed interFoam summary of
    ``case`` (None when there is none, or that run did not finish)."""
    path = FOLDER / f"{case}.json"
    if not path.exists():
        return None
    data = json.loads(path.read_text())
    finest = max(data["header"]["meshes"])
    run = next((r for r in data["runs"] if r["cells_across"] == finest), None)
    return run["series"] if run and run["status"] == "ok" else None


def rescored(case, run: dict, grid: dict | None = None) -> dict:
    """``run`` with its metrics computed again from its stored probe series by the case's
    ``score_series`` (as the case defines them now; ``grid`` is the grid reference's
    series), unchanged when the case scores fields rather than series. The metrics every
    run has (``RUN_METRICS``, such as ``unfinished``) are kept: series do not give them."""
    score = getattr(case, "score_series", None)
    if score is None or run.get("status") != "ok" or not run.get("series"):
        return run
    names = set(case.Params.__dataclass_fields__)
    params = build_params(case.Params, {k: v for k, v in run["params"].items() if k in names})
    metrics = dict(score(params, run["series"], grid))
    notes = metrics.pop("_why", {})
    metrics.update({k: run["metrics"][k] for k in RUN_METRICS if k in run.get("metrics", {})})
    return dict(run, metrics=metrics, metric_notes=notes)
