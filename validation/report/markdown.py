"""``python -m validation report --markdown docs/results.md``: the measured tables of a
``reports/results.json`` as Markdown, for the README and the docs. Every figure in it is
read from the results; nothing is typed by hand."""

from __future__ import annotations

import math
from pathlib import Path

from validation.case import case_names, get_case
from validation.report import analysis as A
from validation.report.blocks import dfsph_block, variants_block
from validation.rescore import peer_text


def _num(v) -> str:
    return "—" if v is None or (isinstance(v, float) and not math.isfinite(v)) else f"{v:.4g}"


def _gates(runs: list) -> list[str]:
    lines = ["| case | method | across | status | metric | value | limit | verdict |",
             "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in runs:
        for g in (g for g in r["gates"] if g.get("counts")):
            bound = f" ({bound_text(g)})" if g.get("bound") is not None else ""
            lines.append(f"| {r['case']} | {A.method(r)} | {_num(A.across(r))} | "
                         f"{r['status']} | {g['metric']} | {_num(g['value'])} | "
                         f"{_num(g['limit'])} | {g['verdict']}{bound} |")
    return lines


def bound_text(g: dict) -> str:
    """The ledger's bound on a gate, naming what it bounds when that is not the gate's own
    metric (a run that did not finish is bounded on how early it stopped)."""
    what = "" if g.get("bounded", g["metric"]) == g["metric"] else f"{g['bounded']} "
    return f"bound {what}{_num(g['bound'])}"


def _known(runs: list) -> list[str]:
    """Each known failure with its cause and how the cause was established, its levels
    together."""
    lines = []
    for k in A.known_groups(runs):
        g = k["gate"]
        levels = "; ".join(f"{_num(A.across(r))} across, {r['status']}, {_num(lv['value'])}"
                           for r, lv in k["levels"])
        lines.append(f"- {k['case']}, {k['method']}, `{k['metric']}` ({levels}): {g['cause']} "
                     f"Established by: {g['established']}"
                     + (f" Peer: {g['peer']}" if g.get("peer") else "")
                     + (f" Its peer: {peer_text(g['peer_result'])}" if "peer_result" in g
                        else ""))
    return lines


def _peers(rows: list) -> list[str]:
    if not rows:
        return ["No case was run by a peer code and by its counterpart in these results."]
    lines = ["| case | metric | this suite | peer | across | ours | peer's | compared | "
             "difference | limit | solutions |", "| --- " * 11 + "|"]
    for c in rows:
        cells = [f"{_num(v)} ({st}, {'pass' if ok else 'fail'})" for v, st, ok in
                 zip(c["values"], c["statuses"], c["passes"], strict=True)]
        lines.append(f"| {c['case']} | {c['metric']} | {c['methods'][0]} | {c['methods'][1]} "
                     f"| {_num(c['across'][0])}, {_num(c['across'][1])} | {cells[0]} | "
                     f"{cells[1]}{': ' + c['note'] if c['note'] else ''} | {c['measured']} | "
                     f"{_num(c['difference'])} | {_num(c['limit'])} | "
                     f"{'agree' if c['agree'] else 'differ'} |")
    return lines


def _cross(rows: list) -> list[str]:
    lines = ["| case | metric | interFoam | Gerris | cells across (interFoam, Gerris) | "
             "compared | difference | limit | verdict |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for c in rows:
        lines.append(f"| {c['case']} | {c['metric']} | {_num(c['values'][0])} | "
                     f"{_num(c['values'][1])} | {_num(c['across'][0])}, {_num(c['across'][1])} | "
                     f"{c['measured']} | {_num(c['difference'])} | {_num(c['limit'])} | "
                     f"{'cross-checked' if c['agree'] else 'not cross-checked'} |")
    return lines


def _case(name: str, runs: list) -> list[str]:
    case = get_case(name)
    groups = A.by_method(runs)
    lines = [f"### {name}", "", f"Main error: `{case.PRIMARY}` "
             f"({case.METRICS[case.PRIMARY]}).", "",
             "| method | across | status | " + " | ".join(case.METRICS) + " | wall s |",
             "| --- | --- | --- | " + " | ".join("---" for _ in case.METRICS) + " | --- |"]
    for m, rs in groups.items():
        for r in rs:
            vals = " | ".join(_num(r.get("metrics", {}).get(k)) for k in case.METRICS)
            lines.append(f"| {m} | {_num(A.across(r))} | {r['status']} | {vals} | "
                         f"{_num(r.get('wall_s'))} |")
    floor, _ = A.noise_floor(case)
    lines += ["", "| method | observed order | levels | span | expected |",
              "| --- | --- | --- | --- | --- |"]
    for m, rs in ((m, rs) for m, rs in groups.items() if A.reported(rs)):
        c = A.observed_order(rs, floor)
        order = (f"{_num(c['order'])} ± {_num(c['stderr'])}" if not c["reason"] else
                 f"not shown: {c['reason']}")
        lines.append(f"| {m} | {order} | {c['points']} | {_num(c['span'])} | "
                     f"{_num(A.expected_order(case, rs)[0])} |")
    return lines + [""]


def markdown(data: dict) -> str:
    """The gate table and each case's metrics and observed orders, from ``data``."""
    sweep = [r for r in data["runs"] if r.get("group") == "sweep"]
    s = data["summary"]
    out = ["# Measured results", "",
           f"Generated by `python -m validation report --markdown` from `reports/results.json` "
           f"(code {s.get('code', '?')}, {'quick' if s.get('quick') else 'full'} suite, "
           f"{s.get('runs', len(data['runs']))} runs; interFoam: {s.get('interfoam_source')}).",
           "", "## Gates", "", "Every gate that counts: at the gate resolution and every "
           "finer one; a known failure is within the bound of its case's ledger.", "",
           *_gates(sweep), "", "## Known failures and their causes", "",
           *(_known(sweep) or ["None."]), "", "## The two grid solvers against each other",
           "", "Each at its gated mesh, compared on the solution behind each gated metric, "
           "signed; they agree within the stricter of the two solvers' limits.", "",
           *_cross(data.get("cross_check", [])), "", "## SPH against its peer", "",
           "Each of this suite's schemes beside the peer implementation of the same method in "
           "another SPH code, both at the gate resolution, the peer running the case's own "
           "particles and parameters with its own equations; solutions compared as the grid "
           "solvers' are, within the gate's limit.", "", *_peers(data.get("peer_check", [])),
           "", "## Scheme variants", "",
           variants_block(data), "", "## DFSPH and time to accuracy", "", dfsph_block(data),
           "", "## Cases", ""]
    for name in case_names(sets=True):
        runs = [r for r in sweep if r["case"] == name]
        if runs:
            out += _case(name, runs)
    return "\n".join(out) + "\n"


def write_markdown(data: dict, path: Path, blocks=(),
                   bench_file: Path = Path("reports") / "bench.json",
                   picture: Path | None = None) -> Path:
    """``path`` from ``data``; then the generated blocks of each file of ``blocks``
    (:func:`validation.report.blocks.write_blocks`; a single path is one file)."""
    from validation.report.blocks import write_blocks

    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(markdown(data))
    files = [blocks] if isinstance(blocks, (str, Path)) else list(blocks)
    write_blocks(data, files, picture, bench_file)
    return path
