"""Gerris set-up of SPHERIC Test 2 in three dimensions (``gerris3D``): four cubic boxes of
1 m along the tank, the tank's far wall at x = 3.22 m and the box on the floor as
embedded solids (Gerris's cut cells), water under air with the interFoam set-up's
densities and viscosities, free-slip walls, the roof open at 1 m as the experiment's.

Probed as interFoam is: the pressure half a cell off each sensor's face into the water,
and the water fraction T at every cell centre up each gauge's vertical line, whose sum
times the cell height is the gauge's wet length; every 5 ms, not at the experiment's
1 kHz: Gerris steps onto each output time, and at 1 ms its step is held there (measured
at level 5: 3.5 s a step over the first 0.1 s, three hours to the end), while the flow's
own step at that level is 2.5 to 5 ms. The impact time is read to within 2.5 ms, an
eighth of its gate (20 ms); the peak at P1, which lasts about 10 ms, is not gated. The
metrics and gates are those of every solver of the case.

Levels 3 and 4 run (24 s and 375 s on one core of the 2-core AMD EPYC, 640 and 910
steps to 3.2 s). Level 5 (17.6 cells over the depth, 131,000 cells less the solids) is
beyond any budget of this suite: its first 100 steps, to t = 0.345 s, took 4.6 s each;
at level 4 the whole run took 1.4 times the steps of level 3 and its mean step 1.3 times
its first 100's, which puts level 5 at about 1,300 steps of 6 s, two hours on one core,
against the 80 minutes of ``make validate FULL=1`` for every run of the suite.
"""

from __future__ import annotations

from validation.foam.spec import AIR, WATER_NU
from validation.gerris.read import location, points

LEVELS = (3, 4)  # 2^level cells per metre: 4.4 and 8.8 over the depth (level 5: above)
SAMPLE_S = 0.005  # s between the probes' outputs (see above)
BOXES = (4, 1, 1)  # boxes along x, y and z, each 1 m a side: a 3D domain, gerris3D


def cells_across(p, level: int) -> float:
    """Cells over the water's depth."""
    return 2**level * p.depth


def _gerris(point) -> tuple:
    return tuple(c - 0.5 for c in point)


def probe_points(p, level: int) -> dict:
    """{"sensors": [...], "gauges": [...]} in tank coordinates."""
    from cases.spheric_dam_break_3d import scene

    h = 1.0 / 2**level
    sensors = [(c[0] + 0.5 * h, c[1], c[2]) if axis == 0 else (c[0], c[1], c[2] + 0.5 * h)
               for c, axis in scene.sensors().values()]
    zs = [h * (k + 0.5) for k in range(2**level)]
    gauges = [(x, scene.GAUGE_Y, z) for x in scene.GAUGES.values() for z in zs]
    return {"sensors": sensors, "gauges": gauges}


def gerris_files(p, level: int) -> list:
    from cases.spheric_dam_break_3d import scene

    probes = probe_points(p, level)
    context = dict(boxes=BOXES[0], tank=scene.TANK, box=scene.BOX, water=scene.WATER[0][0],
                   depth=p.depth, rho=p.rho0, rho_air=AIR.rho, mu=p.rho0 * WATER_NU,
                   mu_air=AIR.rho * AIR.nu, g=p.g, t_end=p.t_end, every=SAMPLE_S,
                   probes=list(probes))
    files = [("tank3d.gfs.j2", "spheric.gfs", context)]
    files += [points(f"{name}.points", [_gerris(q) for q in pts])
              for name, pts in probes.items()]
    return files


def gerris_series(p, case_dir) -> dict:
    """{probe: {"t", "y"}}: P1-P8 in Pa, H1-H4 in m."""
    import numpy as np

    from cases.spheric_dam_break_3d import GAUGE_NAMES, SENSOR_NAMES

    times, sensors = location(case_dir / "sensors")
    out = {s: {"t": times, "y": [float(tab["P"][k]) for tab in sensors]}
           for k, s in enumerate(SENSOR_NAMES)}
    times, gauges = location(case_dir / "gauges")
    per = len(gauges[0]["T"]) // len(GAUGE_NAMES) if gauges else 0
    h = 1.0 / per if per else 0.0
    for k, g in enumerate(GAUGE_NAMES):
        wet = [float(np.clip(tab["T"][k * per:(k + 1) * per], 0.0, 1.0).sum() * h)
               for tab in gauges]
        out[g] = {"t": times, "y": wet}
    return out


def gerris_metrics(p, series: dict, case_dir) -> dict:
    from cases.spheric_dam_break_3d import score_series

    return score_series(p, series)


def _gates():
    from cases.spheric_dam_break_3d import GATES as SPH_GATES

    return [g.for_grid_solver() for g in SPH_GATES if g.engineering]


GATES = _gates()
