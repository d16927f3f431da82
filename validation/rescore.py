"""Scores that compare a run with another run of the same validate: each run scored
itself against the committed grid reference; when OpenFOAM ran the finest mesh here,
the runs are scored again against that run. Redone on every validate, so it is not one
of the inputs that decide whether a run is reused."""

from __future__ import annotations

import math

import numpy as np

from validation.case import get_case
from validation.solvers.grid import rescored
from validation.solvers.registry import grid_solvers, of


def reference_solver():
    """The grid solver whose finest run on a case is the reference that a case's
    ``score_series`` scores every run against: the first registered grid solver
    (interFoam)."""
    return grid_solvers()[0]


def against_grid_runs(results: list) -> list:
    """Every run of a case that scores against a grid reference, scored again against
    this validate's own run of the reference grid solver on its finest mesh when that
    ran here (that run too: its gap to itself is 0); the runs scored themselves against
    the committed summary's, which a quick suite, with its coarser meshes, keeps."""
    ref = reference_solver()
    out = list(results)
    for name in {r["case"] for r in results}:
        case = get_case(name)
        if not ref.expresses(case) or not hasattr(case, "score_series"):
            continue
        finest = ref.sizes(case, False)[1]
        fresh = next((r for r in results if r["case"] == name and r["solver"] == ref.name
                      and r.get("cells_across") == finest and r["status"] == "ok"
                      and "source" not in r), None)
        if fresh is None:
            continue
        for k, r in enumerate(out):
            if r["case"] != name or r.get("group") != "sweep":
                continue
            r = rescored(case, r, fresh["series"])
            out[k] = dict(r, gates=of(r).check(case, r),
                          grid_reference=f"{ref.label} {fresh['cells_across']} cells "
                                         "across, run by this validate")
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


def agreement(a: dict, b: dict, metric: str, spec: dict | None, limit: float) -> dict:
    """Whether runs ``a`` and ``b`` agree on the solution behind ``metric``: their
    :func:`solution_gap` within ``limit``; never where the case names no quantity
    (``spec`` None) to compare."""
    if not spec:
        return {"difference": math.nan, "measured": "no quantity named for this metric",
                "limit": limit, "agree": False}
    gap, how = solution_gap(a, b, metric, spec)
    return {"difference": gap, "measured": how, "limit": limit,
            "agree": bool(math.isfinite(gap) and gap <= limit)}


def cross_check(results: list) -> list:
    """The first two grid solvers (interFoam, Gerris) against each other on the solution
    behind each gated metric of every case that both ran, at their gated (finest)
    meshes, within the stricter of the two solvers' limits (:func:`agreement`); the
    quantity compared is the case's ``[agreement.<metric>]`` of ``verdict.toml``."""
    from validation.ledger import case_verdict

    pair = grid_solvers()[:2]
    rows = []
    for name in sorted({r["case"] for r in results}):
        finest = [next((r for r in results if r["case"] == name and r["solver"] == s.name
                        and r.get("group") == "sweep" and r.get("gated")), None)
                  for s in pair]
        if len(pair) < 2 or not all(finest):
            continue
        specs = case_verdict(name).agreement
        case = get_case(name)
        limits = [{g.metric: g.limit for g in s.gates(case)} for s in pair]
        a, b = finest
        for metric in sorted(set(limits[0]) | set(limits[1])):
            both = [lim[metric] for lim in limits if metric in lim]
            row = agreement(a, b, metric, specs.get(metric), min(both))
            rows.append(dict(row, case=name, metric=metric,
                             values=[r.get("metrics", {}).get(metric) for r in (a, b)],
                             across=[r.get("cells_across") for r in (a, b)]))
    return rows


def _counted_runs(results: list, name: str, solver: str, scheme: str) -> list:
    """This suite's plain runs of ``scheme`` on case ``name`` that have a counted gate
    (judged results), or that are gated (results not judged yet)."""
    return [r for r in results if r["case"] == name and r["solver"] == solver
            and r["scheme"] == scheme and r.get("group") == "sweep"
            and (r.get("variant") or "plain") == "plain"
            and (r.get("gated") or any(g.get("counts") for g in r.get("gates", [])))]


def _peer_run(results: list, name: str, peer, scheme: str, across: float):
    from validation.ledger import same_level

    return next((r for r in results if r["case"] == name and r["solver"] == peer.name
                 and r["scheme"] == scheme and r.get("group") == "sweep"
                 and same_level(peer.across(r), across)), None)


def peer_check(results: list) -> list:
    """Each of this suite's schemes against the peer implementation of the same method
    (PySPH's WCSPH for ``wcsph``, SPlisHSPlasH's DFSPH for ``dfsph``, ...), on every case
    both ran, at every resolution where this suite's gates count and the peer ran: for
    each gate, both values, whether each passes, and whether their solutions agree within
    the gate's limit (the quantity of the case's ``[agreement.<metric>]``, as the grid
    cross-check compares it)."""
    from validation.ledger import case_verdict
    from validation.solvers.registry import own, peers

    rows, ours_solver = [], own()
    for name in sorted({r["case"] for r in results}):
        specs, case = case_verdict(name).agreement, get_case(name)
        for peer in peers():
            for scheme in (s for s in peer.scheme_names() if peer.pair(s)):
                for ours in _counted_runs(results, name, ours_solver.name, peer.pair(scheme)):
                    theirs = _peer_run(results, name, peer, scheme, ours_solver.across(ours))
                    if theirs is not None:
                        rows += _pair_rows(case, specs, ours, theirs, peer)
    return rows


def _pair_rows(case, specs: dict, ours: dict, theirs: dict, peer) -> list:
    rows, differs = [], peer.differs(case, theirs["scheme"])
    for g in of(ours).check(case, ours):
        mine = next((x for x in theirs.get("gates", []) if x["metric"] == g["metric"]), None)
        row = agreement(ours, theirs, g["metric"], specs.get(g["metric"]), g["limit"])
        rows.append(dict(row, case=case.NAME, metric=g["metric"],
                         methods=[of(ours).method(ours), peer.method(theirs)],
                         values=[g["value"], mine and mine["value"]],
                         passes=[g["pass"], bool(mine and mine["pass"])],
                         statuses=[ours["status"], theirs["status"]],
                         across=[of(ours).across(ours), peer.across(theirs)],
                         differs=differs,
                         note=differs or theirs.get("metric_notes", {}).get(g["metric"], "")))
    return rows


def peer_result(rows: list, run: dict, metric: str) -> dict | None:
    """The peer's result on the gate ``metric`` that ``run`` (of this suite) fails, at
    the same resolution: the peer's method, value and status, and what that makes of the
    failure: "the method" when the peer, finishing, fails the same gate; "this
    implementation" when it passes; "not established" when it did not finish, could
    not give the metric or models the case's physics otherwise. None when no peer of
    the method ran at that resolution."""
    from validation.ledger import same_level

    method, level = of(run).method(run), of(run).across(run)
    row = next((x for x in rows if x["case"] == run["case"] and x["metric"] == metric
                and x["methods"][0] == method and same_level(x["across"][0], level)), None)
    if row is None:
        return None
    value, status = row["values"][1], row["statuses"][1]
    if row.get("differs"):
        finding = f"not established: {row['differs']}"
    elif row["passes"][1]:
        finding = "this implementation"
    elif status != "ok":
        finding = f"not established: the peer's run {status}"
    elif value is None or value != value:
        finding = f"not established: {row['note'] or 'the peer gives no value'}"
    else:
        finding = "the method"
    return {"method": row["methods"][1], "value": value, "status": status,
            "across": row["across"][1], "pass": row["passes"][1], "finding": finding,
            "note": row["note"]}


def peer_text(p: dict | None) -> str:
    """A peer's result on a gate that this suite fails, and what it makes of it."""
    if not p:
        return "no peer run of this method at this resolution."
    value = _short(p["value"]) if p["value"] is not None and p["value"] == p["value"] \
        else "no value"
    return (f"{p['method']} at {_short(p['across'])} across: {value} ({p['status']}, "
            f"{'passes' if p['pass'] else 'fails'}); {p['finding']}.")


def _short(v) -> str:
    return "nan" if v is None or v != v else f"{v:.4g}"
