"""Ghia, Ghia & Shin (1982): the steady lid-driven cavity on a 129 x 129 grid. Table I
gives u along the vertical centreline x = L/2, Table II v along the horizontal
centreline y = L/2, Table V the primary vortex's centre, at Re = 100, 400 and 1000; in
units of L and U, the lid at y = L moving in +x."""

from __future__ import annotations

import io
from functools import cache
from pathlib import Path

import numpy as np

from validation.params import InputError

HERE = Path(__file__).resolve().parent
U_TABLE = HERE / "ghia_1982_cavity_u_vertical_centreline.csv"
V_TABLE = HERE / "ghia_1982_cavity_v_horizontal_centreline.csv"
VORTEX_TABLE = HERE / "ghia_1982_cavity_primary_vortex.csv"
TABLES = (U_TABLE, V_TABLE, VORTEX_TABLE)


@cache
def _table(path: Path) -> np.ndarray:
    """The table's columns by the names of its first line after the source lines (#)."""
    lines = [line for line in path.read_text().splitlines() if not line.startswith("#")]
    return np.genfromtxt(io.StringIO("\n".join(lines)), delimiter=",", names=True)


def tabulated(Re: float) -> tuple:
    """The Reynolds number of the tables closest to ``Re``, and whether it is ``Re``."""
    known = [int(r) for r in _table(VORTEX_TABLE)["Re"]]
    best = min(known, key=lambda r: abs(r - Re))
    return best, abs(best - Re) <= 1e-9 * Re


def centrelines(Re: float) -> dict:
    """{"u": (y, u), "v": (x, v)}: Ghia's centreline values at ``Re`` (one of 100, 400,
    1000), the points on the walls left out (there the wall's velocity is imposed), in
    increasing coordinate."""
    re, exact = tabulated(Re)
    if not exact:
        raise InputError(f"Re must be one of Ghia et al.'s (1982) 100, 400, 1000, got {Re:g}")
    out = {}
    for key, path, coord in (("u", U_TABLE, "y"), ("v", V_TABLE, "x")):
        t = _table(path)
        c, val = t[coord], t[f"{key}_Re{re}"]
        inside = (c > 0.0) & (c < 1.0)
        order = np.argsort(c[inside])
        out[key] = (c[inside][order], val[inside][order])
    return out


def primary_vortex(Re: float) -> tuple:
    """(x, y, psi) of the primary vortex's centre at ``Re``, in L and U L."""
    re, exact = tabulated(Re)
    if not exact:
        raise InputError(f"Re must be one of Ghia et al.'s (1982) 100, 400, 1000, got {Re:g}")
    t = _table(VORTEX_TABLE)
    row = t[t["Re"] == re][0]
    return float(row["x"]), float(row["y"]), float(row["psi_min"])
