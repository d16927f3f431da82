"""``reports/bench.html``: the benchmark page, rendered from ``bench.json`` only."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from validation.report import _env
from validation.report.plots import _save, plt


def front_plot(rows: list, folder: Path) -> str | None:
    """Front Z = x / a against T = t sqrt(2 g / a): ours, PySPH, Martin & Moyce."""
    from cases.dam_break import FRONT_TABLE
    from validation.bench import scene
    from validation.references import load_table

    ref, _ = load_table(FRONT_TABLE)
    fig, ax = plt.subplots(figsize=(6, 4))
    factor = math.sqrt(2 * scene.G / scene.WIDTH)
    seen = set()
    for r in rows:
        if r["dx"] in seen:
            continue
        seen.add(r["dx"])
        for key, style, label in (("ours_series", "-", "wcsph"), ("pysph_series", "--", "PySPH")):
            s = r.get(key)
            if s:
                ax.plot(np.asarray(s["t"]) * factor, np.asarray(s["front"]) / scene.WIDTH, style,
                        label=f"{label}, dx = {r['dx']:g}")
    ax.plot(ref["T"], ref["Z"], "ko", label="Martin & Moyce (1952)")
    ax.set_xlabel("T = t sqrt(2g/a)")
    ax.set_ylabel("Z = x / a")
    ax.legend(fontsize=8)
    return _save(fig, folder / "bench_front.png")


def scaling_plot(scaling: dict, folder: Path) -> str | None:
    runs = [r for r in scaling["runs"] if "error" not in r]
    if not runs:
        return None
    fig, ax = plt.subplots(figsize=(5, 3.6))
    for dim, marker in ((2, "o-"), (3, "s")):
        rs = [r for r in runs if r["dim"] == dim]
        if rs:
            ax.loglog([r["particles"] for r in rs], [r["s_per_step"] for r in rs], marker,
                      label=f"{dim}D")
    ax.set_xlabel("particles N")
    ax.set_ylabel("seconds per step")
    ax.legend()
    return _save(fig, folder / "bench_scaling.png")


def phases_plot(ceiling: dict, folder: Path) -> str:
    fig, ax = plt.subplots(figsize=(6, 3.2))
    names = list(ceiling["by_threads"][0]["phases"])  # one order, so colours match
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for k, c in enumerate(ceiling["by_threads"]):
        left = 0.0
        for m, name in enumerate(names):
            v = c["phases"].get(name, 0.0) / c["steps"] * 1e3
            ax.barh(k, v, left=left, color=colours[m % len(colours)],
                    label=name if k == 0 else None)
            left += v
    ax.set_yticks(range(len(ceiling["by_threads"])),
                  [f"{c['threads']} thread(s)" for c in ceiling["by_threads"]])
    ax.set_xlabel("ms per step")
    ax.legend(fontsize=7, ncol=4)
    return _save(fig, folder / "bench_phases.png")


def roofline_plot(roof: dict, folder: Path) -> str:
    """The roofline min(F, I B) of each thread count against arithmetic intensity I
    (flops per byte), with each phase at its measured flop rate and each pair loop's own
    ceiling, the rate of a kernel of its shape, as a dashed bar at its intensity."""
    fig, ax = plt.subplots(figsize=(6, 4))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    intensity = np.geomspace(1e-2, 1e2, 200)
    for k, (t, phases) in enumerate(roof["phases"].items()):
        bw, rate = roof["bandwidth_bytes_per_s"][t], roof["flops_per_s"][t]
        ax.plot(intensity, np.minimum(rate, intensity * bw) / 1e9, "-", color=colours[k],
                label=f"roofline, {t} thread(s)")
        loops = roof.get("pair_loop_flops_per_s", {}).get(t, {})
        for m, (name, rate_p) in enumerate(loops.items()):
            at = phases[name]["flops"] / phases[name]["bytes"]
            ax.plot([at / 1.6, at * 1.6], [rate_p / 1e9] * 2, "--", color=colours[k], lw=1,
                    label=f"pair loops' own ceilings, {t} thread(s)" if m == 0 else None)
        for name, ph in phases.items():
            if ph["bytes"] <= 0 or ph["flops"] <= 0 or ph["time_s"] <= 0:
                continue
            ax.plot(ph["flops"] / ph["bytes"], ph["flops"] / ph["time_s"] / 1e9, "o",
                    color=colours[k], ms=4)
            if k == 0:
                ax.annotate(name, (ph["flops"] / ph["bytes"], ph["flops"] / ph["time_s"] / 1e9),
                            fontsize=7, xytext=(3, 3), textcoords="offset points")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("arithmetic intensity (flops per byte)")
    ax.set_ylabel("GFLOP/s")
    ax.legend(fontsize=7)
    ax.grid(True, alpha=0.3)
    return _save(fig, folder / "bench_roofline.png")


def write_page(data: dict, folder: Path) -> Path:
    folder = Path(folder)
    page = {
        "front_png": front_plot(data["pysph"], folder) if data["pysph"] else None,
        "scaling_png": scaling_plot(data["scaling"], folder),
        "phases_png": phases_plot(data["ceiling"], folder),
        "roofline_png": roofline_plot(data["roofline"], folder) if "roofline" in data else None,
    }
    env = _env()
    env.globals["bench_page"] = True
    path = folder / "bench.html"
    tmp = path.with_suffix(".html.tmp")
    tmp.write_text(env.get_template("bench.html.j2").render(
        d=data, page=page, summary={"interfoam_source": "runs"},
        has_index=(folder / "index.html").exists()))
    tmp.replace(path)
    return path
