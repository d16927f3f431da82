"""Gerris set-up of the lid-driven cavity: one box of side L, one phase, no-slip walls
(``BcDirichlet`` U = V = 0) with U on the lid. The velocities at Ghia's centreline points
come from an ``OutputLocation`` probe every SAMPLE_EVERY (Gerris interpolates its cell
field there), the primary vortex from the VTK field at the end.
"""

from __future__ import annotations

import numpy as np

from validation.gerris.read import location, points, read_vtk

from . import ghia
from .foam import GATES as FOAM_GATES

LEVELS = (4, 5, 6)  # levels of make validate: 16, 32 and 64 cells across L
TEMPLATE = "lid_driven_cavity.gfs.j2"


def cells_across(p, level: int) -> float:
    return 2**level


def _points(p) -> np.ndarray:
    """Ghia's points, u's on x = L/2 then v's on y = L/2, in the case's coordinates."""
    ref = ghia.centrelines(p.Re)
    ys, xs = ref["u"][0] * p.L, ref["v"][0] * p.L
    return np.vstack([np.column_stack([np.full(ys.size, 0.5 * p.L), ys]),
                      np.column_stack([xs, np.full(xs.size, 0.5 * p.L)])])


def gerris_files(p, level: int) -> list:
    from cases.lid_driven_cavity import SAMPLE_EVERY

    return [(TEMPLATE, "lid_driven_cavity.gfs",
             dict(title="The lid-driven cavity of Ghia et al. (1982)", length=p.L,
                  speed=p.U, nu=p.nu, t_end=p.t_end, dt_out=SAMPLE_EVERY * p.L / p.U)),
            points("centrelines.points", _points(p) - 0.5 * p.L)]


def gerris_series(p, case_dir) -> dict:
    """The centreline series in the particle solvers' form: u at the u points, v at the
    v points, per output time (the probe's rows in the points' order)."""
    times, tables = location(case_dir / "centrelines")
    n = len(ghia.centrelines(p.Re)["u"][0])
    return {"centrelines": {"t": times, "y": [np.concatenate([tab["U"][:n], tab["V"][n:]])
                                              .tolist() for tab in tables]}}


def gerris_metrics(p, series: dict, case_dir) -> dict:
    from cases.lid_driven_cavity import score_series, vortex_metrics
    from cases.lid_driven_cavity.sampling import cell_sampler

    field = read_vtk(case_dir / "end.vtk")
    xy = field["xy"] + 0.5 * p.L
    out = score_series(p, series)
    out.update(vortex_metrics(p, cell_sampler(xy, np.stack([field["U"], field["V"]], 1),
                                              p.L, p.U)))
    return out


GATES = FOAM_GATES  # Ghia's profiles and vortex, as for interFoam
