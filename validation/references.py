"""Experimental and published tables, each in the folder of the case that uses it, copied
from their source with their header lines (the citation)."""

from __future__ import annotations

from pathlib import Path

import numpy as np


def load_table(path: Path) -> tuple[dict[str, np.ndarray], list[str]]:
    """Columns of the table at ``path`` by header name, and its '#' header lines."""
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


def source_of(path: Path) -> str:
    """The 'Source:' header line of the table at ``path``."""
    _, header = load_table(path)
    return next((h for h in header if h.startswith("Source:")),
                header[0] if header else path.stem)
