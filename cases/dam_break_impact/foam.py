"""interFoam set-up of the Lobovsky et al. (2014) dam break: the tank and column of the
SPH case, water under air, and the gauge pressure ``p`` probed at sensor P1 (in the
wall cell at the sensor's height) at every time step, each at most 0.005 sqrt(H / g)."""

from __future__ import annotations

import math

from validation.foam.read import series as read_series
from validation.foam.spec import FoamSpec
from validation.foam.tank import tank_spec

CELLS = (10, 20, 40)  # meshes of make validate, cells across H


def foam_spec(p, cells: int) -> FoamSpec:
    """``cells`` across the column height H."""
    h = p.H / cells
    length = round(p.tank_length / h) * h
    sensor = (length - 0.5 * h, max(p.sensor_z, 0.5 * h))
    spec = tank_spec("dam_break_impact", p.rho0, p.g, length, 2 * p.H, (p.width, p.H), h,
                     p.t_end, 0.005 * math.sqrt(p.H / p.g), dict(sensor=sensor))
    return spec


def foam_series(p, spec: FoamSpec, case_dir) -> dict:
    data = read_series(case_dir, "sensor", "p")
    return {"p1": {"t": data[:, 0].tolist(), "y": data[:, 1].tolist()}}


def foam_metrics(p, spec: FoamSpec, case_dir, series: dict) -> dict:
    from cases.dam_break_impact import score_series

    return score_series(p, series)


def _gates():
    from cases.dam_break_impact import GATES as SPH_GATES

    return [g.for_grid_solver() for g in SPH_GATES if g.engineering]


GATES = _gates()
