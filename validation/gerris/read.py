"""Readers of Gerris's outputs, for the cases' Gerris set-ups: ``OutputScalarSum`` and
``OutputScalarStats`` files, ``OutputLocation`` probe tables and VTK fields, and the point
lists that ``OutputLocation`` probes read."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

SUM_LINE = re.compile(r"time:\s*(\S+)\s+sum:\s*(\S+)")


def points(name: str, xy) -> tuple:
    """An entry of ``gerris_files``: the list of points ``name`` that an
    ``OutputLocation`` probe reads (Gerris's coordinates, one "x y z" per line, z = 0 for
    points given as (x, y))."""
    return str(Path(__file__).with_name("points.j2")), name, {"points": list(xy)}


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
