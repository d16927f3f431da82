"""interFoam set-up of the Martin & Moyce dam break: the tank and column of the SPH case
(6a x 4a, open at the top), water under air, free-slip walls as for every solver of the
case (see its description). The front is that of every solver
(:func:`cases.dam_break.band_front`): alpha is sampled along the floor band at each of its
heights and averaged over them; the residual height is the alpha = 0.5 crossing up the
back wall's first column; both sampled by a ``sets`` function object at the SPH probe
interval.
"""

from __future__ import annotations

import math

import numpy as np

from validation.foam.read import last_crossing, sampled_lines
from validation.foam.spec import FoamSpec
from validation.foam.tank import tank_spec

CELLS = (10, 20, 40)  # meshes of make validate, cells across a


def foam_spec(p, cells: int) -> FoamSpec:
    """``cells`` across the column width a."""
    h = p.a / cells
    from cases.dam_break import band_heights

    return tank_spec("dam_break", p.rho0, p.g, p.tank_length * p.a, 4 * p.a,
                     (p.a, 2 * p.a), h, p.t_end, 0.02 * math.sqrt(p.a / p.g),
                     dict(band=band_heights(p).tolist()), walls="slip")


def foam_series(p, spec: FoamSpec, case_dir) -> dict:
    from cases.dam_break import FRONT_ROWS, band_front

    rows = [sampled_lines(case_dir, "lines", f"floor{k}", "alpha.water")
            for k in range(FRONT_ROWS)]
    back = sampled_lines(case_dir, "lines", "back", "alpha.water")
    t = [s[0] for s in rows[0]]
    front = [band_front(samples[0][1], np.mean([a for _, _, a in samples], axis=0))
             for samples in zip(*rows, strict=True)]
    return {"front": {"t": t, "y": front},
            "height": {"t": [s[0] for s in back],
                       "y": [last_crossing(y, a) for _, y, a in back]}}


def foam_metrics(p, spec: FoamSpec, case_dir, series: dict) -> dict:
    from cases.dam_break import score_series

    return score_series(p, series)


def _same_as_sph(metric: str):
    from cases.dam_break import GATES

    return next(g for g in GATES if g.metric == metric and g.engineering).for_grid_solver()


GATES = [_same_as_sph("front_speed_error"), _same_as_sph("height_mean_error")]
