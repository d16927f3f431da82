"""The lid-driven cavity's page: the centreline profiles of every method at the end of
its run against Ghia et al.'s (1982) tables, and what the finest runs find."""

from __future__ import annotations

import math

import numpy as np

from validation.report import plots as P
from validation.report.analysis import finest_finished, number
from validation.verdict import across

from . import ghia


def plots(runs: list, folder) -> list:
    """The runs' centreline profiles against Ghia's at the runs' Re, named by their case
    (a parameter set's page has its own)."""
    name, ref = runs[0]["case"], ghia.centrelines(runs[0]["params"]["Re"])

    def table(name, t, coord):
        c, value = ref["u" if name == "u_centre" else "v"]
        return np.interp(coord, np.concatenate([[0.0], c, [1.0]]),
                         np.concatenate([[0.0], value, [1.0 if name == "u_centre" else 0.0]]))

    return [P.profile_plot(runs, ["u_centre"], table, "u / U (x = L/2)", "y / L",
                           folder / f"{name}_u.png", transpose=True,
                           vlim=(-0.5, 1.1)),
            P.profile_plot(runs, ["v_centre"], table, "x / L", "v / U (y = L/2)",
                           folder / f"{name}_v.png", vlim=(-0.6, 0.4))]


def findings(runs: list) -> list:
    """The profile error and the vortex's centre of each method's finest finished run."""
    finest = finest_finished(runs, "vortex_error")
    out = []
    for (solver, scheme), r in sorted(finest.items()):
        m = r["metrics"]
        error = number(m.get("profile_error"))
        profile = f"the centrelines within {error:.2g} U of Ghia's" if math.isfinite(error) \
            else "not steady by the time cap"
        out.append(f"{solver} {scheme} at {across(r):.0f} across L: "
                   f"{profile}; the primary vortex {m['vortex_error']:.2g} L from Ghia's "
                   f"centre.")
    return out
