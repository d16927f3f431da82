"""The SPHERIC Test 2 page: every gauge's height and every sensor's pressure of each
method against the experiment (Kleefsman et al. 2005), and the particles in 3D at the
times of the experiment's photographs, 0.4 s and 0.56 s (rendered off-screen)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from validation.report import plots as P

PHOTOGRAPHS = (0.4, 0.56)  # s: the experiment's photographs of the surge at the box
VIEW = [(5.2, -2.6, 2.6), (1.5, 0.5, 0.2), (0.0, 0.0, 1.0)]  # camera, focus, up


def plots(runs: list, folder) -> list:
    from cases.spheric_dam_break_3d import GAUGE_NAMES, SENSOR_NAMES, reference

    ref = reference()
    out = [P.series_plot(runs, g, (*ref[g], "Kleefsman et al. (2005)"), "t (s)",
                         f"{g}: water column height (m)",
                         Path(folder) / f"spheric_dam_break_3d_{g}.png")
           for g in GAUGE_NAMES]
    out += [P.series_plot(runs, s, (*ref[s], "Kleefsman et al. (2005)"), "t (s)",
                          f"{s}: pressure (Pa)", Path(folder) / f"spheric_dam_break_3d_{s}.png")
            for s in SENSOR_NAMES]
    picture = snapshots_3d(runs, Path(folder))
    return out + ([picture] if picture else [])


def _frames(run: dict):
    from sph.output import read_pvd

    try:
        return read_pvd(Path(run["out"]) / run.get("snapshots", "snapshots.pvd"))
    except (OSError, SyntaxError, ValueError, TypeError, KeyError):
        return []


def _chosen(runs: list) -> list:
    """The finest run of each of this suite's plain schemes (one that finished where there
    is one) whose snapshots reach the later photograph's time."""
    from validation.report.analysis import by_method
    from validation.report.snapshots import finest_run
    from validation.solvers.registry import of

    def reaches(run):
        frames = _frames(run)
        return bool(frames) and frames[-1][0] >= PHOTOGRAPHS[-1] - 0.05

    chosen = [finest_run(runs, m, reaches) for m, rs in by_method(runs).items()
              if of(rs[0]).own and "+" not in m]
    return [r for r in chosen if r is not None]


def snapshots_3d(runs: list, folder: Path) -> str | None:
    """One row per scheme, one column per photograph's time: the fluid particles
    coloured by speed, the box and the tank's floor drawn."""
    import meshio
    import pyvista as pv

    from cases.spheric_dam_break_3d import scene

    chosen = _chosen(runs)
    if not chosen:
        return None
    pv.OFF_SCREEN = True
    shape = (len(chosen), len(PHOTOGRAPHS))
    plotter = pv.Plotter(off_screen=True, shape=shape, window_size=(560 * shape[1],
                                                                      380 * shape[0]))
    (bx0, by0, bz0), (bx1, by1, bz1) = scene.BOX
    for row, run in enumerate(chosen):
        frames = _frames(run)
        for col, t in enumerate(PHOTOGRAPHS):
            t_hit, path = min(frames, key=lambda f: abs(f[0] - t))
            mesh = meshio.read(path)
            fluid = mesh.point_data["kind"] == 0
            cloud = pv.PolyData(np.asarray(mesh.points[fluid], float))
            cloud["speed (m/s)"] = np.linalg.norm(mesh.point_data["velocity"][fluid], axis=1)
            plotter.subplot(row, col)
            plotter.add_mesh(cloud, scalars="speed (m/s)", clim=(0.0, 4.0), cmap="viridis",
                             render_points_as_spheres=True, point_size=4)
            plotter.add_mesh(pv.Box((bx0, bx1, by0, by1, bz0, bz1)), color="tan")
            plotter.add_mesh(pv.Box((0, scene.TANK[0], 0, scene.TANK[1], 0, scene.TANK[2])),
                             style="wireframe", color="grey")
            dx = run["params"]["dx"]
            plotter.add_text(f"{run['scheme']}, dx = {dx:g} m, t = {t_hit:.3g} s "
                             f"(photograph {t:g} s)", font_size=9)
            plotter.camera_position = VIEW
    path = folder / "spheric_dam_break_3d_snapshots.png"
    plotter.screenshot(str(path))
    plotter.close()
    return path.name


def findings(runs: list) -> list:
    """The impact time and the reservoir gauge's error of each method's finest finished
    run."""
    from validation.report.analysis import by_method

    out = []
    for m, rs in by_method(runs).items():
        done = [r for r in rs if r.get("status") == "ok"]
        if not done:
            continue
        metrics = done[-1]["metrics"]
        h4 = metrics.get("h4_error", math.nan)
        imp = metrics.get("p1_impact_time_error", math.nan)
        out.append(f"{m}: H4 off the experiment by {100 * h4:.2g}% of the depth on average "
                   f"over the first 2 s, the impact at P1 {100 * imp:.2g}% off its measured "
                   "time.")
    return out
