"""``python -m validation report --markdown docs/results.md``: the measured tables of a
``reports/results.json`` as Markdown, for the README and the docs. Every figure in it is
read from the results; nothing is typed by hand."""

from __future__ import annotations

import math
from pathlib import Path

from validation.case import case_names, get_case
from validation.report import analysis as A
from validation.rescore import peer_text
from validation.solvers.registry import of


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


def _variants(runs: list) -> list[str]:
    """Each scheme's variants table: a row per variant, a column per case, each cell the
    case's main error at its gate resolution and the run's status."""
    lines = []
    for t in A.variants_table(runs, Path("reports")):
        lines += [f"Scheme `{t['scheme']}`, at each case's gate resolution (main error, "
                  "status):", "",
                  "| variant | " + " | ".join(t["cases"]) + " |",
                  "| --- | " + " | ".join("---" for _ in t["cases"]) + " |"]
        for row in t["rows"]:
            cells = []
            for c in row["cells"]:
                if "note" in c:
                    cells.append(c["note"])
                elif c["status"] == "ok":
                    cells.append(f"{c['metric']} {_num(c['error'])}")
                else:
                    reached = 1 - (c.get("unfinished") or 1.0)
                    cells.append(f"{c['status']} at {100 * reached:.0f}% of t_end")
            lines.append(f"| {row['variant']} | " + " | ".join(cells) + " |")
        lines.append("")
    return lines


def _every_level(runs: list) -> list[str]:
    """One line per gate that counts at every resolution: how many runs met it."""
    seen: dict = {}
    for r in runs:
        for g in r.get("gates", []):
            if g.get("every_level"):
                key = (r["case"], A.method(r), g["metric"])
                seen.setdefault(key, []).append((A.across(r), g["pass"]))
    return [f"- {case}, {m}: `{metric}` met at {sum(ok for _, ok in v)} of {len(v)} "
            f"resolutions ({', '.join(f'{n:.3g}' for n, _ in sorted(v))} across)"
            for (case, m, metric), v in sorted(seen.items())]


def _maps(data: dict) -> list[str]:
    from validation.report import stability_counts

    lines = []
    for _, title, found in stability_counts(data["runs"], data["summary"].get("quick")):
        lines.append(f"- {title}: " + ", ".join(f"{k} {v}" for k, v in found.items()))
    return lines


def variants_block(data: dict) -> str:
    """The measured part of the README's section on scheme variants."""
    sweep = [r for r in data["runs"] if r.get("group") == "sweep"]
    s = data["summary"]
    return "\n".join([
        f"Measured by `make validate` (code {s.get('code', '?')}, "
        f"{'quick' if s.get('quick') else 'full'} suite):", "", *_variants(sweep),
        "Gates that count at every resolution:", "", *_every_level(sweep), "",
        "Stability maps (runs in each class):", "", *_maps(data)])


def _time_to_accuracy(sweep: list) -> list[str]:
    lines = ["| case | error within | fastest | every method: wall s (across) |",
             "| --- | --- | --- | --- |"]
    for t in A.time_to_accuracy(sweep):
        cells = "; ".join(
            f"{row['method']} {_num(row['wall_s'])} s ({_num(row['across'])})"
            if row["wall_s"] is not None else
            f"{row['method']} not reached (best {_num(row['best_error'])})" for row in t["rows"])
        note = " (reported, not a gate: its reference is unconfirmed)" if t["note"] else ""
        lines.append(f"| {t['case']} | {t['metric']} <= {_num(t['limit'])}{note} | "
                     f"{t['fastest'] or 'none reached it'} | {cells} |")
    return lines


def dfsph_block(data: dict) -> str:
    """The measured part of the README's section on dfsph: each case at its gate
    resolution, and the time to accuracy of every method."""
    sweep = [r for r in data["runs"] if r.get("group") == "sweep"]
    s = data["summary"]
    lines = [f"Measured by `make validate` (code {s.get('code', '?')}, "
             f"{'quick' if s.get('quick') else 'full'} suite), `dfsph` at each case's gate "
             "resolution:", "",
             "| case | across | status | main error | gates met | mean iterations (density, "
             "divergence) | steps | wall s |", "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in (r for r in sweep if r["scheme"] == "dfsph" and r.get("gated") and of(r).own):
        gates = [g for g in r["gates"] if g.get("counts")]
        it = r.get("solver_iterations", {})
        mean = ", ".join(_num(it.get(k, {}).get("mean")) for k in
                         ("density_iterations", "divergence_iterations"))
        lines.append(f"| {r['case']} | {_num(A.across(r))} | {r['status']} | "
                     f"{get_case(r['case']).PRIMARY} {_num(A.error(r))} | "
                     f"{sum(g['pass'] for g in gates)} of {len(gates)} | {mean} | "
                     f"{r.get('steps')} | {_num(r.get('wall_s'))} |")
    return "\n".join(lines + ["", "Time to accuracy, every method, from the same sweep:", "",
                              *_time_to_accuracy(sweep)])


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
    for name in case_names():
        runs = [r for r in sweep if r["case"] == name]
        if runs:
            out += _case(name, runs)
    return "\n".join(out) + "\n"


BEGIN, END = "<!-- measured variants: begin -->", "<!-- measured variants: end -->"
SPEED = ("<!-- measured speed: begin -->", "<!-- measured speed: end -->")
DFSPH = ("<!-- measured dfsph: begin -->", "<!-- measured dfsph: end -->")


def speed_block(bench: dict) -> str:
    """The measured part of the README's speed section, from ``reports/bench.json``:
    every target with its figure, and the roofline's bandwidth, flop rate and step
    multiple at each thread count."""
    m = bench.get("machine", {})
    lines = [f"Measured by `make bench`{' (quick: a pipeline check)' if bench.get('quick') else ''}"
             f" on {m.get('cpu', '?')}, {m.get('cores', '?')} cores:", "",
             "| target | measured | limit | met |", "| --- | --- | --- | --- |"]
    for name, v in bench.get("verdicts", {}).items():
        target = bench.get("targets", {}).get(name.split(" ")[0], {})
        limit = f"{target.get('bound', '')} {_num(target.get('limit'))}" if target else "—"
        met = "yes" if v.get("met") else "no"
        if v.get("front_no_worse") is False:
            met += ", front error worse"
        lines.append(f"| {name} | {_num(v.get('value'))} | {limit} | {met} |")
    roof = bench.get("roofline")
    if roof:
        lines += ["", "| threads | bandwidth (GB/s) | peak flop rate (GFLOP/s) | pair loops' "
                  "flop rates (GFLOP/s) | step / roofline bound | step / bound with the peak "
                  "rate |", "| --- | --- | --- | --- | --- | --- |"]
        for t, mult in roof["step_multiple"].items():
            loops = ", ".join(f"{k} {_num(v / 1e9)}"
                              for k, v in roof.get("pair_loop_flops_per_s", {}).get(t, {}).items())
            lines.append(f"| {t} | {_num(roof['bandwidth_bytes_per_s'][t] / 1e9)} | "
                         f"{_num(roof['flops_per_s'][t] / 1e9)} | {loops or '—'} | {_num(mult)} | "
                         f"{_num(roof.get('step_multiple_peak', {}).get(t))} |")
    fusion = bench.get("fused_pass")
    if fusion:
        lines += ["", "| fused pass, threads | two passes (s per step) | fused (s per step) | "
                  "speed-up |", "| --- | --- | --- | --- |"]
        for r in fusion["speed"]:
            lines.append(f"| {r['threads']} | {_num(r['two_passes']['s_per_step'])} | "
                         f"{_num(r['fused']['s_per_step'])} | {_num(r['speedup'])} |")
        diffs = [f"{name} {m} {_num(d)}" for name, row in fusion["accuracy"].items()
                 for m, d in row["relative_difference"].items()]
        lines += ["", "Relative change of the gated metrics with the fused pass: "
                  + "; ".join(diffs) + "."]
    lines += _trials_lines(bench.get("loop_trials") or {})
    lines += _scaling_lines(bench.get("scaling") or {})
    lines += _blocking_lines(bench.get("record_blocking") or {})
    return "\n".join(lines)


def _trials_lines(tried: dict) -> list:
    """One row per loop option: its speed-up over the loops without it at each thread
    count, the largest relative change of a gated metric, and whether wcsph has it by
    default."""
    if not tried:
        return []
    threads = [r["threads"] for r in next(iter(tried.values()))["speed"]]
    lines = ["", "| loop option | " + " | ".join(f"speed-up, {t} thread(s)" for t in threads)
             + " | largest change of a gated metric | wcsph's default |",
             "| --- |" + " --- |" * (len(threads) + 2)]
    for t in tried.values():
        opt = ", ".join(f"{k}={v}" for k, v in t["options"].items())
        ups = " | ".join(_num(r["speedup"]) for r in t["speed"])
        lines.append(f"| {opt} | {ups} | {_num(t['largest_relative_difference'])} | "
                     f"{'yes' if t['is_default'] else 'no'} |")
    return lines


def _scaling_lines(scaling: dict) -> list:
    """The exponent of cost against N over each decade, and the cell-order A/B."""
    lines = []
    if scaling.get("exponent") is not None:
        lines.append(f"2D, fitted over every size: exponent {_num(scaling['exponent'])} against "
                     f"all particles, {_num(scaling.get('exponent_fluid'))} against the fluid "
                     f"particles (the sizes take turns, {scaling.get('rounds', 1)} windows "
                     f"each, median).")
    for row in scaling.get("per_decade", []):
        fluid = (f" ({_num(row['exponent_fluid'])} against the fluid particles)"
                 if "exponent_fluid" in row else "")
        lines.append(f"{row['dim']}D, {int(row['from']):,} to {int(row['to']):,} particles: "
                     f"exponent {_num(row['exponent'])}{fluid}.")
    order = scaling.get("cell_order")
    if order and "error" not in order:
        lines.append(f"{order['dim']}D, {order['particles']:,} particles in a shuffled order: "
                     f"{_num(order['unordered_s_per_step'])} s per step as they lie, "
                     f"{_num(order.get('rows_s_per_step'))} s kept in order of cell rows, "
                     f"{_num(order['ordered_s_per_step'])} s in order of tiles of cells "
                     f"(speed-up {_num(order['speedup'])}; tiles over rows "
                     f"{_num(order.get('tiles_over_rows'))}).")
        tiles = order.get("tiles") or {}
        if tiles and "error" not in tiles:
            lines.append(f"{tiles['dim']}D, {tiles['particles']:,} particles: "
                         f"{_num(tiles['rows_s_per_step'])} s per step in rows of cells, "
                         f"{_num(tiles['tiles_s_per_step'])} s in tiles (speed-up "
                         f"{_num(tiles['speedup'])}).")
    return [""] + [f"- {x}" for x in lines] if lines else []


def _blocking_lines(b: dict) -> list:
    """What a finer blocking of the record could save at the largest size."""
    if not b:
        return []
    lo, hi = b["sizes"][0], b["sizes"][-1]
    ratios = " and ".join(f"{_num(v)}x ({k})" for k, v in b["cost_ratio"].items())
    return ["", f"- Record blocking, bounded ({hi['dim']}D): the density and force passes "
                f"cost {ratios} as much per recorded pair at {hi['particles']:,} particles as at "
                f"{lo['particles']:,}, whose record fits in the caches; a finer blocking could "
                f"save at most {_num(100 * b['bound_share_of_step'])}% of the larger step."]


def replace_block(text: str, markers: tuple, body: str) -> str:
    """``text`` with what lies between the two ``markers`` replaced by ``body``
    (unchanged when it lacks them)."""
    begin, end = markers
    if begin not in text or end not in text:
        return text
    head, rest = text.split(begin, 1)
    return f"{head}{begin}\n{body}\n{end}{rest.split(end, 1)[1]}"


def write_markdown(data: dict, path: Path, readme: Path | None = None,
                   bench_file: Path = Path("reports") / "bench.json") -> Path:
    """``path`` from ``data``; in ``readme`` (when given and it has the markers) the
    variants block is rewritten with :func:`variants_block`, the dfsph block with
    :func:`dfsph_block` and, when ``bench_file``
    (the last ``make bench``) exists, the speed block with :func:`speed_block`."""
    import json

    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(markdown(data))
    if readme is not None and readme.exists():
        text = replace_block(readme.read_text(), (BEGIN, END), variants_block(data))
        text = replace_block(text, DFSPH, dfsph_block(data))
        if Path(bench_file).exists():
            text = replace_block(text, SPEED, speed_block(json.loads(Path(bench_file).read_text())))
        readme.write_text(text)
    return path
