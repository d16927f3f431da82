"""The generated blocks of the README and the docs: each lies between its two markers
and is rewritten from the results (``python -m validation report --markdown FILE
--blocks FILE...``), so no measured figure in them is typed by hand: the verdicts
(the summary picture and a table of the methods against the cases), the scheme
variants, DFSPH, and the speed of the last ``make bench``."""

from __future__ import annotations

import json
import math
import os
import shutil
from pathlib import Path

from validation.case import get_case
from validation.report import accuracy
from validation.report import analysis as A
from validation.solvers.registry import of


def _num(v) -> str:
    return "—" if v is None or (isinstance(v, float) and not math.isfinite(v)) else f"{v:.4g}"


VARIANTS = ("<!-- measured variants: begin -->", "<!-- measured variants: end -->")
SPEED = ("<!-- measured speed: begin -->", "<!-- measured speed: end -->")
DFSPH = ("<!-- measured dfsph: begin -->", "<!-- measured dfsph: end -->")
INTERACTIVE = ("<!-- measured interactive: begin -->", "<!-- measured interactive: end -->")
VERDICTS = ("<!-- measured verdicts: begin -->", "<!-- measured verdicts: end -->")


def speed_block(bench: dict) -> str:
    """The measured part of docs/bench.md, from ``reports/bench.json``:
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
    lines += _roofline_lines(bench)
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
    lines += _variant_cost_lines(bench.get("variants") or {})
    if bench.get("interactive"):
        lines += ["", interactive_block(bench)]
    lines += _scaling_lines(bench.get("scaling") or {})
    lines += _blocking_lines(bench.get("record_blocking") or {})
    return "\n".join(lines)


def _roofline_lines(bench: dict) -> list:
    """The roofline's bandwidth, flop rates and step multiple at each thread count, on the
    2D scene at each of its spacings and on the 3D one."""
    roofs = [r for r in (bench.get("roofline"), *bench.get("roofline_finer", []),
                         bench.get("roofline_3d")) if r]
    if not roofs:
        return []
    lines = ["", "| scene | threads | bandwidth (GB/s) | peak flop rate (GFLOP/s) | pair loops' "
             "flop rates (GFLOP/s) | step / roofline bound | step / bound with the peak rate |",
             "| --- | --- | --- | --- | --- | --- | --- |"]
    for roof in roofs:
        dim = roof.get("dim", 2)
        where = f"{dim}D, dx = {roof['dx']:.4g}" if "dx" in roof else f"{dim}D"
        if roof.get("fluid_particles"):
            where += f", {roof['fluid_particles']:,} fluid of {roof['particles']:,}"
        for t, mult in roof["step_multiple"].items():
            loops = ", ".join(f"{k} {_num(v / 1e9)}"
                              for k, v in roof.get("pair_loop_flops_per_s", {}).get(t, {}).items())
            lines.append(f"| {where} | {t} | {_num(roof['bandwidth_bytes_per_s'][t] / 1e9)} | "
                         f"{_num(roof['flops_per_s'][t] / 1e9)} | {loops or '—'} | {_num(mult)} | "
                         f"{_num(roof.get('step_multiple_peak', {}).get(t))} |")
    return lines


def _count(entry: dict) -> str:
    n = entry.get("particles")
    if n is None:
        return "—"
    return {"below": f"< {n:,}", "above": f"> {n:,}"}.get(entry.get("how"), f"{n:,}")


def interactive_block(bench: dict) -> str:
    """The largest bench scene (fluid particles) each scheme runs at each rate, in 2D and
    3D, at each thread count, with the rate measured at that count."""
    inter = bench["interactive"]
    m = bench.get("machine", {})
    cols = [(t, r) for r in inter["rates"] for t in inter["threads"]]
    lines = [f"Fluid particles that sustain a rate on the bench's dam-break column (from rest, "
             f"the early collapse), by `make bench`"
             f"{' (quick)' if bench.get('quick') else ''} on {m.get('cpu', '?')}, each count a "
             f"measured one, in brackets its rate in steps per second:", "",
             "| scheme | " + " | ".join(f"{r} steps/s, {t} thread(s)" for t, r in cols) + " |",
             "| --- |" + " --- |" * len(cols)]
    for scheme, dims in inter["schemes"].items():
        for dim, d in dims.items():
            cells = []
            for t, r in cols:
                e = d["budget"][str(t)][str(r)]
                got = e.get("steps_per_s")
                cells.append(_count(e) + (f" ({got:.0f})" if got else ""))
            lines.append(f"| {scheme} {dim}D | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def interactive_summary(bench: dict) -> str:
    """The README's view of the budget: each scheme's counts in 2D and 3D at the most
    threads."""
    inter = bench["interactive"]
    t = str(max(inter["threads"]))
    cols = [(d, r) for d in ("2", "3") for r in inter["rates"]]
    lines = [f"Fluid particles of the bench's dam-break column that sustain a rate, at {t} "
             f"threads on {bench.get('machine', {}).get('cpu', '?')} (`make bench`"
             f"{', quick' if bench.get('quick') else ''}; per thread count in the docs):", "",
             "| scheme | " + " | ".join(f"{d}D, {r} steps/s" for d, r in cols) + " |",
             "| --- |" + " --- |" * len(cols)]
    for scheme, dims in inter["schemes"].items():
        lines.append(f"| {scheme} | " + " | ".join(
            _count(dims[d]["budget"][t][str(r)]) if d in dims else "—" for d, r in cols) + " |")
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


def _variant_cost_lines(costs: dict) -> list:
    """One row per named variant of the bench scene's scheme: its seconds per step over
    the plain scheme's at each thread count, and the front errors of both."""
    if not costs:
        return []
    threads = [r["threads"] for r in next(iter(costs.values()))["speed"]]
    lines = ["", "| variant | " + " | ".join(f"cost per step over plain, {t} thread(s)"
                                             for t in threads)
             + " | front error, plain and variant |", "| --- |" + " --- |" * (len(threads) + 1)]
    for name, v in costs.items():
        ratios = " | ".join(_num(r["cost_ratio"]) for r in v["speed"])
        last = v["speed"][-1]
        lines.append(f"| {v['scheme']} {name} | {ratios} | {_num(last['base']['front_err'])}, "
                     f"{_num(last['option']['front_err'])} |")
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
        fluid = (f" ({_num(row['exponent_fluid'])} against the fluid particles"
                 + (f", {row['fluid_from']:,} to {row['fluid_to']:,}" if "fluid_to" in row
                    else "") + ")" if "exponent_fluid" in row else "")
        lines.append(f"{row['dim']}D, {int(row['from']):,} to {int(row['to']):,} particles: "
                     f"exponent {_num(row['exponent'])}{fluid}.")
    runs = [r for r in scaling.get("runs", []) if "error" not in r and r.get("fluid_particles")]
    if runs:
        lines.append("Cost per fluid particle-step: " + "; ".join(
            f"{r['dim']}D {_num(r['s_per_step'] / r['fluid_particles'] * 1e9)} ns at "
            f"{r['fluid_particles']:,} fluid ({r['particles']:,} in all)" for r in runs) + ".")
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
    """The measured part of the section on scheme variants (docs/schemes.md)."""
    sweep = [r for r in data["runs"] if r.get("group") == "sweep"]
    s = data["summary"]
    return "\n".join([
        f"Measured by `make validate` (code {s.get('code', '?')}, "
        f"{'quick' if s.get('quick') else 'full'} suite):", "", *_variants(sweep),
        "Gates that count at every resolution:", "", *_every_level(sweep), "",
        "Stability maps (runs in each class):", "", *_maps(data)])


def _main_error(row: dict) -> str:
    if not row["reported"]:
        return "(the main error's reference)"
    if row["wall_s"] is None:
        return f"not reached (best {_num(row['best_error'])})"
    return f"{_num(row['wall_s'])} s ({_num(row['across'])})"


def _every_gate(row: dict) -> str:
    if not row["gated"]:
        return "no gate"
    if row["every_gate_s"] is None:
        return "not met"
    return f"{_num(row['every_gate_s'])} s ({_num(row['every_gate_across'])})"


def _time_to_accuracy(sweep: list) -> list[str]:
    """The time-to-accuracy table: per case the fastest method to the main error's gate
    and to every gate, and every method's times to each (wall s, resolution across)."""
    lines = ["| case | error within | fastest | fastest to every gate | every method: wall s "
             "(across); every gate |", "| --- | --- | --- | --- | --- |"]
    for t in accuracy.time_to_accuracy(sweep):
        cells = "; ".join(f"{row['method']} {_main_error(row)}, every gate "
                          f"{_every_gate(row)}" for row in t["rows"])
        note = " (reported, not a gate: its reference is unconfirmed)" if t["note"] else ""
        lines.append(f"| {t['case']} | {t['metric']} <= {_num(t['limit'])}{note} | "
                     f"{t['fastest'] or 'none reached it'} | "
                     f"{t['fastest_every_gate'] or 'none met them'} | {cells} |")
    return lines


def dfsph_block(data: dict) -> str:
    """The measured part of the section on the implicit scheme (docs/schemes.md): each
    case at its gate resolution for the runs whose integrator iterates a pressure solve
    (those with ``solver_iterations``), and the time to accuracy of every method."""
    sweep = [r for r in data["runs"] if r.get("group") == "sweep"]
    s = data["summary"]
    implicit = [r for r in sweep if r.get("solver_iterations") and r.get("gated")
                and of(r).own]
    names = ", ".join(f"`{n}`" for n in sorted({r["scheme"] for r in implicit}))
    lines = [f"Measured by `make validate` (code {s.get('code', '?')}, "
             f"{'quick' if s.get('quick') else 'full'} suite), {names} at each case's gate "
             "resolution:", "",
             "| case | across | status | main error | gates met | mean iterations (density, "
             "divergence) | steps | wall s |", "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in implicit:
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


def replace_block(text: str, markers: tuple, body: str) -> str:
    """``text`` with what lies between the two ``markers`` replaced by ``body``
    (unchanged when it lacks them)."""
    begin, end = markers
    if begin not in text or end not in text:
        return text
    head, rest = text.split(begin, 1)
    return f"{head}{begin}\n{body}\n{end}{rest.split(end, 1)[1]}"


def verdict_block(data: dict, picture: str) -> str:
    """The verdict matrix transposed for reading in Markdown: a row per method, a column
    per case, each cell the main error at the gate resolution and its verdict; the
    picture of the same matrix above it."""
    matrix = A.verdict_matrix([r for r in data["runs"] if r.get("group") == "sweep"], ".")
    s = data["summary"]
    cases = [row["case"] for row in matrix["rows"]]
    lines = [f"![Each case against each method: main error and verdict]({picture})", "",
             f"Measured by `make validate` (code {s.get('code', '?')}, "
             f"{'quick' if s.get('quick') else 'full'} suite): each method's main error at "
             "each case's gate resolution, and its verdict (a peer code's gates never "
             "count).", "", "| method | " + " | ".join(cases) + " |",
             "| --- " * (len(cases) + 1) + "|"]
    for k, m in enumerate(matrix["methods"]):
        cells = [row["cells"][k] for row in matrix["rows"]]
        lines.append(f"| {m} | " + " | ".join(
            c["short"] if c["verdict"] == "not run" else f"{_num(c['error'])} {_word(c)}"
            for c in cells) + " |")
    return "\n".join(lines)


def _word(cell: dict) -> str:
    """A cell's verdict word as Markdown: in bold when it fails the suite, in brackets
    when its gates do not count."""
    if cell["cls"] == "fail":
        return f"**{cell['short']}**"
    return f"({cell['short']})" if cell["cls"] in A.UNCOUNTED else cell["short"]


def write_blocks(data: dict, files, picture: Path | None = None,
                 bench_file: Path = Path("reports") / "bench.json",
                 matrix_png: Path = Path("reports") / "verdict_matrix.png") -> None:
    """Rewrite every generated block found in each of ``files``; ``picture`` (when
    given) receives the report's verdict-matrix picture, which the verdict block shows."""
    bench = json.loads(Path(bench_file).read_text()) if Path(bench_file).exists() else None
    if picture is not None and Path(matrix_png).exists():
        Path(picture).parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(matrix_png, picture)
    for path in map(Path, files):
        if not path.exists():
            continue
        shown = os.path.relpath(picture, path.parent) if picture is not None \
            else "docs/summary.png"
        text = replace_block(path.read_text(), VARIANTS, variants_block(data))
        text = replace_block(text, DFSPH, dfsph_block(data))
        text = replace_block(text, VERDICTS, verdict_block(data, Path(shown).as_posix()))
        if bench is not None:
            text = replace_block(text, SPEED, speed_block(bench))
            if bench.get("interactive"):
                text = replace_block(text, INTERACTIVE, interactive_summary(bench))
        path.write_text(text)
