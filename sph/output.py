"""Snapshots as VTU files plus a PVD time series (ParaView), written with meshio.

Point data: ``velocity``, ``density``, ``pressure``, ``mass``, ``kind`` (0 fluid, 1 wall) and
``id`` (the particle's index in the set-up; the simulation reorders particles by cell).
2D points are padded with z = 0. Every file is written to a temporary name and renamed,
so a half-written file never passes for a finished one.
"""

from __future__ import annotations

import csv
import os
from pathlib import Path
from xml.sax.saxutils import quoteattr

import meshio
import numpy as np


def atomic_write_text(path: Path, text: str) -> None:
    path = Path(path)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


def _pad3(a: np.ndarray) -> np.ndarray:
    if a.shape[1] == 3:
        return a
    return np.hstack([a, np.zeros((len(a), 3 - a.shape[1]))])


def write_vtu(path: Path, x, v, rho, p, m, kind, ids=None) -> None:
    path = Path(path)
    n = len(x)
    extra = {} if ids is None else {"id": np.asarray(ids, dtype=np.int64)}
    mesh = meshio.Mesh(
        points=_pad3(np.asarray(x)),
        cells=[("vertex", np.arange(n, dtype=np.int64).reshape(-1, 1))],
        point_data={
            "velocity": _pad3(np.asarray(v)),
            "density": np.asarray(rho),
            "pressure": np.asarray(p),
            "mass": np.asarray(m),
            "kind": np.asarray(kind, dtype=np.int32),
            **extra,
        },
    )
    tmp = path.with_name(f".{path.stem}.{os.getpid()}.tmp.vtu")
    meshio.write(tmp, mesh, file_format="vtu", binary=True)
    os.replace(tmp, path)


class SnapshotWriter:
    """Writes ``snap_NNNN.vtu`` files and keeps ``snapshots.pvd`` up to date."""

    def __init__(self, directory: Path, stem: str = "snapshots"):
        self.dir = Path(directory)
        self.dir.mkdir(parents=True, exist_ok=True)
        self.stem = stem
        self.entries: list[tuple[float, str]] = []

    def written_at(self, t: float) -> bool:
        return bool(self.entries) and abs(self.entries[-1][0] - t) <= 1e-12 * max(1.0, abs(t))

    def write(self, sim) -> None:
        if self.written_at(sim.t):
            return
        s = sim.state
        name = f"snap_{len(self.entries):04d}.vtu"
        write_vtu(self.dir / name, s.x, s.v, s.rho, s.p, s.m, s.kind, getattr(sim, "ids", None))
        self.entries.append((sim.t, name))
        self.write_pvd()

    def write_pvd(self) -> None:
        rows = "\n".join(
            f'    <DataSet timestep="{t:.12g}" group="" part="0" file={quoteattr(f)}/>'
            for t, f in self.entries
        )
        text = (
            '<?xml version="1.0"?>\n'
            '<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">\n'
            f"  <Collection>\n{rows}\n  </Collection>\n</VTKFile>\n"
        )
        atomic_write_text(self.dir / f"{self.stem}.pvd", text)


def write_log(path: Path, log: list, columns) -> None:
    """The run log (step, t, dt, limiter, kinetic energy, max density deviation) as CSV."""
    path = Path(path)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    with open(tmp, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(columns)
        for row in log:
            w.writerow([f"{v:.10g}" if isinstance(v, float) else v for v in row])
    os.replace(tmp, path)


def read_pvd(path: Path) -> list[tuple[float, Path]]:
    """(time, vtu path) pairs of a PVD file."""
    import xml.etree.ElementTree as ET

    path = Path(path)
    root = ET.parse(path).getroot()
    return [
        (float(e.get("timestep")), path.parent / e.get("file")) for e in root.iter("DataSet")
    ]
