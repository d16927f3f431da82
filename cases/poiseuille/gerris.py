"""Gerris set-up of the Poiseuille start-up: one box of side L, periodic along the flow,
no-slip plates, one phase driven by a body-force ``Source`` of F. The profile u(y) is
read at the cell centres of a line across the gap by an ``OutputLocation`` probe every
``WRITE_DT`` (which divides each profile time), and scored with interFoam's metrics.
"""

from __future__ import annotations

import math

import numpy as np

from cases.poiseuille.analytic import poiseuille_umax, poiseuille_velocity
from validation import metrics as M
from validation.case import Gate
from validation.gerris.read import location, points

from .foam import WRITE_DT

LEVELS = (3, 4, 5)  # levels of make validate: 8, 16 and 32 cells across L
TEMPLATE = "poiseuille.gfs.j2"


def cells_across(p, level: int) -> float:
    return 2**level


def gerris_files(p, level: int) -> list:
    h = p.L / 2**level
    line = [(0.0, -0.5 * p.L + h * (j + 0.5)) for j in range(2**level)]
    return [(TEMPLATE, "poiseuille.gfs",
             dict(title="The Poiseuille start-up of Morris et al. (1997)", gap=p.L, nu=p.nu,
                  force=p.F, t_end=p.t_end, write_dt=WRITE_DT)),
            points("profile.points", line)]


def gerris_series(p, case_dir) -> dict:
    times, tables = location(case_dir / "profile")
    return {"profiles": {"t": times, "y": [(tab["y"] + 0.5 * p.L).tolist() for tab in tables],
                         "u": [tab["U"].tolist() for tab in tables],
                         "v": [tab["V"].tolist() for tab in tables]}}


def gerris_metrics(p, series: dict, case_dir) -> dict:
    from cases.poiseuille import TIMES

    umax = poiseuille_umax(p.F, p.nu, p.L)
    prof = series["profiles"]
    t = np.asarray(prof["t"])

    def error(when: float, exact_time: float) -> float:
        k = int(np.argmin(np.abs(t - when)))
        y, u = np.asarray(prof["y"][k]), np.asarray(prof["u"][k])
        return M.rel_l2(u, poiseuille_velocity(y, t[k] if exact_time is None else
                                               exact_time, p.F, p.nu, p.L), umax)

    out = {f"u_l2_t{s:g}": error(s, None) for s in TIMES if s <= p.t_end}
    out["u_l2_steady"] = error(p.t_end, math.inf)
    out["v_max_cross"] = float(np.abs(prof["v"][-1]).max() / umax)
    return out


GATES = [
    Gate("u_l2_steady", 0.02,
         "the same 2% of u_max as SPH and interFoam: a second-order finite-volume "
         "solution of this parabola errs by O(h^2)"),
]
