"""Scores that compare a run with another run of the same validate: each run scored
itself against the committed grid reference; when OpenFOAM ran the finest mesh here,
the runs are scored again against that run. Redone on every validate, so it is not one
of the inputs that decide whether a run is reused."""

from __future__ import annotations

import math

import numpy as np

from validation.case import check_gates, get_case, optional_part

GRID_SOLVERS = ("interfoam", "gerris")  # the grid solvers, compared with each other


def against_grid_runs(results: list) -> list:
    """Every run of a case that scores against a grid reference, scored again against
    this validate's own interFoam run on the finest mesh (``CELLS``) when OpenFOAM ran
    it here (that run too: its gap to itself is 0); the runs scored themselves against
    the committed summary's, which a quick suite, with its coarser meshes, keeps."""
    from validation.foam.refs import rescored

    out = list(results)
    for name in {r["case"] for r in results}:
        case = get_case(name)
        foam = optional_part(case, "foam")
        if foam is None or not hasattr(case, "score_series"):
            continue
        fresh = next((r for r in results if r["case"] == name and r["solver"] == "interfoam"
                      and r.get("cells_across") == max(foam.CELLS) and r["status"] == "ok"
                      and "source" not in r), None)
        if fresh is None:
            continue
        grid_gates = {"interfoam": getattr(foam, "GATES", []),
                      "gerris": getattr(optional_part(case, "gerris"), "GATES", [])}
        for k, r in enumerate(out):
            if r["case"] != name or r.get("group") != "sweep":
                continue
            r = rescored(case, r, fresh["series"])
            grid = r["solver"] in grid_gates
            gates = grid_gates[r["solver"]] if grid else case.GATES
            out[k] = dict(r, gates=check_gates(gates, r["metrics"], None if grid
                                               else r["scheme"], r.get("variant"),
                                               r["status"]),
                          grid_reference=f"interFoam {fresh['cells_across']} cells across, "
                                         "run by this validate")
    return out



def _quantity(run: dict, spec: dict):
    """The signed quantity behind a gated metric in ``run``: a scalar metric
    (``metric = "front_speed"``) or a probe series ``(t, y)`` (``series = "front"``,
    optionally within ``window = [t0, t1]`` in seconds); None when the run lacks it."""
    if "metric" in spec:
        v = run.get("metrics", {}).get(spec["metric"])
        return None if v is None or not math.isfinite(v) else float(v)
    s = run.get("series", {}).get(spec.get("series", ""))
    if not s or not s.get("t"):
        return None
    t, y = np.asarray(s["t"], float), np.asarray(s["y"], float)
    lo, hi = spec.get("window", (-math.inf, math.inf))
    keep = (t >= lo) & (t <= hi) & np.isfinite(y)
    return (t[keep], y[keep]) if keep.sum() >= 2 else None


def solution_gap(a: dict, b: dict, metric: str, spec: dict) -> tuple:
    """(difference, how it was measured) between the solutions of runs ``a`` and ``b``
    behind ``metric``, compared signed:

    * a scalar q: |q_a - q_b| / mean(|q_a|, |q_b|);
    * a series y(t): mean |y_a - y_b| / mean |y_b| over the samples of ``a`` inside the
      time range of ``b`` (``b`` interpolated linearly);
    * ``triangle``: a norm of the error against one exact solution bounds the norm of the
      difference, ||u_a - u_b|| <= ||u_a - u_ex|| + ||u_b - u_ex||, so e_a + e_b bounds it
      from above (two errors of opposite sign count in full).

    NaN when either run lacks the quantity."""
    if spec.get("triangle"):
        ea, eb = (r.get("metrics", {}).get(metric) for r in (a, b))
        ok = ea is not None and eb is not None and math.isfinite(ea) and math.isfinite(eb)
        return (ea + eb if ok else math.nan), "bounded by the sum of the two errors"
    qa, qb = _quantity(a, spec), _quantity(b, spec)
    if qa is None or qb is None:
        return math.nan, "a run lacks the quantity"
    if "metric" in spec:
        scale = 0.5 * (abs(qa) + abs(qb))
        return (abs(qa - qb) / scale if scale else 0.0), f"{spec['metric']}, signed"
    (ta, ya), (tb, yb) = qa, qb
    inside = (ta >= tb[0]) & (ta <= tb[-1])
    if inside.sum() < 2 or not np.any(yb):
        return math.nan, "the series do not overlap"
    gap = np.abs(ya[inside] - np.interp(ta[inside], tb, yb))
    return float(gap.mean() / np.abs(yb).mean()), f"the {spec['series']} series, signed"


def agreement(a: dict, b: dict, metric: str, spec: dict, limit: float) -> dict:
    """Whether runs ``a`` and ``b`` agree on the solution behind ``metric``: their
    :func:`solution_gap` within ``limit``."""
    gap, how = solution_gap(a, b, metric, spec)
    return {"difference": gap, "measured": how, "limit": limit,
            "agree": bool(math.isfinite(gap) and gap <= limit)}


def cross_check(results: list) -> list:
    """interFoam against Gerris on the solution behind each gated metric of every case
    that both ran, at their gated (finest) meshes, within the stricter of the two
    solvers' limits (:func:`agreement`); the quantity compared is the case's
    ``[agreement.<metric>]`` of ``verdict.toml``."""
    from validation.ledger import case_verdict

    rows = []
    for name in sorted({r["case"] for r in results}):
        finest = {s: next((r for r in results if r["case"] == name and r["solver"] == s
                           and r.get("group") == "sweep" and r.get("gated")), None)
                  for s in GRID_SOLVERS}
        if not all(finest.values()):
            continue
        specs = case_verdict(name).agreement
        limits = _grid_limits(get_case(name))
        a, b = (finest[s] for s in GRID_SOLVERS)
        for metric in sorted(set(limits["interfoam"]) | set(limits["gerris"])):
            both = [limits[s][metric] for s in GRID_SOLVERS if metric in limits[s]]
            spec = specs.get(metric)
            row = (agreement(a, b, metric, spec, min(both)) if spec else
                   {"difference": math.nan, "limit": min(both), "agree": False,
                    "measured": "no quantity named for this metric"})
            rows.append(dict(row, case=name, metric=metric,
                             values=[r.get("metrics", {}).get(metric) for r in (a, b)],
                             across=[r.get("cells_across") for r in (a, b)]))
    return rows


def _grid_limits(case) -> dict:
    """{solver: {metric: limit}} of each grid solver's own gates on ``case``."""
    return {solver: {g.metric: g.limit for g in getattr(optional_part(case, part),
                                                        "GATES", [])}
            for solver, part in (("interfoam", "foam"), ("gerris", "gerris"))}
