"""What the report computes from the results: series of runs by method, observed orders
of convergence, Pareto fronts of error against cost, and the stability classes."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from validation.case import case_names, get_case
from validation.ledger import case_verdict
from validation.solvers.registry import of
from validation.verdict import RED, across, counted, method

CLASSES = ("stable, accurate", "stable, inaccurate", "unstable", "too slow")


def number(value) -> float:
    """A metric as stored: a number, or NaN where the JSON holds none (null)."""
    return float(value) if isinstance(value, int | float) else math.nan


def finest_finished(runs: list, metric: str) -> dict:
    """{(solver, scheme): run}: each method's run that finished with a value of
    ``metric``, at the most particles or cells across."""
    finest: dict = {}
    for r in runs:
        if r.get("status") == "ok" and math.isfinite(number(r["metrics"].get(metric))):
            key = (r["solver"], r["scheme"])
            if key not in finest or across(r) > across(finest[key]):
                finest[key] = r
    return finest


def error(r: dict) -> float:
    """The case's primary error of a finished run, NaN when it has none."""
    value = r.get("metrics", {}).get(get_case(r["case"]).PRIMARY)
    ok = r.get("status") == "ok" and value is not None
    return float(value) if ok and math.isfinite(value) else math.nan


def reported(runs: list) -> bool:
    """Whether any of ``runs`` reports its case's primary metric (a metric measured
    against the method's own output is not reported for it)."""
    return any(r.get("metrics", {}).get(get_case(r["case"]).PRIMARY) is not None
               for r in runs)


def by_method(runs: list) -> dict:
    """{method: [runs sorted by resolution]}."""
    out: dict = {}
    for r in runs:
        out.setdefault(method(r), []).append(r)
    return {m: sorted(rs, key=across) for m, rs in sorted(out.items())}


def expected_order(case, runs: list) -> tuple:
    """(order, reason) expected of the method of ``runs`` on ``case``: its solver's, or
    the case's own in ``EXPECTED_ORDER`` ({method or solver: (order, reason)})."""
    own = getattr(case, "EXPECTED_ORDER", {})
    solver = of(runs[0])
    return own.get(method(runs[0]), own.get(solver.name, solver.expected_order))


MIN_LEVELS = 3  # an order needs at least three levels


def noise_floor(case) -> tuple:
    """(floor, reason): the error below which a case's refinement shows nothing, from its
    ``verdict.toml`` (the larger of the fast-math spread and the reference's own error)."""
    v = case_verdict(case.NAME)
    return v.noise_floor, v.noise_why


def observed_order(runs: list, floor: float = 0.0) -> dict:
    """Least-squares slope p of log(error) against log(1 / resolution) over every level
    with its standard error: error ~ N^-p. The order is shown only with at least
    :data:`MIN_LEVELS` finished levels whose error falls at each refinement and stays
    above the noise ``floor``; otherwise ``reason`` says why not. ``span`` is the finest
    over the coarsest resolution."""
    n = np.array([across(r) for r in runs])
    e = np.array([error(r) for r in runs])
    order = np.argsort(n)
    n, e = n[order], e[order]
    out = {"order": math.nan, "stderr": math.nan, "converges": False,
           "points": int(np.isfinite(e).sum()), "span": math.nan, "reason": ""}
    if not np.isfinite(e).all() or len(e) < MIN_LEVELS:
        return dict(out, reason=f"{out['points']} finished level(s) of {len(e)}; an order "
                                f"needs {MIN_LEVELS}")
    rising = [k for k in range(1, len(e)) if not e[k] < e[k - 1]]
    if rising:
        k = rising[0]
        return dict(out, reason=f"the error does not fall from {n[k - 1]:.3g} to {n[k]:.3g} "
                                f"across ({e[k - 1]:.3g} to {e[k]:.3g})")
    if e.min() <= floor:
        return dict(out, reason=f"an error of {e.min():.3g} is at or below the noise floor "
                                f"{floor:.3g}")
    x, y = np.log(n), np.log(e)
    slope, icpt = np.polyfit(x, y, 1)
    resid = y - (slope * x + icpt)
    se = math.sqrt(float(resid @ resid) / (len(x) - 2) / float(((x - x.mean()) ** 2).sum())) \
        if len(x) > 2 else math.nan
    return dict(out, order=float(-slope), stderr=se, converges=bool(-slope > 0.3),
                span=float(n.max() / n.min()))


def known_groups(sweep: list) -> list:
    """The known failures of judged runs, one entry per case, method and metric:
    {case, method, metric, gate (the first level's, with the cause), levels: [(run,
    gate)]}."""
    groups: dict = {}
    for r, g in counted(sweep, ("known failure",)):
        key = (r["case"], method(r), g["metric"])
        groups.setdefault(key, {"case": key[0], "method": key[1], "metric": key[2],
                                "gate": g, "levels": []})["levels"].append((r, g))
    return list(groups.values())


def pareto(points: list) -> list:
    """Indices of the (cost, error) points not beaten on both (lower is better)."""
    front = []
    for i, (c, e) in enumerate(points):
        if not (math.isfinite(c) and math.isfinite(e)):
            continue
        beaten = any(c2 <= c and e2 <= e and (c2 < c or e2 < e)
                     for j, (c2, e2) in enumerate(points) if j != i
                     and math.isfinite(c2) and math.isfinite(e2))
        if not beaten:
            front.append(i)
    return front


def classify(r: dict, metric: str, limit: float) -> str:
    """Stability class of a map run (see :data:`CLASSES`)."""
    status = r.get("status")
    if status == "over_budget":
        return "too slow"
    if status != "ok":
        return "unstable"
    value = r.get("metrics", {}).get(metric)
    ok = value is not None and math.isfinite(value) and value <= limit
    return "stable, accurate" if ok else "stable, inaccurate"


def _rel_diff(a, b) -> float:
    """|b - a| / |a| (|b - a| where a = 0); 0 when both are the same non-number (a metric
    a diverged run could not compute), inf when only one is."""
    a = math.nan if a is None else float(a)
    b = math.nan if b is None else float(b)
    if not (math.isfinite(a) and math.isfinite(b)):
        return 0.0 if (math.isnan(a) and math.isnan(b)) or a == b else math.inf
    return abs(b - a) / abs(a) if a else abs(b - a)


def thread_differences(results: list) -> list:
    """For each scheme's ``threads`` runs: how far the results at each thread count are
    from those at the fewest threads (steps, largest relative metric difference and
    largest probe-series difference); 0 means bitwise identical."""
    out = []
    runs = [r for r in results if r.get("group") == "threads"]
    for scheme in sorted({r["scheme"] for r in runs}):
        mine = sorted((r for r in runs if r["scheme"] == scheme),
                      key=lambda r: r.get("provenance", {}).get("threads", 0))
        if len(mine) < 2:
            continue
        base = mine[0]
        for other in mine[1:]:
            metric_diff = max((_rel_diff(v, other["metrics"].get(k))
                               for k, v in base["metrics"].items()), default=0.0)
            series_diff = 0.0
            for name, s in base.get("series", {}).items():
                o = other.get("series", {}).get(name, {})
                if len(o.get("y", [])) != len(s["y"]):
                    series_diff = math.inf
                    break
                series_diff = max([series_diff] + [abs(a - b) for a, b in zip(s["y"], o["y"],
                                                                               strict=True)])
            threads = (base["provenance"]["threads"], other["provenance"]["threads"])
            out.append({"scheme": scheme, "case": base["case"], "threads": threads,
                        "compared": threads[0] != threads[1],
                        "steps": (base["steps"], other["steps"]),
                        "metric_rel_diff": metric_diff, "series_abs_diff": series_diff,
                        "identical": threads[0] != threads[1] and metric_diff == 0 and
                        series_diff == 0 and base["steps"] == other["steps"]})
    return out


def variants_table(results: list, folder) -> list:
    """For each scheme with named variants: {scheme, cases, rows}, a row per variant with,
    for each case, its gated run's main error, status and a link to its result (None
    where the variant does not apply to the case)."""
    import os

    from sph.schemes import SCHEMES
    from validation.case import case_names
    from validation.solvers.sph import variants

    out = []
    sweep = [r for r in results if r.get("group") == "sweep" and r.get("gated")
             and of(r).own]
    for scheme in SCHEMES.names():
        named = SCHEMES.get(scheme).variants
        cases = [n for n in case_names(sets=True)
                 if any(r["case"] == n and r["scheme"] == scheme for r in sweep)]
        if len(named) < 2 or not cases:
            continue
        rows = []
        for v in named:
            cells = []
            for name in cases:
                r = next((r for r in sweep if r["case"] == name and r["scheme"] == scheme
                          and (r.get("variant") or "plain") == v), None)
                if r is None:
                    applies = v in variants(name, scheme)
                    cells.append({"note": "not run" if applies else "does not apply"})
                    continue
                link = os.path.relpath(Path(r["out"]) / "result.json", folder) \
                    if r.get("out") else ""
                cells.append({"error": error(r), "status": r["status"], "link": link,
                              "metric": get_case(name).PRIMARY,
                              "unfinished": r.get("metrics", {}).get("unfinished")})
            rows.append({"variant": v, "options": named[v], "cells": cells})
        out.append({"scheme": scheme, "cases": cases, "rows": rows})
    return out


# each verdict of a matrix cell: (its colour class, its word in a cell)
MATRIX = {"pass": ("pass", "pass"), "known failure": ("known", "known"),
          "new failure": ("fail", "NEW"), "passes (not counted)": ("peer", "passes"),
          "fails (not counted)": ("peerfail", "fails"), "no gate": ("", "no gate"),
          "not run": ("none", "not run")}
UNCOUNTED = ("peer", "peerfail", "")  # the classes of a cell whose gates do not count


def cell_verdict(r: dict | None) -> str:
    """A run's verdict as one word: the worst of its counted gates (a new failure, a
    failure beyond its bound or a fixed ledger entry reads "new failure"), or for a
    solver whose gates never count (a peer) whether they pass."""
    if r is None:
        return "not run"
    if not of(r).judged:
        gates = r.get("gates", [])
        if not gates:
            return "no gate"
        return "passes (not counted)" if all(g["pass"] for g in gates) else \
            "fails (not counted)"
    verdicts = {g.get("verdict") for g in r.get("gates", []) if g.get("counts")}
    if verdicts & set(RED):
        return "new failure"
    if "known failure" in verdicts:
        return "known failure"
    return "pass" if verdicts else "no gate"


def verdict_matrix(sweep: list, folder) -> dict:
    """The cases against the methods (this suite's schemes and variants, the grid
    solvers, the peers, in the registry's order): each cell the gated run's main error,
    its verdict (:func:`cell_verdict`) and a link to its result."""
    import os

    from validation.solvers.registry import all_solvers

    gated = [r for r in sweep if r.get("gated")]
    order = {s.name: k for k, s in enumerate(all_solvers())}
    solver_of = {method(r): r["solver"] for r in gated}
    methods = sorted(solver_of, key=lambda m: (order.get(solver_of[m], 99), m))
    rows = []
    for name in case_names(sets=True):
        if not any(r["case"] == name for r in gated):
            continue
        cells = []
        for m in methods:
            r = next((r for r in gated if r["case"] == name and method(r) == m), None)
            verdict = cell_verdict(r)
            link = os.path.relpath(Path(r["out"]) / "result.json", folder) \
                if r is not None and r.get("out") else ""
            cls, short = MATRIX[verdict]
            cells.append({"method": m, "verdict": verdict, "cls": cls, "short": short,
                          "error": error(r) if r else math.nan, "link": link,
                          "status": r["status"] if r else ""})
        rows.append({"case": name, "metric": get_case(name).PRIMARY, "cells": cells})
    return {"methods": methods, "rows": rows}
