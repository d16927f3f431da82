"""Snapshots for the case pages: the fluid particles of this suite's schemes coloured by
pressure at three times, with a grid solver's interface (interFoam's alpha = 0.5
contour) drawn on the same axes at the nearest time it wrote. Read from the runs' own
output (``snapshots.pvd`` and the grid solver's case folder), so a report built from a
committed summary shows SPH alone and says why."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from validation.report.analysis import across, by_method
from validation.report.plots import _save, plt
from validation.solvers.registry import grid_solvers, of

FRACTIONS = (1 / 3, 2 / 3, 1.0)
PERCENTILES = (2, 98)  # the colour scale: a few acoustic spikes do not set it


def robust_range(values) -> tuple:
    """The colour range of a snapshot: the ``PERCENTILES`` of its finite values, so
    that the few most extreme pressures (an impact's acoustic spike) saturate instead of
    flattening every other particle's colour."""
    finite = np.asarray(values, float)
    finite = finite[np.isfinite(finite)]
    if not finite.size:
        return None, None
    low, high = np.percentile(finite, PERCENTILES)
    return (float(low), float(high)) if high > low else (None, None)


def _sph_snapshot(run: dict, t: float):
    import meshio

    from sph.output import read_pvd

    frames = read_pvd(Path(run["out"]) / run.get("snapshots", "snapshots.pvd"))
    t_hit, path = min(frames, key=lambda f: abs(f[0] - t))
    mesh = meshio.read(path)
    fluid = mesh.point_data["kind"] == 0
    return t_hit, mesh.points[fluid, :2], mesh.point_data["pressure"][fluid]


def finest_run(runs: list, method: str, usable):
    """The finest finished run of ``method``; one that diverged stands in when none
    finished (its snapshots stop at the failure, and the title says so)."""
    rs = [r for r in by_method(runs).get(method, []) if usable(r)]
    ok = [r for r in rs if r.get("status") == "ok"]
    return (ok or rs or [None])[-1]


def _has_snapshots(r) -> bool:
    """Whether the run's snapshot series can be read: a damaged or half-written PVD file,
    or one that names a missing frame, counts as none."""
    from sph.output import read_pvd

    try:  # xml's ParseError is a SyntaxError
        frames = read_pvd(Path(r.get("out", "")) / r.get("snapshots", "snapshots.pvd"))
    except (OSError, SyntaxError, ValueError, TypeError):
        return False
    return bool(frames) and all(path.is_file() for _, path in frames)


def _has_case(r):
    return bool(r.get("case_dir")) and (Path(r.get("out", "")) / r["case_dir"]).is_dir()


def snapshot_figure(name: str, runs: list, folder: Path) -> dict | None:
    """{"png", "note"} for a free-surface case, or None."""
    from validation.case import get_case

    if not getattr(get_case(name), "FREE_SURFACE", False):
        return None
    groups = by_method(runs)
    sph = [(m, finest_run(runs, m, _has_snapshots)) for m, rs in groups.items()
           if of(rs[0]).own and "+" not in m]
    sph = [(m, r) for m, r in sph if r is not None]
    if not sph:
        return None
    case = get_case(name)  # a grid solver that draws interfaces and has a set-up here
    grid = next((s for s in grid_solvers() if hasattr(s, "interface") and s.expresses(case)),
                None)
    foam = grid and finest_run(runs, grid.method({}), _has_case)
    note = "" if foam or grid is None else (
        f"no {grid.label} case folder in these results (a committed summary holds no "
        "fields), so its interface is not drawn")
    t_end = sph[0][1]["t_end"]
    fig, axes = plt.subplots(len(sph), len(FRACTIONS), figsize=(4 * len(FRACTIONS),
                                                               3.4 * len(sph)), squeeze=False)
    for row, (m, r) in enumerate(sph):
        for col, frac in enumerate(FRACTIONS):
            ax = axes[row, col]
            t_hit, x, p = _sph_snapshot(r, frac * t_end)
            low, high = robust_range(p)
            sc = ax.scatter(x[:, 0], x[:, 1], c=p, s=2, cmap="viridis", linewidths=0,
                            vmin=low, vmax=high)
            title = f"{m} ({across(r):.0f} across), t = {t_hit:.4g} s"
            if r["status"] != "ok":
                title += f" [{r['status']} at t = {r.get('t_reached', t_hit):.3g}]"
            if foam:
                tf, xy, alpha = grid.interface(foam, t_hit)
                ax.tricontour(xy[:, 0], xy[:, 1], alpha, levels=[0.5], colors="red",
                              linewidths=1.0)
                title += (f"\n{grid.label} alpha = 0.5 (red), {across(foam):.0f} cells, "
                          f"t = {tf:.4g}")
            ax.set_title(title, fontsize=7)
            ax.set_aspect("equal")
            fig.colorbar(sc, ax=ax, shrink=0.8, extend="both",
                         label=f"p (Pa), percentiles {PERCENTILES[0]} to {PERCENTILES[1]}")
    return {"png": _save(fig, folder / f"{name}_snapshots.png"), "note": note,
            "percentiles": PERCENTILES}
