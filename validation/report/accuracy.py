"""Time to accuracy: for each case, the least wall time in which each method reached an
error within the case's gate on its main error, and the least in which it met every
engineering gate of the case at a resolution and at every finer one, read from the
sweep. The engineering gates are one set for every method (SPH's engineering schemes,
the grid solvers and the peers); a graphics method judged on gates of its own takes no
part in that column. The sweep's runs each ran on one thread (SPH) or on the ranks their
results list (grid), so the times compare methods at the same core count."""

from __future__ import annotations

import math

from validation.case import case_names, get_case
from validation.report.analysis import by_method, error, reported
from validation.verdict import across


def cheapest_to(runs: list, target: float):
    """The run with the least wall time among those with error <= target, or None."""
    good = [r for r in runs if error(r) <= target]
    return min(good, key=lambda r: r["wall_s"]) if good else None


def engineering_gates(r: dict, skip: frozenset = frozenset()) -> list:
    """The gates of run ``r``'s result that are its case's engineering gates (the same
    metric and limit), other than the metrics in ``skip``. A grid solver is not judged on
    a metric measured against its own output, so its result lacks that gate."""
    case = {(g.metric, g.limit) for g in get_case(r["case"]).GATES if g.engineering}
    return [g for g in r.get("gates", [])
            if (g["metric"], g["limit"]) in case and g["metric"] not in skip]


def meets_every_gate(r: dict, skip: frozenset = frozenset()) -> bool:
    """Whether finished run ``r`` passes every engineering gate it is judged on at its
    resolution (:func:`engineering_gates`); a run with none meets none."""
    gates = engineering_gates(r, skip)
    return r.get("status") == "ok" and bool(gates) and all(g.get("pass") for g in gates)


def cheapest_to_every_gate(runs: list, skip: frozenset = frozenset()):
    """The run with the least wall time among those that meet every engineering gate at
    their resolution and at every finer one run (a gate holds at every finer resolution
    too, so a coarse run that passes by chance where a finer one fails does not count),
    or None."""
    good = [r for r in runs if all(meets_every_gate(q, skip) for q in runs
                                   if across(q) >= across(r))]
    return min(good, key=lambda r: r["wall_s"]) if good else None


def primary_gate(name: str):
    """The engineering gate on case ``name``'s primary error, or None."""
    case = get_case(name)
    return next((g for g in case.GATES if g.metric == case.PRIMARY and g.engineering),
                None)


def unconfirmed(runs: list) -> dict:
    """{metric: why}: the gated metrics that the verdict reports without judging them,
    their reference not confirmed by a second solver."""
    return {g["metric"]: g.get("note", "") for r in runs for g in r.get("gates", [])
            if g.get("verdict") == "not a gate"}


def _row(m: str, rs: list, limit: float, skip: frozenset) -> dict:
    best, every = cheapest_to(rs, limit), cheapest_to_every_gate(rs, skip)
    errors = [error(r) for r in rs if math.isfinite(error(r))]
    return {"method": m, "wall_s": best["wall_s"] if best else None,
            "across": across(best) if best else None,
            "best_error": min(errors) if errors else math.nan, "reported": reported(rs),
            "gated": any(engineering_gates(r) for r in rs),
            "every_gate_s": every["wall_s"] if every else None,
            "every_gate_across": across(every) if every else None}


def _fastest(rows: list, key: str):
    timed = [row for row in rows if row[key] is not None]
    return min(timed, key=lambda row: row[key])["method"] if timed else None


def time_to_accuracy(sweep: list) -> list:
    """For each case with a gate on its primary error: every method's least wall time to
    an error within that gate's limit (None where no resolution reached it, with the
    method's best error), and to a resolution that meets every engineering gate the
    method is judged on there and at every finer one; the fastest method to each. A
    method whose output is the reference of the primary error is listed for the other
    gates only (``reported`` false). ``note`` says why the limit is no gate where its
    reference is not confirmed; such a gate is not one of the gates to meet."""
    out = []
    for name in case_names(sets=True):
        runs = [r for r in sweep if r["case"] == name]
        gate = primary_gate(name)
        if not runs or gate is None:
            continue
        loose = unconfirmed(runs)
        rows = [_row(m, rs, gate.limit, frozenset(loose))
                for m, rs in by_method(runs).items()
                if reported(rs) or any(engineering_gates(r) for r in rs)]
        rows.sort(key=lambda row: (row["wall_s"] is None, row["wall_s"] or 0.0))
        out.append({"case": name, "metric": gate.metric, "limit": gate.limit, "rows": rows,
                    "note": loose.get(gate.metric, ""), "fastest": _fastest(rows, "wall_s"),
                    "fastest_every_gate": _fastest(rows, "every_gate_s")})
    return out
