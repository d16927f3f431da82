"""The regression tier: the metrics of the quick suite's gated SPH runs, stored per case in
``cases/<case>/regression.json`` and compared on every ``make test``. It is kept apart
from the accuracy gates: a gate asks whether a method is accurate enough, this asks
whether the code still gives what it gave.

Tolerances come from a measurement, not a guess. The runs are deterministic (the suite
finds them bitwise identical on 1 and 2 threads), so what can move a metric without a
change of the method is the order of floating-point operations: a new compiler, CPU or
summation order. ``make regression-update`` therefore runs each case twice, once as
usual (LLVM fast-math, which may reassociate sums) and once with strict IEEE arithmetic
(``fastmath=False``), and sets each metric's tolerance to ``MARGIN`` times the difference
between the two, with a floor of ``REL_FLOOR`` of the value.
"""

from __future__ import annotations

import dataclasses
import json
import math
import os

from validation.case import CASES_DIR, case_names
from validation.result import write_json

MARGIN = 10.0
REL_FLOOR = 1e-9
FILE = "regression.json"


def regression_jobs(cases=None) -> list:
    """The gated SPH runs of the quick suite (one per case, scheme and variant)."""
    from validation.plan import sweep_jobs

    return [j for j in sweep_jobs(True, cases) if j.solver == "sph" and j.gated]


def run_key(r: dict) -> str:
    """The name a run is stored under: its scheme, with ``+<variant>`` for a named variant
    other than ``plain``."""
    variant = r.get("variant") or "plain"
    return r["scheme"] + ("" if variant == "plain" else f"+{variant}")


def _tolerance(value, strict) -> float | None:
    if value is None or not math.isfinite(value):
        return None  # a NaN must stay NaN
    if strict is None or not math.isfinite(strict):
        return abs(value)  # round-off alone decides whether it is finite: 100%
    return max(MARGIN * abs(value - strict), REL_FLOOR * abs(value), 1e-300)


def _entry(r: dict, strict: dict) -> dict:
    metrics = {}
    for name, value in sorted(r.get("metrics", {}).items()):
        other = strict.get("metrics", {}).get(name)
        metrics[name] = {"value": value, "tolerance": _tolerance(value, other),
                         "strict_ieee": other}
    return {"dx": r["params"]["dx"], "status": r["status"], "metrics": metrics}


def update(cases=None) -> int:
    """Run the regression runs with and without fast-math and rewrite each case's file."""
    from validation.suite import code_digest, run_all

    jobs = regression_jobs(cases)
    strict_jobs = [dataclasses.replace(j, out=j.out + "-strict-ieee", scheme_overrides={
        **j.scheme_overrides, "fastmath": False}) for j in jobs]
    workers = os.cpu_count() or 1
    digest = code_digest()
    results = run_all(jobs + strict_jobs, digest, "", workers)
    base, strict = results[: len(jobs)], results[len(jobs):]
    for name in cases or case_names():
        entries = {run_key(r): _entry(r, s) for r, s in zip(base, strict, strict=True)
                   if r["case"] == name}
        write_json(CASES_DIR / name / FILE, {
            "about": "metrics of the quick suite's gated SPH runs; tolerance = "
                     f"{MARGIN:g} x |fast-math - strict IEEE|, at least {REL_FLOOR:g} "
                     "relative (validation/regression.py); rewritten by "
                     "make regression-update",
            "code": digest, "runs": entries})
        print(f"wrote {CASES_DIR / name / FILE}")
    return 0


def stored(name: str) -> dict | None:
    path = CASES_DIR / name / FILE
    return json.loads(path.read_text()) if path.exists() else None


def drift(name: str, results: list) -> list[str]:
    """One line per stored value that ``results`` (result dicts) no longer reproduce:
    expected, got and tolerance."""
    data = stored(name)
    if data is None:
        return [f"{name}: no {FILE}; run make regression-update"]
    out = []
    for scheme, want in data["runs"].items():
        got = next((r for r in results if r["case"] == name and r["solver"] == "sph"
                    and run_key(r) == scheme and math.isclose(r["params"]["dx"], want["dx"])),
                   None)
        if got is None:
            out.append(f"{name} {scheme}: no run at dx = {want['dx']:g} in the results")
            continue
        if got["status"] != want["status"]:
            out.append(f"{name} {scheme}: status expected {want['status']}, got "
                       f"{got['status']}")
        for metric, w in want["metrics"].items():
            value = got.get("metrics", {}).get(metric)
            out += _check(f"{name} {scheme} {metric}", w, value)
    return out


def _check(label: str, want: dict, value) -> list[str]:
    exp, tol = want["value"], want["tolerance"]
    if exp is None or tol is None:
        ok = value is None or not math.isfinite(value)
    else:
        ok = value is not None and math.isfinite(value) and abs(value - exp) <= tol
    return [] if ok else [f"{label}: expected {exp!r}, got {value!r}, tolerance {tol!r}"]

