"""What a case's verdict stands on: its known-failure ledger,
``cases/<name>/known_failures.toml``, and ``cases/<name>/verdict.toml``, which names the
quantity behind each gated metric on which two solvers are compared, the metrics
measured against another solver's output, and the noise floor below which an error shows
no convergence.

A known failure names a method (``sph-wcsph``, ``sph-muller+clamped``, ``gerris``...), a
gated metric, the cause in physical terms and how the cause was established, and one
level per resolution at which it fails: the run's status, the measured value (of the
metric when the run ended ``ok``, of its ``unfinished`` fraction when it did not) and
the measured spread of that value between builds. The bound the failure may not exceed
is the value plus its spread. ``python -m validation ledger`` writes the levels from a
``reports/results.json`` and keeps the hand-written cause (:func:`write_ledgers`).
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, field
from functools import cache

from validation.case import CASES_DIR
from validation.params import InputError

FILE = "verdict.toml"
LEDGER = "known_failures.toml"
SUITES = ("full", "quick")
SAME_LEVEL = 1e-3  # resolutions within this relative gap are the same level


def same_level(a: float, b: float) -> bool:
    return abs(a - b) <= SAME_LEVEL * max(abs(a), abs(b))


@dataclass(frozen=True)
class Level:
    """A known failure at one resolution, as measured."""

    across: float
    status: str
    value: float
    spread: float
    spread_from: str
    suite: str = "full"  # the suite whose runs it was measured in: full or quick
    also: tuple = ()  # statuses other builds ended with when it was measured

    @property
    def bound(self) -> float:
        """The measured value plus its measured spread."""
        return self.value + self.spread

    def quantity(self, run: dict, metric: str) -> float:
        """What the bound limits in ``run``: the metric of a run that ended ``ok``, its
        unfinished fraction otherwise."""
        key = metric if self.status == "ok" else "unfinished"
        v = run.get("metrics", {}).get(key)
        return math.nan if v is None else float(v)


@dataclass(frozen=True)
class KnownFailure:
    method: str
    metric: str
    cause: str
    established: str
    levels: tuple = ()
    peer: str = ""

    def level(self, across: float, suite: str = "full") -> Level | None:
        return next((lv for lv in self.levels if same_level(lv.across, across)
                     and lv.suite == suite), None)


@dataclass(frozen=True)
class CaseVerdict:
    """The contents of one case's ``verdict.toml`` (empty when it has none)."""

    known: tuple = ()
    agreement: dict = field(default_factory=dict)  # metric -> {"metric"|"series", ...}
    measured_against: dict = field(default_factory=dict)  # metric -> solver
    noise_floor: float = 0.0
    noise_why: str = ""

    def known_failure(self, method: str, metric: str) -> KnownFailure | None:
        return next((k for k in self.known if k.method == method and k.metric == metric),
                    None)


def _need(entry: dict, key: str, where: str):
    if key not in entry:
        raise InputError(f"{where}: missing '{key}'")
    return entry[key]


def _level(entry: dict, where: str) -> Level:
    status = _need(entry, "status", where)
    if status not in ("ok", "diverged", "failed", "over_budget"):
        raise InputError(f"{where}: status must be one of ok, diverged, failed, "
                         f"over_budget; got {status!r}")
    spread = float(_need(entry, "spread", where))
    if not spread >= 0:
        raise InputError(f"{where}: spread must be a number >= 0, got {spread!r}")
    suite = entry.get("suite", "full")
    if suite not in SUITES:
        raise InputError(f"{where}: suite must be one of {', '.join(SUITES)}; got {suite!r}")
    also = tuple(entry.get("other_builds_ended", ()))
    return Level(float(_need(entry, "across", where)), status,
                 float(_need(entry, "value", where)), spread,
                 str(_need(entry, "spread_from", where)), suite, also)


def parse(data: dict, name: str, ledger: dict | None = None) -> CaseVerdict:
    """A :class:`CaseVerdict` from the parsed TOML of case ``name``; an ``InputError``
    naming the entry and field that is wrong."""
    known = []
    for k, entry in enumerate((ledger or {}).get("known_failure", [])):
        where = f"cases/{name}/{LEDGER}: known_failure {k + 1}"
        levels = tuple(_level(lv, f"{where}, level {j + 1}")
                       for j, lv in enumerate(entry.get("level", [])))
        known.append(KnownFailure(_need(entry, "method", where), _need(entry, "metric", where),
                                  _need(entry, "cause", where),
                                  _need(entry, "established", where), levels,
                                  entry.get("peer", "")))
    floor = data.get("convergence", {})
    return CaseVerdict(tuple(known), dict(data.get("agreement", {})),
                       dict(data.get("measured_against", {})),
                       float(floor.get("noise_floor", 0.0)), floor.get("why", ""))


def read_toml(name: str, file: str) -> dict:
    """The parsed ``cases/<name>/<file>``; {} when there is none."""
    path = CASES_DIR / name / file
    if not path.exists():
        return {}
    try:
        return tomllib.loads(path.read_text())
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"cases/{name}/{file}: {exc}") from None


@cache
def case_verdict(name: str) -> CaseVerdict:
    return parse(read_toml(name, FILE), name, read_toml(name, LEDGER))


def _toml_value(v) -> str:
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, float):
        return "nan" if v != v else repr(v)
    if isinstance(v, list | tuple):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    return str(v)


def render_ledger(entries: list) -> str:
    """The text of a ``known_failures.toml`` holding ``entries`` (dicts in the TOML's
    layout: the entry's fields and a list of ``level`` tables)."""
    lines = ["# Known failures of this case: written by `python -m validation ledger` from a",
             "# validate's results (the levels, as measured); cause, established and peer",
             "# are written by hand and kept. Bound = value + spread (validation/ledger.py).",
             ""]
    for e in entries:
        lines.append("[[known_failure]]")
        lines += [f"{k} = {_toml_value(e[k])}" for k in ("method", "metric", "cause",
                                                          "established", "peer") if k in e]
        for lv in e["level"]:
            lines += ["", "[[known_failure.level]]"]
            lines += [f"{k} = {_toml_value(v)}" for k, v in lv.items()]
        lines.append("")
    return "\n".join(lines)


def run_id(r: dict) -> str:
    """What tells a run apart in ``results``: its folder, or for a committed grid result
    its case, method and resolution."""
    from validation.verdict import across, method

    return r.get("out") or f"{r['case']}:{method(r)}:{across(r):g}"


def failing(results: list) -> dict:
    """{(case, method, metric): [(run, gate)]} of the counted gates of judged results
    that fail."""
    from validation.verdict import method

    out: dict = {}
    for r in results:
        for g in r.get("gates", []):
            if g.get("counts") and not g["pass"]:
                out.setdefault((r["case"], method(r), g["metric"]), []).append((r, g))
    return out


def _ran(results: list) -> dict:
    """{(case, method): [resolutions]} of the sweep runs in ``results``."""
    from validation.verdict import across, method

    out: dict = {}
    for r in results:
        if r.get("group") == "sweep":
            out.setdefault((r["case"], method(r)), []).append(across(r))
    return out


def write_ledgers(results: list, spreads: dict, suite: str) -> list:
    """Rewrite every case's ledger from the failing counted gates of judged ``results``:
    one level per failing resolution, its spread from ``spreads`` ({(run folder,
    quantity): (spread, how it was measured)}), the hand-written fields of an existing
    entry kept, and its levels of the other ``suite`` (full or quick) and at resolutions
    these results did not run kept as they are. Returns the paths written."""
    from validation.case import case_names
    from validation.verdict import across

    found, ran = failing(results), _ran(results)
    written = []
    for name in case_names():
        old = {(e["method"], e["metric"]): e
               for e in read_toml(name, LEDGER).get("known_failure", [])}
        keys = sorted({k[1:] for k in found if k[0] == name} | set(old))
        entries = []
        for meth, metric in keys:
            e = dict(old.get((meth, metric), {"cause": "", "established": ""}),
                     method=meth, metric=metric)
            levels = [lv for lv in e.get("level", []) if lv.get("suite", "full") != suite
                      or not any(same_level(lv["across"], a) for a in ran.get((name, meth),
                                                                              []))]
            for r, _ in found.get((name, meth, metric), []):
                quantity = metric if r["status"] == "ok" else "unfinished"
                value = r["metrics"].get(quantity)
                s, how = spreads.get((run_id(r), quantity), (0.0, "not measured"))
                level = {"suite": suite, "across": round(across(r), 6), "status": r["status"],
                         "value": math.nan if value is None else float(value),
                         "spread": float(s), "spread_from": how}
                other = sorted(set(spreads.get((run_id(r), "statuses"), ())) - {r["status"]})
                levels.append(dict(level, other_builds_ended=other) if other else level)
            if levels:
                entries.append(dict(e, level=sorted(levels, key=lambda lv: (
                    lv.get("suite", "full"), lv["across"]))))
        path = CASES_DIR / name / LEDGER
        if entries or path.exists():
            path.write_text(render_ledger(entries))
            written.append(path)
    return written


GRID_SPREAD = ("one build: the grid solvers run on one rank are deterministic (their runs of "
               "the quick suite reproduced every metric of the committed runs of the same "
               "meshes exactly)")


def measure_spreads(results: list, workers: int = 0) -> dict:
    """{(run, quantity): (spread, how)} for the quantity each failing counted gate of
    judged ``results`` is bounded on, and {(run, "statuses"): statuses the builds ended
    with}: each failing SPH run again in the builds of
    :data:`validation.regression.BUILDS` (reused when already run), the spread the
    largest distance of a build's value from the host build's."""
    from validation.plan import sph_job
    from validation.regression import BUILDS, resolved, run_builds, spread

    runs, quantities = {}, {}
    for (_, _, metric), rows in sorted(failing(results).items()):
        for r, _ in rows:
            quantity = metric if r["status"] == "ok" else "unfinished"
            runs[run_id(r)] = r
            quantities.setdefault(run_id(r), set()).add(quantity)
    out = {}
    sph = [r for r in runs.values() if r["solver"] == "sph"]
    jobs = [sph_job(r["case"], r["scheme"], r["params"]["dx"], r["scheme_overrides"])
            for r in sph]
    builds = run_builds(jobs, workers) if jobs else {}
    how = f"largest distance from the host build's value in the builds {', '.join(BUILDS)}"
    for k, r in enumerate(sph):
        for q in quantities[run_id(r)]:
            values = [b[k].get("metrics", {}).get(q) for b in builds.values()]
            out[run_id(r), q] = (resolved(spread(values), values[0]), how)
        out[run_id(r), "statuses"] = tuple(sorted({b[k]["status"] for b in builds.values()}))
    for r in runs.values():
        if r["solver"] != "sph":
            out.update({(run_id(r), q): (resolved(0.0, r["metrics"].get(q)), GRID_SPREAD)
                        for q in quantities[run_id(r)]})
    return out
