"""Reads interFoam results: fields through pyvista's ``OpenFOAMReader`` and time series
from the function objects' ``postProcessing/`` tables."""

from __future__ import annotations

import functools
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

SUMMARY = Path(__file__).resolve().parents[1] / "reference" / "interfoam"


@dataclass
class CellFields:
    """Cell centres (x, y), cell areas and the cell fields of one written time."""

    t: float
    xy: np.ndarray
    area: np.ndarray
    fields: dict

    def __getitem__(self, name):
        return self.fields[name]


def _reader(case_dir: Path):
    import pyvista as pv

    reader = pv.OpenFOAMReader(str(Path(case_dir) / "case.foam"))
    reader.disable_all_patch_arrays()
    reader.enable_patch_array("internalMesh")
    reader.cell_to_point_creation = False
    return reader


def written_times(case_dir: Path) -> list:
    return [float(t) for t in _reader(case_dir).time_values]


def cell_fields(case_dir: Path, t: float | None = None) -> CellFields:
    """The fields at written time ``t`` (the last one when None)."""
    reader = _reader(case_dir)
    times = list(reader.time_values)
    t = times[-1] if t is None else min(times, key=lambda s: abs(s - t))
    reader.set_active_time_value(t)
    mesh = reader.read()["internalMesh"]
    sizes = mesh.compute_cell_sizes(length=False, area=False, volume=True)
    zspan = float(mesh.bounds[5] - mesh.bounds[4])
    fields = {k: np.asarray(mesh.cell_data[k]) for k in mesh.cell_data.keys()}
    return CellFields(t=float(t), xy=np.asarray(mesh.cell_centers().points)[:, :2],
                      area=np.asarray(sizes.cell_data["Volume"]) / zspan, fields=fields)


def series(case_dir: Path, function: str, filename: str) -> np.ndarray:
    """The rows of ``postProcessing/<function>/<start>/<filename>`` over every restart
    folder, in time order, comments dropped (columns: time, then values)."""
    root = Path(case_dir) / "postProcessing" / function
    rows = []
    for start in sorted(root.iterdir(), key=lambda p: float(p.name)):
        path = start / filename
        if path.exists():
            text = path.read_text().replace("(", " ").replace(")", " ")
            data = np.loadtxt(text.splitlines(), comments="#", ndmin=2)
            rows.append(data)
    if not rows:
        raise FileNotFoundError(f"no {filename} under {root}")
    return np.concatenate(rows)


def sampled_lines(case_dir: Path, function: str, set_name: str, field: str) -> list:
    """[(t, coord, value)] of a ``sets`` function object written as raw tables."""
    root = Path(case_dir) / "postProcessing" / function
    out = []
    for folder in sorted(root.iterdir(), key=lambda p: float(p.name)):
        path = folder / f"{set_name}_{field}.xy"
        if path.exists():
            data = np.loadtxt(path, ndmin=2)
            out.append((float(folder.name), data[:, 0], data[:, 1]))
    return out


def last_crossing(coord, alpha, level: float = 0.5) -> float:
    """The largest coordinate where ``alpha`` falls through ``level`` (linear between
    samples): the far edge of the alpha = 0.5 contour along a sampled line."""
    coord, alpha = np.asarray(coord), np.asarray(alpha)
    wet = np.nonzero(alpha >= level)[0]
    if wet.size == 0:
        return float("nan")
    k = wet[-1]
    if k + 1 >= alpha.size:
        return float(coord[k])
    a0, a1 = alpha[k], alpha[k + 1]
    return float(coord[k] + (a0 - level) / (a0 - a1) * (coord[k + 1] - coord[k]))


@functools.cache
def grid_series(case: str) -> dict | None:
    """The probe series of the finest mesh in the committed interFoam summary of
    ``case`` (None when there is none, or that run did not finish)."""
    path = SUMMARY / f"{case}.json"
    if not path.exists():
        return None
    data = json.loads(path.read_text())
    finest = max(data["header"]["meshes"])
    run = next((r for r in data["runs"] if r["cells_across"] == finest), None)
    return run["series"] if run and run["status"] == "ok" else None
