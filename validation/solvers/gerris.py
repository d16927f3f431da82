"""Runs a case in Gerris (Popinet 2003, 2009: quadtree VOF, height-function curvature,
balanced-force surface tension) and writes the same ``result.json`` as the other solvers,
with the refinement ``level`` and the cells across the case's length scale.

The simulation files are rendered from the case's own templates (``cases/<case>/gerris/``)
and its ``Params`` into ``DIR/case/``; ``gerris2D <file>.gfs`` (``gerris3D`` where the
set-up's boxes span three axes) in that folder reruns each by hand. Gerris's own
``OutputScalarSum`` and ``OutputLocation`` files are the probes; fields are written as
VTK and read with pyvista. A missing tool, a crash or a divergence gives
``status: failed`` with the log's last lines in ``reason``.
"""

from __future__ import annotations

import hashlib
import math
import re
import shutil
import subprocess
import time
import traceback
from pathlib import Path

import jinja2

from validation.case import split_metrics
from validation.params import InputError
from validation.result import envelope, tail, with_estimate, write_json
from validation.solvers.grid import GridSolver

TOOL = "gerris2D"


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
    folder or by its full path (a shared set-up such as :mod:`validation.gerris.tank`)."""
    out = []
    for template, name, context in part.gerris_files(params, level):
        path = Path(template) if Path(template).is_absolute() else \
            Path(part.__file__).with_name("gerris") / template
        env = jinja2.Environment(loader=jinja2.FileSystemLoader(str(path.parent)),
                                 undefined=jinja2.StrictUndefined, trim_blocks=True,
                                 lstrip_blocks=True)
        out.append((name, env.get_template(path.name).render(level=level, **context)))
    return out


def input_key(files: list, version: str) -> str:
    h = hashlib.sha1(version.encode())
    for name, text in files:
        h.update(f"\n{name}\n{text}".encode())
    return h.hexdigest()[:16]


def dim(part) -> int:
    """The dimension of a case part's Gerris domain: the number of axes its ``BOXES``
    counts boxes along (two where it sets none)."""
    return len(getattr(part, "BOXES", (1, 1)))


def tool(part) -> str:
    """The Gerris program of a case part: ``gerris2D`` or ``gerris3D``."""
    return f"gerris{dim(part)}D"


def _execute(part, params, files: list, case_dir: Path, timeout):
    """Run the rendered files in turn; returns (status, reason, metrics, series, wall)."""
    program = tool(part)
    if shutil.which(program) is None:
        return ("failed", f"Gerris not found on PATH: {program} (install with: apt-get "
                "install -y gerris)", {}, {}, 0.0)
    case_dir.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    for name, text in files:
        (case_dir / name).write_text(text)
    for name in (n for n, _ in files if n.endswith(".gfs")):
        log = case_dir / f"log.{Path(name).stem}"
        try:
            with log.open("w") as fh:
                rc = subprocess.run([program, name], cwd=case_dir, stdout=fh,
                                    stderr=subprocess.STDOUT, timeout=timeout).returncode
        except subprocess.TimeoutExpired:
            rc = "timeout"
        if rc:
            return "failed", f"{program} {name} exited with {rc}; last lines of {log.name}:\n" \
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


def run_gerris(case, params, level: int, out_dir: Path, argv=None, timeout=None,
               extra: dict | None = None, estimate: dict | None = None) -> dict:
    """Run one case in Gerris at refinement ``level``; returns the result (also on disk)."""
    part = SOLVER.module(case)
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
        SOLVER.check(case, {"metrics": metrics, "status": status}), argv, level=level,
        cells_across=part.cells_across(params, level), t_end=params.t_end, wall_s=wall,
        series=series, gerris=version, input_key=input_key(files, version),
        post_key=SOLVER.post_key(case), case_dir="case", cells=SOLVER.cells(case, level),
        **(extra or {}))
    write_json(out_dir / "result.json", with_estimate(result, estimate))
    return result


# cost ratio of one more level in 2D: 4x the cells, dt ~ h^1.5 (capillary); twice that in 3D
GERRIS_PER_LEVEL = 11.0
SECONDS_PER_CELL_STEP = 4.0e-6  # rough, without a committed run to scale from


class Gerris(GridSolver):
    name, label, part = "gerris", "Gerris", "gerris"
    refs_command = "gerris-refs"
    rank = 1  # the second grid solver: the cross-check of interFoam
    size, size_range, result_size, summary_sizes = "level", (3, 12), "level", "levels"
    readers = (__name__, "validation.gerris.read")
    command = "make gerris-refs  (python -m validation gerris-refs)"
    colour = "tab:purple"
    expected_order = (1.0, "finite volumes of second order for smooth fields, geometric "
                           "VOF with height-function curvature at the interface; about "
                           "first order for interface metrics once the capillary time "
                           "step is resolved (Popinet 2009)")
    describes = "quadtree VOF, height-function curvature, balanced-force surface tension"

    def version(self) -> str:
        return gerris_version()

    def missing(self) -> str:
        return "" if shutil.which(TOOL) else \
            f"Gerris not found on PATH: {TOOL} (install with: apt-get install -y gerris)"

    def sizes(self, case, quick: bool) -> tuple:
        levels = tuple(self.module(case).LEVELS)
        levels = tuple(sorted(levels)[:1]) if quick else levels
        return levels, max(levels)

    def default_size(self, case):
        return self.module(case).LEVELS[0]

    def size_fields(self, job) -> dict:
        return {"level": int(job.size)}

    def size_label(self, job) -> str:
        return f"level {int(job.size)}"

    def input_key(self, case, params, size) -> str:
        return input_key(render(case, self.module(case), params, int(size)), gerris_version())

    def run_one(self, case, params, size, out, estimate=None, argv=None) -> dict:
        return run_gerris(case, params, int(size), out, argv=argv, estimate=estimate)

    def reread(self, case, params, result: dict, case_dir) -> dict:
        part = self.module(case)
        series = part.gerris_series(params, case_dir)
        metrics, notes = split_metrics(part.gerris_metrics(params, series, case_dir))
        return dict(result, metrics=metrics, metric_notes=notes, series=series)

    def cells(self, case, level: int) -> int:
        """The cells of a run at ``level``: 2^(level dim) in each of the case's boxes."""
        part = self.module(case)
        return math.prod(getattr(part, "BOXES", (1,))) * (2 ** dim(part))**level

    def estimate(self, case, params, job) -> dict:
        """Its 2^(level dim) cells a box, and seconds scaled from the committed run of the
        same case nearest in level (measured in 2D: each level costs about 11 times the
        one below; in 3D twice that); without one, a rough rate per cell and 100 steps
        per level."""
        from validation.preflight import BASE_MEMORY, BYTES_PER_CELL, START_S

        level = int(job.size)
        cells = self.cells(case, level)
        refs = [r for r in self.committed_runs() if r["case"] == case.NAME and r.get("wall_s")]
        if refs:
            ref = min(refs, key=lambda r: abs(r["level"] - level))
            per_level = GERRIS_PER_LEVEL * 2 ** (dim(self.module(case)) - 2)
            wall = ref["wall_s"] * per_level ** (level - ref["level"]) * \
                params.t_end / ref["params"]["t_end"]
            source = "committed Gerris runs"
        else:
            wall = cells * 100 * level * SECONDS_PER_CELL_STEP
            source = "built-in defaults (rough)"
        return {"solver": self.name, "cells": cells, "steps": 0,
                "memory_bytes": BASE_MEMORY + cells * BYTES_PER_CELL,
                "wall_s": START_S + wall, "source": source}


SOLVER = Gerris()
