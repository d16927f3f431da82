"""The report's charts, drawn with matplotlib (Agg) and saved as PNG files."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import ListedColormap  # noqa: E402

from validation.report.analysis import CLASSES, across, by_method, error, pareto  # noqa: E402
from validation.solvers.registry import of  # noqa: E402

SCHEME_COLOURS = {"wcsph": "tab:blue", "muller": "tab:orange", "dfsph": "tab:red"}
CLASS_COLOURS = ("#4caf50", "#ffc107", "#e53935", "#9e9e9e")


def colour(runs: list) -> str:
    """The colour of a method's line: this suite's schemes by scheme, another solver by
    its own colour; a peer's dashed line (:func:`style`) tells it from ours."""
    r = runs[0]
    solver = of(r)
    return SCHEME_COLOURS.get(r["scheme"], solver.colour) if solver.family == "particles" \
        else solver.colour


def style(runs: list) -> str:
    """Markers and line of a method: solid for this suite's and the grid solvers, dashed
    for a peer SPH code."""
    solver = of(runs[0])
    return "s--" if solver.family == "particles" and not solver.own else "o-"


def _floats(values) -> np.ndarray:
    """A stored list as floats, null (a value a solver does not give) as NaN."""
    return np.asarray([np.nan if v is None else v for v in values], dtype=float)


def _save(fig, path):
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path.name


def convergence(runs: list, metric: str, path) -> str:
    fig, ax = plt.subplots(figsize=(5.2, 3.8))
    for m, rs in by_method(runs).items():
        n = [across(r) for r in rs]
        e = [error(r) for r in rs]
        ax.loglog(n, e, style(rs), color=colour(rs), label=m)
    ax.set_xlabel("resolution (particles or cells across the length scale)")
    ax.set_ylabel(metric)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    return _save(fig, path)


def accuracy_cost(runs: list, metric: str, path) -> str:
    fig, ax = plt.subplots(figsize=(5.2, 3.8))
    pts, cols = [], []
    for m, rs in by_method(runs).items():
        c = [max(r["wall_s"], 1e-3) for r in rs]
        e = [error(r) for r in rs]
        ax.loglog(c, e, style(rs), color=colour(rs), label=m)
        pts += list(zip(c, e, strict=True))
        cols += [m] * len(rs)
    front = sorted((pts[i] for i in pareto(pts)), key=lambda p: p[0])
    if front:
        fc, fe = zip(*front, strict=True)
        ax.step(fc, fe, where="post", color="k", lw=1, ls="--", label="Pareto front")
        ax.plot(fc, fe, "s", mfc="none", mec="k", ms=10)
    ax.set_xlabel("wall time [s]")
    ax.set_ylabel(metric)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    return _save(fig, path)


def series_plot(runs: list, name: str, ref, xlabel: str, ylabel: str, path,
                tscale: float = 1.0, yscale: float = 1.0) -> str:
    """The finest finished run of each method against a reference (x, y, label), or a
    list of them."""
    fig, ax = plt.subplots(figsize=(5.6, 3.8))
    refs = [] if ref is None else ref if isinstance(ref, list) else [ref]
    for (rx, ry, label), marker in zip(refs, ("k.", "kx", "k+"), strict=False):
        ax.plot(rx, ry, marker, ms=5, label=label)
    for m, rs in by_method(runs).items():
        done = [r for r in rs if name in r.get("series", {}) and r["status"] == "ok"]
        if done:
            r = done[-1]
            s = r["series"][name]
            t = np.asarray(s["t"], dtype=float) * tscale
            y = np.asarray([np.nan if v is None else v for v in s["y"]], float) * yscale
            ax.plot(t, y, "-", color=colour(rs), label=f"{m} ({across(r):.0f} across)")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    return _save(fig, path)


def stability_map(smap, axes: tuple, grid: np.ndarray, limit_curve, path) -> str:
    """``grid[i, j]`` = class index of run (x_i, y_j) of ``axes`` = (xs, ys); the limit
    drawn as a line."""
    xs, ys = np.asarray(axes[0]), np.asarray(axes[1])
    fig, ax = plt.subplots(figsize=(5.6, 4.2))
    ax.pcolormesh(_edges(xs), _edges(ys), grid.T, cmap=ListedColormap(CLASS_COLOURS),
                  vmin=-0.5, vmax=len(CLASSES) - 0.5, shading="flat")
    if limit_curve is not None:
        lx, ly, label = limit_curve
        ax.plot(lx, ly, "k--", lw=1.5, label=label)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlim(_edges(xs)[0], _edges(xs)[-1])
    ax.set_ylim(_edges(ys)[0], _edges(ys)[-1])
    ax.set_xlabel(smap.label(smap.x[0]))
    ax.set_ylabel(smap.label(smap.y[0]))
    handles = [plt.Rectangle((0, 0), 1, 1, color=c) for c in CLASS_COLOURS]
    ax.legend(handles + ax.get_legend_handles_labels()[0],
              list(CLASSES) + ax.get_legend_handles_labels()[1], fontsize=7,
              loc="upper right")
    ax.set_title(smap.title, fontsize=9)
    return _save(fig, path)


def _edges(v):
    lv = np.log(v)
    mid = 0.5 * (lv[1:] + lv[:-1])
    return np.exp(np.concatenate([[2 * lv[0] - mid[0]], mid, [2 * lv[-1] - mid[-1]]]))



def profile_plot(runs: list, names: list, exact, xlabel: str, ylabel: str, path,
                 transpose: bool = False, vlim: tuple | None = None) -> str:
    """The finest finished run of each method: profiles ``names`` (each {"t", "coord",
    "value"}) as points, with ``exact(name, t, coord)`` as lines. ``transpose`` puts the
    coordinate on the vertical axis (a depth profile); ``vlim`` bounds the value axis, and
    a method whose values leave it says how far in the legend."""
    fig, ax = plt.subplots(figsize=(5.6, 4.0))
    markers = "os^vD<>"
    drawn_exact = set()
    for m, rs in by_method(runs).items():
        done = [r for r in rs if r.get("profiles") and r["status"] == "ok"]
        if not done:
            continue
        r = done[-1]
        peak = max((float(np.nanmax(np.abs(values), initial=0.0)) for n in names
                    if n in r["profiles"] and (values := _floats(r["profiles"][n]["value"]))
                    .size), default=0.0)
        label = f"{m} ({across(r):.0f} across)"
        if vlim and peak > vlim[1]:
            label += f", up to {peak:.3g}: off scale"
        for k, name in enumerate(names):
            prof = r["profiles"].get(name)
            if not prof:
                continue
            c, v = _floats(prof["coord"]), _floats(prof["value"])
            xy = (v, c) if transpose else (c, v)
            ax.plot(*xy, markers[k % len(markers)], ms=3, mfc="none", color=colour(rs),
                    label=label if k == 0 else None)
            if name not in drawn_exact:
                cc = np.linspace(0, max(1.0, float(c.max())), 200)
                ex = exact(name, prof["t"], cc)
                ax.plot(*((ex, cc) if transpose else (cc, ex)), "k-", lw=0.8,
                        label="exact" if not drawn_exact else None)
                drawn_exact.add(name)
    if vlim:
        (ax.set_xlim if transpose else ax.set_ylim)(*vlim)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    return _save(fig, path)
