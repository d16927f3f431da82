"""``make bench``: its parts, run side by side in one call, written to
``reports/bench.json`` and ``reports/bench.html``.

Every figure is a median over ``repeats`` runs after a warm-up; every ratio comes from
runs made in this call. ``--quick`` is the small version (one resolution, fewer sizes and
repetitions) for checking the pipeline, not for quoting.
"""

from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass
from pathlib import Path

import numba

from validation.bench import (
    blocking,
    ceiling,
    fused,
    interactive,
    pysph_side,
    roofline,
    scaling,
    scene,
    specialisation,
    splishsplash_side,
    startup,
    trials,
    variants,
)
from validation.provenance import cpu_model, package_versions
from validation.result import write_json


@dataclass(frozen=True)
class Size:
    pysph_dx: tuple
    threads: tuple
    repeats: int
    scaling: tuple
    scaling_steps: int
    startup_repeats: int
    ceiling_t_end: float
    specialisation_steps: int = 200
    scene_dx: float = scene.PYSPH_DX  # the ceiling's and the specialisation's spacing
    startup_schemes: tuple = ("wcsph", "muller", "dfsph")  # the schemes whose start-up is timed
    fused_coarsen: float = 1.0  # the fused pass's cases at this many times their dx
    cell_order: tuple = scaling.ORDER_SIZE["full"]  # (dim, particles) of the cell-order A/B
    tile_size: tuple = scaling.TILE_SIZE["full"]  # (dim, particles) of rows against tiles
    scaling_rounds: int = scaling.ROUNDS  # windows per size, the sizes taking turns
    roofline_segments: int = 5  # stretches of the run, each followed by its bound
    roofline_3d: tuple = (1e5, 0.02)  # fluid particles and end time of the 3D roofline
    blocking_sizes: tuple = (blocking.SMALL, blocking.LARGE)  # record in cache, and not
    trials: tuple = tuple(trials.TRIALS)  # the loop options tried against the default loops
    interactive_sizes: tuple = interactive.LADDER  # fluid particles of the interactive budget
    interactive_schemes: tuple = interactive.SCHEMES
    interactive_rounds: int = interactive.ROUNDS


FULL = Size(pysph_dx=(0.03, 0.015), threads=(1, 2), repeats=3, scaling=scaling.SIZES,
            scaling_steps=20, startup_repeats=3, ceiling_t_end=0.25)
QUICK = Size(pysph_dx=(0.03,), threads=(1, 2), repeats=3, scaling=scaling.SIZES_QUICK,
             scaling_steps=5, startup_repeats=1, ceiling_t_end=0.05, scaling_rounds=3,
             roofline_segments=3, roofline_3d=(1e4, 0.01),
             blocking_sizes=(blocking.SMALL, (2, 1e5)),
             interactive_sizes=interactive.LADDER_QUICK, interactive_rounds=1,
             cell_order=scaling.ORDER_SIZE["quick"], tile_size=scaling.TILE_SIZE["quick"])

# name: (limit, why); a name ending in "speedup" is a lower bound, the others upper bounds
TARGETS = {
    "pysph_speedup": (3.0, "the same end time at least 3x faster than PySPH at "
                           "2 threads, with a front error no worse"),
    "ceiling_ratio": (2.0, "the full step within 2x of the hand-written loops"),
    "roofline_multiple": (2.0, "the full step within 2x of its roofline bound at every "
                               "thread count and at each of the scene's spacings, "
                               "max(bytes / bandwidth, flops / flop rate) summed over its "
                               "phases, a pair loop's flop rate that of a kernel gathering "
                               "the same neighbour data"),
    "splishsplash_speedup": (1.0, "dfsph at least as fast as SPlisHSPlasH's DFSPH on the "
                                  "same scene at every thread count, with a front error no "
                                  "worse"),
    "roofline_multiple_3d": (3.0, "the 3D step within 3x of its roofline bound at the most "
                                  "threads, on the 3D scene of 1e5 fluid particles"),
    "scaling_exponent": (1.05, "cost grows no faster than N^1.05"),
    "scaling_exponent_3d": (1.1, "in 3D, the cost per step grows no faster than N^1.1 over "
                                 "the last decade of fluid particles N (1e5 to 1e6)"),
    "warm_s": (3.0, "a warm start under 3 s"),
    "cold_s": (30.0, "a cold compile under 30 s"),
}


def interfoam_cost(results_path: Path = Path("reports/results.json")) -> dict:
    """interFoam's and SPH's dam-break runs from the last ``make validate``, so that the
    time each takes to reach a front error can be read side by side."""
    from validation.solvers.registry import grid_solvers

    grid = grid_solvers()[0]
    if results_path.exists():
        runs = json.loads(results_path.read_text())["runs"]
        source = str(results_path)
    else:
        runs = grid.committed()
        source = f"validation/reference/{grid.name} (committed summary)"
    rows = []
    for r in runs:
        if r.get("case") != "dam_break" or r.get("group", "sweep") != "sweep":
            continue
        foam = r["solver"] == grid.name
        rows.append({
            "solver": r["solver"], "scheme": r.get("scheme"),
            "resolution": (f"{r.get('cells_across')} cells across a ({r.get('cells')} cells)"
                           if foam else f"dx = a/{r['params']['a'] / r['params']['dx']:.3g}"),
            "processes_or_threads": r.get("nprocs") if foam else
            r.get("provenance", {}).get("threads"),
            "wall_s": r.get("wall_s"), "status": r.get("status"),
            "front_mean_error": r.get("metrics", {}).get("front_mean_error"),
        })
    rows.sort(key=lambda row: (row["solver"], row["scheme"] or "", row["wall_s"] or 0))
    return {"source": source, "runs": rows}


def machine() -> dict:
    return {"cpu": cpu_model(), "cores": os.cpu_count(),
            "threads_available": numba.config.NUMBA_NUM_THREADS,
            "threading_layer": _threading_layer()}


def _threading_layer() -> str:
    try:
        return numba.threading_layer()
    except ValueError:
        return "not yet initialised"


def run_bench(quick: bool = False, out: Path = Path("reports"), log=print,
              size: Size | None = None) -> dict:
    size = size or (QUICK if quick else FULL)
    rows, note = pysph_side.side_by_side(size.pysph_dx, size.threads, size.repeats, log)
    ceil = [ceiling.measure(size.scene_dx, t, size.ceiling_t_end, size.repeats)
            for t in size.threads]
    for c in ceil:
        log(f"bench: ceiling, {c['threads']} thread(s): step/ceiling = {c['ratio']:.2f}")
    top = max(ceil, key=lambda c: c["threads"])
    roof = roofline.run(size.scene_dx, size.threads, size.ceiling_t_end,
                        size.roofline_segments, size.repeats, log)
    finer = [roofline.run(dx, size.threads, size.ceiling_t_end, size.roofline_segments,
                          size.repeats, log) for dx in size.pysph_dx if dx < size.scene_dx]
    fluid_3d, t_end_3d = size.roofline_3d
    roof_3d = roofline.run(scaling.fluid_dx(fluid_3d, 3), size.threads, t_end_3d,
                           size.roofline_segments, size.repeats, log, dim=3)
    spec = specialisation.run(size.scene_dx, size.specialisation_steps, size.repeats,
                              max(size.threads))
    log(f"bench: all terms / scene terms per step = {spec['ratio']:.2f}")
    loops = specialisation.loop_options(size.scene_dx, size.repeats, max(size.threads))
    log(f"bench: plain loops / default loops per step = {loops['speedup']:.2f}")
    fusion = fused.run(size.scene_dx, size.threads, size.repeats, log, size.fused_coarsen)
    tried = trials.run(size.scene_dx, size.threads, size.repeats, log, size.fused_coarsen,
                       size.trials)
    costs = variants.run(size.scene_dx, size.threads, size.repeats, log)
    splish = splishsplash_side.side_by_side(size.scene_dx, size.threads, size.repeats, log)
    budget = interactive.run(size.threads, size.interactive_sizes, size.interactive_schemes,
                             size.interactive_rounds, log=log)
    data = {
        "quick": quick,
        "machine": machine(),
        "versions": {**package_versions(), "pysph": next(
            (r["pysph_version"] for r in rows if r.get("pysph_version")), None)},
        "scene": scene.SceneParams().__dict__,
        "pysph": rows,
        "pysph_note": note,
        "ceiling": {k: top[k] for k in ("pairs_per_s_ceiling", "pairs_per_s_step", "ratio",
                                        "phases", "threads")} | {"by_threads": ceil},
        "roofline": roof,
        "roofline_finer": finer,
        "roofline_3d": roof_3d,
        "scaling": scaling.run(size.scaling, size.scaling_steps, log, size.cell_order,
                               size.scaling_rounds, size.tile_size),
        "record_blocking": blocking.run(max(size.threads), sizes=size.blocking_sizes, log=log),
        "startup": startup.run(size.startup_schemes, size.startup_repeats, log),
        "specialisation": spec,
        "loop_options": loops,
        "fused_pass": fusion,
        "loop_trials": tried,
        "variants": costs,
        "splishsplash": splish,
        "interactive": budget,
        "interfoam": interfoam_cost(),
        "targets": {k: {"limit": v, "bound": ">=" if k.endswith("speedup") else "<=",
                        "why": why} for k, (v, why) in TARGETS.items()},
    }
    data["verdicts"] = verdicts(data)
    write_json(out / "bench.json", data)
    from validation.bench.page import write_page

    write_page(data, out)
    return data


def rerun_part(part: str, quick: bool = False, out: Path = Path("reports"), log=print,
               size: Size | None = None) -> dict:
    """Run one part of the bench alone (``interactive``) and replace it in the last
    ``bench.json`` of this machine; the other parts stay as they were measured."""
    from validation.params import InputError

    path = out / "bench.json"
    if not path.exists():
        raise InputError(f"--only {part}: no {path} to replace it in; run make bench first")
    data = json.loads(path.read_text())
    if data.get("machine", {}).get("cpu") != cpu_model():
        raise InputError(f"--only {part}: {path} was measured on "
                         f"{data.get('machine', {}).get('cpu')}, not on {cpu_model()}")
    size = size or (QUICK if quick else FULL)
    data["interactive"] = json.loads(json.dumps(interactive.run(
        size.threads, size.interactive_sizes, size.interactive_schemes,
        size.interactive_rounds, log=log)))
    data["interactive"]["rerun_alone"] = True
    write_json(path, data)
    from validation.bench.page import write_page

    write_page(data, out)
    return data


def _splishsplash_verdict(rows: list) -> dict:
    """dfsph against SPlisHSPlasH's DFSPH: the smallest speed-up over the thread counts,
    met where it is at least the target and the front error is no worse at every one."""
    worst = min(rows, key=lambda r: math.inf if r["speedup"] is None else r["speedup"])
    no_worse = all(r["theirs"].get("front_err") is not None
                   and r["ours"]["front_err"] <= r["theirs"]["front_err"] for r in rows)
    return {"value": worst["speedup"], "threads": worst["threads"], "front_no_worse": no_worse,
            "met": all(r["speedup"] is not None for r in rows) and no_worse
            and worst["speedup"] >= TARGETS["splishsplash_speedup"][0]}


def _roofline_verdict(roofs: list, name: str, most: bool = False) -> dict:
    """The largest step multiple over the thread counts (``most``: at the most threads
    only) and over the spacings of ``roofs``, with where it was measured."""
    cells = [(m, int(t), roof.get("dx")) for roof in roofs
             for t, m in roof["step_multiple"].items()
             if not most or int(t) == max(map(int, roof["step_multiple"]))]
    value, threads, dx = max(cells)
    return {"value": value, "threads": threads, "dx": dx, "met": value <= TARGETS[name][0]}


def verdicts(d: dict) -> dict:
    """Each target, met or not, with the measured figure."""
    out = {}
    two = [r for r in d["pysph"] if r["threads"] == max(x["threads"] for x in d["pysph"])]
    for r in two:
        ok = r["speedup"] is not None and r["speedup"] >= TARGETS["pysph_speedup"][0]
        no_worse = (r["pysph_front_err"] is not None
                    and r["ours_front_err"] <= r["pysph_front_err"])
        out[f"pysph_speedup dx={r['dx']:g}"] = {"value": r["speedup"], "met": ok and no_worse,
                                                 "front_no_worse": no_worse}
    out["splishsplash_speedup"] = _splishsplash_verdict(d["splishsplash"]["rows"])
    out["ceiling_ratio"] = {"value": d["ceiling"]["ratio"],
                            "met": d["ceiling"]["ratio"] <= TARGETS["ceiling_ratio"][0]}
    if "roofline" in d:
        out["roofline_multiple"] = _roofline_verdict(
            [d["roofline"], *d.get("roofline_finer", [])], "roofline_multiple")
    if "roofline_3d" in d:
        out["roofline_multiple_3d"] = _roofline_verdict([d["roofline_3d"]],
                                                        "roofline_multiple_3d", most=True)
    exp = d["scaling"]["exponent"]
    out["scaling_exponent"] = {"value": exp,
                               "met": exp is not None and exp <= TARGETS["scaling_exponent"][0]}
    last = [r for r in d["scaling"].get("per_decade", []) if r["dim"] == 3][-1:]
    if last:
        exp = last[0]["exponent_fluid"]
        out["scaling_exponent_3d"] = {
            "value": exp, "fluid_from": last[0]["fluid_from"], "fluid_to": last[0]["fluid_to"],
            "met": exp <= TARGETS["scaling_exponent_3d"][0]}
    big = [r for r in d["scaling"]["runs"] if r["dim"] == 2 and r["particles"] >= 5e5]
    if big:
        out["no_oom_1e6"] = {"value": big[0].get("peak_rss_bytes"), "met": "error" not in big[0]}
    for scheme, s in d["startup"].items():
        for k in ("warm_s", "cold_s"):
            out[f"{k} {scheme}"] = {"value": s[k], "met": s[k] <= TARGETS[k][0]}
    return out
