"""The HTML report: ``reports/index.html`` (gate table, accuracy-against-cost charts,
stability maps, provenance) and one page per case (what is modelled, the reference, the
comparison plots, metrics and gates, convergence, cost). Rendered from the results only,
with jinja2; plots are PNG files beside the pages, so the report works offline.
"""

from __future__ import annotations

import math
from pathlib import Path

import jinja2
import numpy as np

from validation.case import case_names, get_case, optional_part
from validation.diagnosis import past_wall, sentence
from validation.ledger import chaotic
from validation.references import source_of
from validation.report import accuracy
from validation.report import analysis as A
from validation.report import plots as P
from validation.report.prose import prose
from validation.report.snapshots import snapshot_figure
from validation.solvers.registry import grid_solvers, of, peers
from validation.stability import stability_maps
from validation.verdict import RED

TEMPLATES = Path(__file__).with_name("templates")


def _num(v) -> str:
    """A figure to four digits; a dash for a missing one (None, NaN, or a key the page's
    data lacks, as when a peer solver was not run)."""
    missing = v is None or isinstance(v, jinja2.Undefined)
    return "—" if missing or (isinstance(v, float) and not math.isfinite(v)) else f"{v:.4g}"


def verdict_class(g: dict) -> str:
    """The colour class of a gate's verdict: red for what fails the suite, amber for a
    known failure, green for a pass, none for a gate that does not count."""
    verdict = g.get("verdict")
    if verdict in RED:
        return "fail"
    return {"pass": "pass", "known failure": "known"}.get(verdict, "")


def _env():
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(str(TEMPLATES)),
                             autoescape=jinja2.select_autoescape(["html"]))
    env.filters["num"] = _num
    env.globals.update(method=A.method, across=A.across, verdict_class=verdict_class)
    return env


def comparison_plots(case, runs: list, folder: Path) -> list:
    """The plots of ``cases/<case>/plots.py`` (none when the case has no such file)."""
    part = optional_part(case, "plots")
    return part.plots(runs, folder) if part is not None else []


def findings(case, runs: list) -> list:
    """Sentences that the case's ``plots.py`` draws from the runs (``findings(runs)``),
    such as which grid solver is its trusted reference and why."""
    part = optional_part(case, "plots")
    return part.findings(runs) if hasattr(part, "findings") else []


def case_page(name: str, runs: list, folder: Path) -> dict:
    case = get_case(name)
    groups = A.by_method(runs)
    floor, floor_why = A.noise_floor(case)
    conv = {m: dict(A.observed_order(rs, floor), expected=A.expected_order(case, rs))
            for m, rs in groups.items() if A.reported(rs)}
    finite = [A.error(r) for r in runs if math.isfinite(A.error(r))]
    targets = sorted({float(f"{t:.2g}") for t in
                      (np.percentile(finite, [25, 50, 90]) if finite else [])})
    cheapest = [(t, {m: accuracy.cheapest_to(rs, t) for m, rs in groups.items()}) for t in targets]
    return {
        "name": name,
        "doc": prose(case.__doc__ or ""),
        "primary": case.PRIMARY,
        "metrics_doc": case.METRICS,
        "gates": case.GATES,
        "groups": groups,
        "convergence": conv,
        "noise_floor": (floor, floor_why),
        "chaotic": chaotic(name),
        "cheapest": cheapest,
        "conv_png": P.convergence(runs, case.PRIMARY, folder / f"{name}_convergence.png"),
        "cost_png": P.accuracy_cost(runs, case.PRIMARY, folder / f"{name}_cost.png"),
        "plots": comparison_plots(case, runs, folder),
        "findings": findings(case, runs),
        "stopped": [(A.method(r), A.across(r), sentence(r)) for r in runs
                    if of(r).family == "particles" and r["status"] != "ok"],
        "past_wall": [(A.method(r), A.across(r), past_wall(r)) for r in runs
                      if of(r).family == "particles" and past_wall(r)],
        "sources": [source_of(t) for t in getattr(case, "REFERENCES", ())],
        "grid_solver": any(s.expresses(case) for s in grid_solvers()),
        "snapshots": snapshot_figure(name, runs, folder),
        "method": A.method,
        "across": A.across,
    }


def _classified(results: list, quick: bool):
    """(map, (xs, ys), grid of class indices, {class: count}) of each map with runs in
    ``results``; a missing run counts as unstable."""
    for smap in stability_maps():
        runs = {(tuple(sorted(r["scheme_overrides"].items()))): r for r in results
                if r.get("group") == f"stability:{smap.name}"}
        if not runs:
            continue
        xs, ys = smap.axes(quick)
        grid = np.full((len(xs), len(ys)), 2)
        found = dict.fromkeys(A.CLASSES, 0)
        for i, xv in enumerate(xs):
            for j, yv in enumerate(ys):
                r = runs.get(tuple(sorted(smap.options(xv, yv).items())))
                cls = A.classify(r, *smap.accuracy[:2]) if r else "unstable"
                grid[i, j] = A.CLASSES.index(cls)
                found[cls] += 1
        yield smap, (xs, ys), grid, found


def stability_counts(results: list, quick: bool = False) -> list:
    """(name, title, {class: count}) of each map with runs in ``results``."""
    return [(m.name, m.title, found) for m, _, _, found in _classified(results, quick)]


def stability_pages(results: list, folder: Path, quick: bool = False) -> list:
    """Each map with runs in ``results``: its figure and its count of each class."""
    out = []
    for smap, axes, grid, found in _classified(results, quick):
        limit = smap.limit_curve()
        png = P.stability_map(smap, axes, grid, limit, folder / f"stability_{smap.name}.png")
        out.append({"map": smap, "png": png, "counts": found, "has_limit": limit is not None,
                    "absent": [c for c in A.CLASSES[:3] if not found[c]]})
    return out


def write_report(results: list, summary: dict, folder: Path, cross: list,
                 second: list = ()) -> Path:
    """The summary page and the case pages of judged ``results``
    (:func:`validation.verdict.judge`), with the grid solvers' ``cross`` check and the
    ``second`` opinions of the peer SPH codes (:func:`validation.rescore.peer_check`)."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    env = _env()
    env.globals["bench_page"] = (folder / "bench.html").exists()
    env.globals["case_names"] = [n for n in case_names(sets=True)
                                 if any(r["case"] == n for r in results)]
    sweep = [r for r in results if r.get("group") == "sweep"]
    pages = []
    for name in case_names(sets=True):
        runs = [r for r in sweep if r["case"] == name]
        if runs:
            page = case_page(name, runs, folder)
            (folder / f"{name}.html").write_text(env.get_template("case.html.j2").render(
                page=page, summary=summary))
            pages.append(page)
    prov = next((r["provenance"] for r in results if "provenance" in r), {})
    matrix = A.verdict_matrix(sweep, folder)
    P.verdict_matrix(matrix, folder / "verdict_matrix.png")  # the summary picture
    index = folder / "index.html"
    index.write_text(env.get_template("index.html.j2").render(
        pages=pages, runs=sweep, summary=summary,
        stability=stability_pages(results, folder, summary.get("quick", False)),
        threads=A.thread_differences(results), cross=cross, second=list(second),
        peer_solvers=[(s.label, s.describes) for s in peers()],
        by_verdict={v: [(r, g) for r in sweep for g in r["gates"]
                        if g.get("counts") and g["verdict"] == v]
                    for v in ("new failure", "beyond bound", "fixed")},
        known=A.known_groups(sweep),
        matrix=matrix,
        variants=A.variants_table(results, folder),
        time_to_accuracy=accuracy.time_to_accuracy(sweep),
        provenance=prov))
    return index
