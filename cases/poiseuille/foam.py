"""interFoam set-up of the Poiseuille start-up: one phase (alpha = 1 everywhere) between
no-slip plates, ``cyclic`` along the flow, driven by an fvOptions momentum source.

Why a source and not gravity: interFoam solves for p_rgh = p - rho g.h, and with uniform
density a gravity along a ``cyclic`` channel is absorbed entirely into p_rgh, whose
periodicity then cancels it; the flow would never start. A ``vectorSemiImplicitSource``
of rho F per unit volume adds the force itself. The channel is one cell long, since the
flow is uniform along x.
"""

from __future__ import annotations

import math

import numpy as np

from cases.poiseuille.analytic import poiseuille_umax, poiseuille_velocity
from validation import metrics as M
from validation.case import Gate
from validation.foam.read import cell_fields, written_times
from validation.foam.spec import AIR, FoamSpec, Phase

WRITE_DT = 0.0025  # divides each profile time of the case (0.0225, 0.1125, 0.225, 1.0)

CELLS = (10, 20, 40)  # meshes of make validate, cells across L


def foam_spec(p, cells: int) -> FoamSpec:
    """``cells`` across the gap L."""
    h = p.L / cells
    return FoamSpec(
        case="poiseuille", lo=(0.0, 0.0), hi=(h, p.L), cells=(1, cells),
        patches=dict(left="cyclic", right="cyclic", bottom="wall", top="wall"),
        water=Phase(rho=p.rho0, nu=p.nu), air=AIR, sigma=0.0, g=(0.0, 0.0),
        t_end=p.t_end, write_interval=WRITE_DT, max_dt=WRITE_DT, alpha0=1.0,
        momentum_predictor=True, templates=(("fvOptions.j2", "constant/fvOptions"),),
        context=dict(force_density=p.rho0 * p.F),
    )


def foam_metrics(p, spec: FoamSpec, case_dir, series: dict) -> dict:
    from cases.poiseuille import TIMES

    umax = poiseuille_umax(p.F, p.nu, p.L)
    times = written_times(case_dir)
    out = {}
    for t in TIMES:
        if t <= p.t_end:
            f = cell_fields(case_dir, min(times, key=lambda s: abs(s - t)))
            exact = poiseuille_velocity(f.xy[:, 1], f.t, p.F, p.nu, p.L)
            out[f"u_l2_t{t:g}"] = M.rel_l2(f["U"][:, 0], exact, umax)
    f = cell_fields(case_dir)
    steady = poiseuille_velocity(f.xy[:, 1], math.inf, p.F, p.nu, p.L)
    out["u_l2_steady"] = M.rel_l2(f["U"][:, 0], steady, umax)
    out["v_max_cross"] = float(np.abs(f["U"][:, 1]).max() / umax)
    return out


def foam_profiles(p, spec: FoamSpec, case_dir) -> dict:
    """u / u_max against y / L at the written times nearest the case's profile times."""
    from cases.poiseuille import TIMES

    umax = poiseuille_umax(p.F, p.nu, p.L)
    times = written_times(case_dir)
    out = {}
    for t in [t for t in TIMES if t <= p.t_end] + [p.t_end]:
        f = cell_fields(case_dir, min(times, key=lambda s: abs(s - t)))
        order = np.argsort(f.xy[:, 1])
        out[f"u_t{t:g}"] = {"t": f.t, "coord": (f.xy[order, 1] / p.L).tolist(),
                            "value": (f["U"][order, 0] / umax).tolist()}
    return out


GATES = [
    Gate("u_l2_steady", 0.02,
         "the same 2% of u_max as SPH: second-order finite volumes converge to the "
         "parabola as O(h^2)"),
]
