"""Experimental tables in ``validation/reference/``, copied with their header lines."""

from __future__ import annotations

from pathlib import Path

import numpy as np

REFERENCE_DIR = Path(__file__).resolve().parent / "reference"


def load_table(name) -> tuple[dict[str, np.ndarray], list[str]]:
    """Columns of ``name``.csv by header name, and its '#' header lines (the citation);
    ``name`` is a table of ``validation/reference`` or the path of a case's own."""
    path = name if isinstance(name, Path) else REFERENCE_DIR / f"{name}.csv"
    header, rows, columns = [], [], None
    for line in path.read_text().splitlines():
        if line.startswith("#"):
            header.append(line[1:].strip())
        elif columns is None:
            columns = [c.strip() for c in line.split(",")]
        elif line.strip():
            rows.append([float(v) for v in line.split(",")])
    data = np.array(rows)
    return {c: data[:, k] for k, c in enumerate(columns)}, header


def source_of(name: str) -> str:
    """The 'Source:' header line of a table."""
    _, header = load_table(name)
    return next((h for h in header if h.startswith("Source:")), header[0] if header else name)
