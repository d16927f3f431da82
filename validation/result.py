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


def particle_folder(case: str, solver: str, scheme: str, dx: float,
                    suffix: str = "") -> Path:
    """Where a particle run keeps its output: ``runs/<case>/<solver>-<scheme>-<dx>``;
    ``suffix`` tells apart runs of the same size that differ in something else (``-t2``:
    two threads, ``-cfl0.2``: a scheme option)."""
    return RUNS / case / f"{solver}-{scheme}-{dx:.6g}{suffix}"


def grid_folder(case: str, solver: str, cells: float, nprocs: int = 1,
                suffix: str = "") -> Path:
    """Where a grid run keeps its output: ``runs/<case>/<solver>-<size>-np<ranks>``
    (``size``: the cells across the case's length scale, or a refinement level)."""
    return RUNS / case / f"{solver}-{int(cells)}-np{nprocs}{suffix}"


def envelope(case, solver: str, scheme: str, params, status: str, reason: str,
             metrics: dict, gates: list, argv=None, **rest) -> dict:
    """The keys every ``result.json`` has, whichever solver wrote it, then ``rest``."""
    from validation.case import split_metrics
    from validation.params import as_dict
    from validation.provenance import provenance

    metrics, notes = split_metrics(metrics)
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


def with_estimate(result: dict, estimate: dict | None) -> dict:
    """``result`` with the estimate it ran under and the measured-to-estimated ratios."""
    if estimate:
        from validation.preflight import measured_over_estimated

        result["estimate"] = estimate
        result["estimate_ratio"] = measured_over_estimated(result, estimate)
    return result


def params_suffix(case, params) -> str:
    """A folder-name suffix for the parameters of ``params`` that differ from the case's
    defaults, the spacing aside (the folder names it already): ``-set-alpha0-t_end0.1``,
    so that a run with ``--set`` or ``--t-end`` does not take a default run's folder."""
    from validation.params import as_dict

    default, given = as_dict(case.Params()), as_dict(params)
    changed = {k: v for k, v in given.items() if k != "dx" and v != default.get(k)}
    return "-set" + option_suffix(changed) if changed else ""


TAIL_LINES = 15


def tail(path: Path, n: int = TAIL_LINES) -> str:
    """The last ``n`` lines of a log, or a note that there is none."""
    try:
        return "\n".join(Path(path).read_text(errors="replace").splitlines()[-n:])
    except OSError:
        return f"(no {Path(path).name})"
