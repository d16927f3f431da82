"""The suite's verdict, from the results of a validate: which gates count, and each counted
gate judged against its case's known-failure ledger (:mod:`validation.ledger`).

* A gate counts at the gate resolution and at every finer resolution of the sweep (a
  method that gets worse when refined has not passed), and at the coarser ones too when
  it is marked ``every_level``. A gate on a run that did not end ``ok`` fails.
* A metric measured against a solver's own output is not reported for that solver, and a
  metric measured against a grid reference that the second grid solver does not confirm
  (:func:`validation.rescore.cross_check`) is reported but is not a gate.
* Each counted gate is ``pass``, ``known failure`` (within the ledger's bound), ``beyond
  bound``, ``new failure`` (not in the ledger, or failing with another status than the
  ledger's) or ``fixed`` (it passes where the ledger records a failure). The suite exits 1
  on any of the last three, so a new failure never hides among the known ones and a fix
  makes the ledger shrink.
"""

from __future__ import annotations

import math

from validation.ledger import bounded_metric, case_verdict, same_level
from validation.rescore import cross_check, peer_check, peer_result
from validation.solvers.registry import of

RED = ("new failure", "beyond bound", "fixed")


def method(r: dict) -> str:
    """A run's method as its solver names it: the grid solver, ``sph-<scheme>`` (with
    ``+<variant>`` for a named variant other than ``plain``), ``<peer>-<scheme>``."""
    return of(r).method(r)


def across(r: dict) -> float:
    """Resolution: particles or cells across the case's length scale."""
    return of(r).across(r)


def without_self_reference(r: dict) -> dict:
    """``r`` without the metrics its case measures against ``r``'s own solver (a gap of 0
    to itself earns no order, no time to accuracy and no gate)."""
    own = [m for m, solver in case_verdict(r["case"]).measured_against.items()
           if solver == r["solver"] and m in r.get("metrics", {})]
    if not own:
        return r
    why = "measured against this solver's own output: not reported for it"
    return dict(r, metrics={k: (None if k in own else v) for k, v in r["metrics"].items()},
                metric_notes={**r.get("metric_notes", {}), **dict.fromkeys(own, why)},
                gates=[g for g in r.get("gates", []) if g["metric"] not in own])


def unconfirmed(cross: list, results: list) -> dict:
    """{(case, metric): reason} for each metric measured against a grid solver's output
    that the other grid solver does not confirm on the solution."""
    out = {}
    for name in {r["case"] for r in results}:
        for metric, solver in case_verdict(name).measured_against.items():
            row = next((c for c in cross if c["case"] == name and c["metric"] == metric), None)
            if row is None:
                out[name, metric] = (f"its reference, {solver}'s output, has no second grid "
                                     "solver's run to confirm it: reported, not a gate")
            elif not row["agree"]:
                out[name, metric] = (f"its reference, {solver}'s output, is not confirmed by "
                                     f"the other grid solver (solutions {row['difference']:.3g}"
                                     f" apart, limit {row['limit']:.3g}): reported, not a gate")
    return out


def _gated_levels(results: list) -> dict:
    return {(r["case"], method(r)): across(r) for r in results
            if r.get("group") == "sweep" and r.get("gated")}


def counts(r: dict, g: dict, gated: dict) -> bool:
    """Whether gate ``g`` of run ``r`` counts: at the gated resolution and every finer
    one of the sweep, and at every level for an ``every_level`` gate; never for a peer
    code's run, a second opinion that the report shows beside the verdict."""
    if r.get("group") != "sweep" or not of(r).judged:
        return False
    if r.get("gated") or g.get("every_level"):
        return True
    level = gated.get((r["case"], method(r)))
    return level is not None and across(r) > level and not same_level(across(r), level)


def judge_gate(r: dict, g: dict, suite: str = "full") -> dict:
    """The verdict on counted gate ``g`` of run ``r`` against the case's ledger levels
    of ``suite`` (full or quick)."""
    known = case_verdict(r["case"]).known_failure(method(r), g["metric"])
    level = known.level(across(r), suite) if known else None
    if g["pass"]:
        if level is None:
            return {"verdict": "pass"}
        return {"verdict": "fixed", "note": "the ledger records a failure here: remove it"}
    if level is None:
        return {"verdict": "new failure", "note": f"run {r['status']}: "
                f"{r.get('reason') or 'the gate fails'}" if r["status"] != "ok" else ""}
    out = {"cause": known.cause, "established": known.established,
           "peer": level.peer or known.peer, "finding": level.finding,
           "bound": level.bound, "bounded": bounded_metric(g["metric"], level.status)}
    if r["status"] in level.also:
        return dict(out, verdict="known failure", note=f"the run ended {r['status']}, as "
                    "another build did when the ledger was measured")
    if r["status"] != level.status:
        return dict(out, verdict="new failure", note=f"the run ended {r['status']}, the "
                    f"ledger's {level.status}")
    value = level.quantity(r, g["metric"])
    if math.isnan(value) and (math.isnan(level.value) or level.not_computed_in):
        return dict(out, verdict="known failure", note=f"{out['bounded']} not computed, "
                    "as recorded")
    if not value <= level.bound:
        return dict(out, verdict="beyond bound", note=f"{out['bounded']} {value:.4g} above "
                    f"the bound {level.bound:.4g}")
    return dict(out, verdict="known failure")


def judge(results: list, quick: bool = False) -> tuple[list, list, list]:
    """(the results with every gate marked ``counts`` and, where it counts, given its
    verdict against the ledgers' levels of the full or the ``quick`` suite, and a failing
    one of this suite's its peer's result; the grid cross-check rows; the rows of each
    scheme against its peer)."""
    results = [without_self_reference(r) for r in results]
    cross = cross_check([r for r in results if r.get("group") == "sweep"])
    not_gates = unconfirmed(cross, results)
    gated = _gated_levels(results)
    out = []
    for r in results:
        gates = []
        for g in r.get("gates", []):
            g = dict(g, status=r["status"], counts=counts(r, g, gated))
            reason = not_gates.get((r["case"], g["metric"]))
            if g["counts"] and reason:
                g.update(counts=False, verdict="not a gate", note=reason)
            elif g["counts"]:
                g.update(judge_gate(r, g, "quick" if quick else "full"))
            gates.append(g)
        out.append(dict(r, gates=gates))
    second = peer_check([r for r in out if r.get("group") == "sweep"])
    for r in out:
        for g in r["gates"]:
            if g["counts"] and not g["pass"] and of(r).own:
                g["peer_result"] = peer_result(second, r, g["metric"])
    return out, cross, second


def tally(results: list) -> dict:
    """How many counted gates have each verdict."""
    found: dict = {}
    for _, g in counted(results):
        found[g["verdict"]] = found.get(g["verdict"], 0) + 1
    return found


def counted(results: list, verdicts=None) -> list:
    """(run, gate) for every counted gate (with one of ``verdicts`` when given)."""
    return [(r, g) for r in results for g in r.get("gates", []) if g.get("counts")
            and (verdicts is None or g["verdict"] in verdicts)]


def stale(results: list, quick: bool = False, outside=()) -> list:
    """Ledger levels of this suite (full or ``quick``) that no counted gate of judged
    ``results`` meets, for the cases in them: each a line saying what to remove (a
    changed sweep, or a gate that no longer counts, leaves the ledger wrong). A level of
    a run in ``outside`` ((case, method, resolution across): a run the job left out)
    is not judged."""
    suite = "quick" if quick else "full"
    seen: dict = {}
    for r, g in counted(results):
        seen.setdefault((r["case"], method(r), g["metric"]), []).append(across(r))
    lines = []
    for name in sorted({r["case"] for r in results if r.get("group") == "sweep"}):
        for k in case_verdict(name).known:
            left = [a for c, m, a in outside if (c, m) == (name, k.method)]
            met = seen.get((name, k.method, k.metric), [])
            for lv in k.levels:
                if lv.suite == suite and not any(same_level(lv.across, a)
                                                 for a in met + left):
                    lines.append(f"{name} {k.method} {k.metric} at {lv.across:g} across: "
                                 "in the ledger, but no counted gate of this suite is there")
    return lines


def failure_table(rows: list) -> str:
    """The CLI's table of (run, gate) rows, with the run's status and the verdict."""
    lines = [f"  {'case':18s} {'method':24s} {'across':>7s} {'status':9s} {'metric':20s} "
             f"{'value':>9s} {'limit':>7s}  verdict"]
    for r, g in rows:
        value = g["value"]
        shown = "nan" if value is None or not math.isfinite(value) else f"{value:.4g}"
        lines.append(f"  {r['case']:18s} {method(r):24s} {across(r):7.4g} {r['status']:9s} "
                     f"{g['metric']:20s} {shown:>9s} {g['limit']:7.4g}  {g['verdict']}"
                     + (f": {g['note']}" if g.get("note") else ""))
    return "\n".join(lines)
