"""Runs a case in Gerris (Popinet 2003, 2009: quadtree VOF, height-function curvature,
balanced-force surface tension) and writes the same ``result.json`` as the other solvers,
with the refinement ``level`` and the cells across the case's length scale.

The simulation files are rendered from the case's own templates (``cases/<case>/gerris/``)
and its ``Params`` into ``DIR/case/``; ``gerris2D <file>.gfs`` in that folder reruns each
by hand. Gerris's own ``OutputScalarSum`` files are the probes; fields are
written as VTK and read with pyvista. A missing tool, a crash or a divergence gives
``status: failed`` with the log's last lines in ``reason``.
"""

from __future__ import annotations

import hashlib
import importlib.util
import re
import shutil
import subprocess
import time
import traceback
from pathlib import Path

import jinja2
import numpy as np

from validation.case import check_gates, solver_part
from validation.params import InputError
from validation.result import envelope, run_folder, write_json

TOOL = "gerris2D"
TAIL_LINES = 15
SUM_LINE = re.compile(r"time:\s*(\S+)\s+sum:\s*(\S+)")


def gerris_module(case):
    """``cases.<case>.gerris``: the case's Gerris set-up, levels, metrics and gates."""
    return solver_part(case, "gerris", "Gerris")


def gerris_version() -> str:
    """'1.3.2' or the like; '' when Gerris is not installed."""
    if shutil.which(TOOL) is None:
        return ""
    out = subprocess.run([TOOL, "-V"], capture_output=True, text=True, timeout=60)
    m = re.search(r"libgfs version (\S+)", out.stdout + out.stderr)
    return m.group(1) if m else "unknown"


def render(case, part, params, level: int) -> list[tuple[str, str]]:
    """[(file name, text)] of the files of ``case`` at ``level`` (the ``.gfs`` files and
    the point lists of their probes), from the case part's ``gerris_files(params,
    level)``: [(template, file name, context)], a template named in the part's ``gerris/``
    folder or by its full path (a set-up borrowed from another case)."""
    out = []
    for template, name, context in part.gerris_files(params, level):
        path = Path(template) if Path(template).is_absolute() else \
            Path(part.__file__).with_name("gerris") / template
        env = jinja2.Environment(loader=jinja2.FileSystemLoader(str(path.parent)),
                                 undefined=jinja2.StrictUndefined, trim_blocks=True,
                                 lstrip_blocks=True)
        out.append((name, env.get_template(path.name).render(level=level, **context)))
    return out


def points(name: str, xy) -> tuple:
    """An entry of ``gerris_files``: the list of points ``name`` that an
    ``OutputLocation`` probe reads (Gerris's coordinates, one "x y 0" per line)."""
    return str(Path(__file__).with_name("points.j2")), name, {"points": list(xy)}


def input_key(files: list, version: str) -> str:
    h = hashlib.sha1(version.encode())
    for name, text in files:
        h.update(f"\n{name}\n{text}".encode())
    return h.hexdigest()[:16]


def post_key(case) -> str:
    """Hash of the code that reads a finished run (the case's part, this reader, the
    metrics): when it changes, a reused run is read again, not rerun."""
    h = hashlib.sha1()
    for mod in (gerris_module(case).__name__, __name__, "validation.metrics"):
        h.update(Path(importlib.util.find_spec(mod).origin).read_bytes())
    return h.hexdigest()[:16]


def scalar_sum(path: Path) -> dict:
    """An ``OutputScalarSum`` file as {"t": [...], "y": [...]}."""
    rows = [(float(a), float(b)) for a, b in SUM_LINE.findall(Path(path).read_text())]
    t, y = zip(*rows, strict=True) if rows else ((), ())
    return {"t": list(t), "y": list(y)}


STATS_LINE = re.compile(r"time:\s*(\S+).*max:\s*(\S+)")


def stats_max(path: Path) -> dict:
    """The maxima of an ``OutputScalarStats`` file as {"t": [...], "y": [...]}."""
    rows = [(float(a), float(b)) for a, b in STATS_LINE.findall(Path(path).read_text())]
    t, y = zip(*rows, strict=True) if rows else ((), ())
    return {"t": list(t), "y": list(y)}


def location(path: Path) -> tuple[list, list]:
    """An ``OutputLocation`` file as (times, [{column: values along the points}]): one
    table per output time, its columns named by the file's header (t, x, y, P, U, T...)."""
    path = Path(path)
    header = path.read_text().splitlines()[0].lstrip("#").split()
    names = [h.split(":", 1)[1] for h in header]
    data = np.loadtxt(path, comments="#", ndmin=2)
    times = np.unique(data[:, 0])
    tables = [{n: data[data[:, 0] == t, k] for k, n in enumerate(names)} for t in times]
    return times.tolist(), tables


def read_vtk(path: Path) -> dict:
    """The cell fields of a Gerris VTK file (pyvista), with cell centres and areas."""
    import pyvista as pv

    grid = pv.read(str(path)).point_data_to_cell_data()
    sizes = grid.compute_cell_sizes(length=False, volume=False)
    out = {name: np.asarray(grid.cell_data[name]) for name in grid.cell_data.keys()}
    out["xy"] = np.asarray(grid.cell_centers().points)[:, :2]
    out["area"] = np.abs(np.asarray(sizes.cell_data["Area"]))
    return out


def tail(path: Path, n: int = TAIL_LINES) -> str:
    try:
        return "\n".join(Path(path).read_text(errors="replace").splitlines()[-n:])
    except OSError:
        return f"(no {Path(path).name})"


def _execute(part, params, files: list, case_dir: Path, timeout):
    """Run the rendered files in turn; returns (status, reason, metrics, series, wall)."""
    if shutil.which(TOOL) is None:
        return ("failed", f"Gerris not found on PATH: {TOOL} (install with: apt-get "
                "install -y gerris)", {}, {}, 0.0)
    case_dir.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    for name, text in files:
        (case_dir / name).write_text(text)
    for name in (n for n, _ in files if n.endswith(".gfs")):
        log = case_dir / f"log.{Path(name).stem}"
        try:
            with log.open("w") as fh:
                rc = subprocess.run([TOOL, name], cwd=case_dir, stdout=fh,
                                    stderr=subprocess.STDOUT, timeout=timeout).returncode
        except subprocess.TimeoutExpired:
            rc = "timeout"
        if rc:
            return "failed", f"{TOOL} {name} exited with {rc}; last lines of {log.name}:\n" \
                f"{tail(log)}", {}, {}, time.perf_counter() - start
    wall = time.perf_counter() - start
    try:
        series = part.gerris_series(params, case_dir)
        metrics = part.gerris_metrics(params, series, case_dir)
    except Exception as exc:  # outputs that cannot be read are a failed run
        (case_dir.parent / "metrics_error.txt").write_text(traceback.format_exc())
        return "failed", f"metrics: {exc!r}; last lines of {log.name}:\n{tail(log)}", \
            {}, {}, wall
    return "ok", "", metrics, series, wall


def default_dir(case_name: str, level: int) -> Path:
    return run_folder(case_name, "gerris", level)


def run_gerris(case, params, level: int, out_dir: Path, argv=None, timeout=None,
               extra: dict | None = None) -> dict:
    """Run one case in Gerris at refinement ``level``; returns the result (also on disk)."""
    part = gerris_module(case)
    if not 3 <= level <= 12:
        raise InputError(f"--level must be an integer from 3 to 12, got {level}")
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    version = gerris_version()
    files = render(case, part, params, level)
    status, reason, metrics, series, wall = _execute(part, params, files, out_dir / "case",
                                                     timeout)
    result = envelope(
        case, "gerris", "gerris", params, status, reason, metrics,
        check_gates(getattr(part, "GATES", []), metrics, status=status), argv, level=level,
        cells_across=part.cells_across(params, level), t_end=params.t_end, wall_s=wall,
        series=series, gerris=version, input_key=input_key(files, version),
        post_key=post_key(case), case_dir="case", **(extra or {}))
    write_json(out_dir / "result.json", result)
    return result


def reused(case, params, level: int, out_dir) -> dict | None:
    """The finished run in ``out_dir`` when its rendered files and Gerris's version are
    unchanged (read again when only the reading code changed); None otherwise."""
    from validation.suite import cached

    key = input_key(render(case, gerris_module(case), params, level), gerris_version())
    result = cached(out_dir, key)
    return refresh(case, params, result, Path(out_dir)) if result else None


def refresh(case, params, result: dict, out_dir: Path) -> dict:
    """A reused finished result whose reading code changed, read again from its case
    folder (and rewritten); otherwise the result as it is."""
    case_dir = Path(out_dir) / result.get("case_dir", "case")
    if result.get("status") != "ok" or result.get("post_key") == post_key(case) or \
            not case_dir.is_dir():
        return result
    part = gerris_module(case)
    series = part.gerris_series(params, case_dir)
    metrics = dict(part.gerris_metrics(params, series, case_dir))
    notes = metrics.pop("_why", {})
    result = dict(result, metrics=metrics, metric_notes=notes, series=series,
                  post_key=post_key(case), gates=check_gates(getattr(part, "GATES", []),
                                                             metrics))
    write_json(Path(out_dir) / "result.json", result)
    return result
