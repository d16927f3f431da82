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


def colour(runs: list):
    """The colour of a method's line: this suite's schemes by scheme, each named variant
    a darker shade of its scheme's, another solver by its own colour; a peer's dashed
    line (:func:`style`) tells it from ours."""
    from matplotlib.colors import to_rgb

    from sph.schemes import SCHEMES

    r = runs[0]
    solver = of(r)
    if solver.family != "particles":
        return solver.colour
    base = to_rgb(SCHEME_COLOURS.get(r["scheme"], solver.colour))
    variants = list(SCHEMES.get(r["scheme"]).variants) if r["scheme"] in SCHEMES else []
    k = variants.index(r["variant"]) if r.get("variant") in variants else 0
    shade = 1.0 - 0.55 * k / max(len(variants) - 1, 1)
    return tuple(c * shade for c in base)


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


FAMILIES = (("this suite's SPH", lambda s: s.own),
            ("grid solvers", lambda s: s.family == "grid"),
            ("peer SPH codes", lambda s: s.family == "particles" and not s.own))


def panels(runs: list) -> list:
    """[(family, {method: runs})]: this suite's schemes, the grid solvers and the peer
    codes, each family with runs a panel of the small multiples."""
    groups = by_method(runs)
    out = [(label, {m: rs for m, rs in groups.items() if test(of(rs[0]))})
           for label, test in FAMILIES]
    return [(label, fam) for label, fam in out if fam] or [("", {})]


def _multiples(n: int, height: float = 3.6):
    fig, axes = plt.subplots(1, n, figsize=(4.4 * n, height), sharex=True, sharey=True,
                             squeeze=False)
    return fig, axes[0]


def _labelled(axes, groups: list, xlabel: str, ylabel: str) -> None:
    """Each panel of the small multiples titled by its family, labelled, gridded and
    with its legend; the shared value axis labelled once."""
    for ax, (family, _) in zip(axes, groups, strict=True):
        ax.set_title(family, fontsize=9)
        ax.set_xlabel(xlabel)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    axes[0].set_ylabel(ylabel)


def _window(refs: list, band) -> tuple | None:
    """The value range a comparison shows: the references' and the band's, widened by
    half their span each way, so that a method's spike does not hide the reference."""
    parts = [np.asarray(ry, float) for _, ry, _ in refs]
    if band:
        parts.append(np.asarray(band[:2], float))
    values = np.concatenate(parts) if parts else np.zeros(0)
    values = values[np.isfinite(values)]
    if not values.size:
        return None
    lo, hi = float(values.min()), float(values.max())
    pad = 0.5 * (hi - lo) or 0.1 * max(abs(hi), 1e-12)
    return lo - pad, hi + pad


def series_plot(runs: list, name: str, ref, xlabel: str, ylabel: str, path,
                tscale: float = 1.0, yscale: float = 1.0, band=None) -> str:
    """Small multiples, one panel per family of methods (:func:`panels`) on shared
    axes: the finest finished run of each method against a reference (x, y, label), or a
    list of them, and the experiment's scatter band (low, high, label) shaded where
    there is one. The value axis is :func:`_window`; a method that leaves it says by
    how far in its label."""
    refs = [] if ref is None else ref if isinstance(ref, list) else [ref]
    window = _window(refs, band)
    groups = panels(runs)
    fig, axes = _multiples(len(groups))
    for ax, (_, methods) in zip(axes, groups, strict=True):
        if band:
            ax.axhspan(band[0], band[1], color="0.85", label=band[2])
        for (rx, ry, label), marker in zip(refs, ("k.", "kx", "k+"), strict=False):
            ax.plot(rx, ry, marker, ms=4, label=label)
        for m, rs in methods.items():
            done = [r for r in rs if name in r.get("series", {}) and r["status"] == "ok"]
            if done:
                r = done[-1]
                t = _floats(r["series"][name]["t"]) * tscale
                y = _floats(r["series"][name]["y"]) * yscale
                ax.plot(t, y, style(rs)[1:], color=colour(rs), lw=1,
                        label=_off_scale(f"{m} ({across(r):.0f} across)", y, window))
    _labelled(axes, groups, xlabel, ylabel)
    if window:
        axes[0].set_ylim(*window)
    return _save(fig, path)


def _off_scale(label: str, y: np.ndarray, window) -> str:
    if window is None or not np.isfinite(y).any():
        return label
    low, high = float(np.nanmin(y)), float(np.nanmax(y))
    if high > window[1]:
        return f"{label}, up to {high:.3g}: off scale"
    return f"{label}, down to {low:.3g}: off scale" if low < window[0] else label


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
    """Small multiples, one panel per family of methods (:func:`panels`) on shared
    axes: the finest finished run of each method, its profiles ``names`` (each {"t",
    "coord", "value"}) as points, with ``exact(name, t, coord)`` as lines. ``transpose``
    puts the coordinate on the vertical axis (a depth profile); ``vlim`` bounds the value
    axis, and a method whose values leave it says how far in the legend."""
    groups = panels(runs)
    fig, axes = _multiples(len(groups), 4.0)
    for ax, (_, methods) in zip(axes, groups, strict=True):
        drawn = set()
        for m, rs in methods.items():
            done = [r for r in rs if r.get("profiles") and r["status"] == "ok"]
            if done:
                drawn |= _profiles(ax, done[-1], m, rs, names, exact, transpose, vlim, drawn)
    _labelled(axes, groups, xlabel, ylabel)
    if vlim:
        (axes[0].set_xlim if transpose else axes[0].set_ylim)(*vlim)
    return _save(fig, path)


def _profiles(ax, r, m, rs, names, exact, transpose, vlim, drawn) -> set:
    """One run's profiles on ``ax`` (the exact ones once per panel); the names drawn."""
    markers = "os^vD<>"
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
        ax.plot(*((v, c) if transpose else (c, v)), markers[k % len(markers)], ms=3,
                mfc="none", color=colour(rs), label=label if k == 0 else None)
        if name not in drawn:
            cc = np.linspace(0, max(1.0, float(c.max())), 200)
            ex = exact(name, prof["t"], cc)
            ax.plot(*((ex, cc) if transpose else (cc, ex)), "k-", lw=0.8,
                    label="exact" if not drawn else None)
            drawn = drawn | {name}
    return drawn


MATRIX_FILL = {"pass": "#b7e1b7", "known": "#f9d48b", "fail": "#f09a9a", "peer": "#e3efe3",
               "peerfail": "#f1e3e3", "": "#ffffff", "none": "#eeeeee"}


def verdict_matrix(matrix: dict, path) -> str:
    """The verdict matrix (:func:`validation.report.analysis.verdict_matrix`) as a
    picture: a cell per case and method, filled by its verdict, with the main error."""
    methods, rows = matrix["methods"], matrix["rows"]
    fig, ax = plt.subplots(figsize=(1.0 + 0.78 * len(methods), 1.6 + 0.55 * len(rows)))
    for i, row in enumerate(rows):
        for j, c in enumerate(row["cells"]):
            ax.add_patch(plt.Rectangle((j, i), 1, 1, facecolor=MATRIX_FILL[c["cls"]],
                                       edgecolor="white", linewidth=2))
            value = "" if c["verdict"] == "not run" else \
                ("—" if c["error"] != c["error"] else f"{c['error']:.2g}")
            ax.text(j + 0.5, i + 0.38, value, ha="center", va="center", fontsize=7)
            ax.text(j + 0.5, i + 0.7, c["short"], ha="center", va="center",
                    fontsize=6, color="#444")
    ax.set_xlim(0, len(methods))
    ax.set_ylim(len(rows), 0)
    ax.set_xticks(np.arange(len(methods)) + 0.5, methods, rotation=60, ha="right",
                  fontsize=7)
    ax.set_yticks(np.arange(len(rows)) + 0.5,
                  [f"{r['case']}\n({r['metric']})" for r in rows], fontsize=7)
    ax.tick_params(length=0)
    for side in ax.spines.values():
        side.set_visible(False)
    ax.set_title("Each case against each method at its gate resolution: main error and "
                 "verdict", fontsize=8)
    return _save(fig, path)
