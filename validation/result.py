"""The result.json of a run, written atomically."""

from __future__ import annotations

import json
import math
import os
from pathlib import Path


def _clean(obj):
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {k: _clean(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_clean(v) for v in obj]
    if hasattr(obj, "item"):
        return _clean(obj.item())
    return obj


def write_json(path: Path, data: dict) -> None:
    """Write ``data`` to ``path`` through a temporary file and a rename; non-finite numbers
    become null (JSON has no NaN)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    tmp.write_text(json.dumps(_clean(data), indent=2, sort_keys=False) + "\n")
    os.replace(tmp, path)


def read_json(path: Path) -> dict:
    return json.loads(Path(path).read_text())


RUNS = Path("runs")


def run_folder(case: str, solver: str, size: float, scheme: str = "", suffix: str = "",
               nprocs: int = 1) -> Path:
    """Where a run of ``case`` keeps its output: ``runs/<case>/sph-<scheme>-<dx>`` for SPH
    (``size`` is dx) and ``runs/<case>/<solver>-<cells>-np<ranks>`` for a grid solver
    (``size`` is the cells across the case's length scale); ``suffix`` tells apart runs
    of the same size that differ in something else (``-t2``: two threads)."""
    if solver == "sph":
        return RUNS / case / f"sph-{scheme}-{size:.6g}{suffix}"
    return RUNS / case / f"{solver}-{int(size)}-np{nprocs}{suffix}"


def envelope(case, solver: str, scheme: str, params, status: str, reason: str,
             metrics: dict, gates: list, argv=None, **rest) -> dict:
    """The keys every ``result.json`` has, whichever solver wrote it, then ``rest``."""
    from validation.params import as_dict
    from validation.provenance import provenance

    metrics = dict(metrics)
    notes = metrics.pop("_why", {})
    return {"case": case.NAME, "solver": solver, "scheme": scheme,
            "params": as_dict(params), "status": status, "reason": reason,
            "metrics": metrics, "metric_notes": notes, "gates": gates, **rest,
            "provenance": provenance(argv)}


def option_suffix(options: dict) -> str:
    """A folder-name suffix for scheme options that differ from the case's own
    (``-hdx3-stiffness20``), so that such a run does not take a default run's folder."""
    def text(v):
        return ",".join(f"{a:g}" for a in v) if isinstance(v, tuple) else \
            (f"{v:g}" if isinstance(v, float) else str(v))

    return "".join(f"-{k}{text(v)}" for k, v in sorted(options.items()))
