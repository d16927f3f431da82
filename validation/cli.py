"""Command line: ``python -m validation list`` and ``python -m validation run CASE ...``.

Bad input prints one line naming the field and the allowed values and exits with code 2.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
from pathlib import Path

from validation.case import CASE_NAMES, get_case
from validation.params import InputError, build_params

SOLVERS = ("sph", "interfoam")


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        raise InputError(message)


def _parser() -> argparse.ArgumentParser:
    p = _Parser(prog="python -m validation", description="SPH validation suite")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)
    sub.add_parser("list", help="list the cases, their parameters and metrics")
    val = sub.add_parser("validate", help="run every case with both schemes, check gates")
    val.add_argument("--quick", action="store_true", help="coarser CI-size resolutions")
    run = sub.add_parser("run", help="run one case")
    run.add_argument("case")
    run.add_argument("--solver", default="sph")
    run.add_argument("--scheme", default="wcsph")
    run.add_argument("--dx", type=str)
    run.add_argument("--t-end", type=str)
    run.add_argument("--out")
    run.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    run.add_argument("--cells", type=str, help="interfoam: cells across the length scale")
    run.add_argument("--np", type=str, default="1", help="interfoam: MPI ranks")
    run.add_argument("--quiet", action="store_true")
    run.add_argument("--health", action="append", default=[], metavar="KEY=VALUE",
                     help="divergence bounds: max_compression, max_kinetic_energy, "
                          "escape_margin, wall_tolerance, every, max_steps")
    sub.add_parser("openfoam-refs", help="regenerate validation/reference/interfoam")
    sub.add_parser("report", help="rewrite the HTML report from reports/results.json")
    sw = sub.add_parser("sweep", help="one case at several resolutions, with the order "
                        "of convergence")
    sw.add_argument("case")
    sw.add_argument("--solver", default="sph")
    sw.add_argument("--scheme", default="wcsph")
    sw.add_argument("--dx", nargs="+", default=[], help="sph: particle spacings")
    sw.add_argument("--cells", nargs="+", default=[], help="interfoam: cells across")
    bench = sub.add_parser("bench", help="speed: PySPH side by side, ceiling, scaling, "
                           "start-up, specialisation; writes reports/bench.json and .html")
    bench.add_argument("--quick", action="store_true", help="the small version (minutes)")
    return p


def _int_arg(name: str, text) -> int:
    try:
        return int(text)
    except (TypeError, ValueError):
        raise InputError(f"{name}: expected an integer, got {text!r}") from None


def _key_values(flag: str, items) -> dict:
    """{key: text} of repeated ``flag KEY=VALUE`` arguments."""
    out = {}
    for item in items:
        if "=" not in item:
            raise InputError(f"{flag}: expected KEY=VALUE, got {item!r}")
        key, value = item.split("=", 1)
        out[key.strip()] = value
    return out


def _overrides(args) -> dict:
    out = _key_values("--set", args.set)
    if args.dx is not None:
        out["dx"] = args.dx
    if args.t_end is not None:
        out["t_end"] = args.t_end
    return out


def _health(items):
    from sph.simulation import Health

    try:
        return Health.from_options(_key_values("--health", items))
    except ValueError as exc:
        raise InputError(f"--health: {exc}") from None


def cmd_list() -> int:
    for name in CASE_NAMES:
        case = get_case(name)
        print(f"{name}: {case.__doc__.strip().splitlines()[0]}")
        for f in dataclasses.fields(case.Params):
            print(f"    {f.name} = {f.default!r}")
        print("  metrics: " + ", ".join(case.METRICS))
    return 0


def cmd_run(args, argv) -> int:
    case = get_case(args.case)
    if args.solver not in SOLVERS:
        raise InputError(f"unknown solver '{args.solver}'; allowed: {', '.join(SOLVERS)}")
    params = build_params(case.Params, _overrides(args))
    if args.solver == "interfoam":
        result, out = _run_foam(case, params, args, argv)
    else:
        from validation.runner import default_out_dir, run_sph

        out = args.out or default_out_dir(case.NAME, args.solver, args.scheme, params.dx)
        result = run_sph(case, args.scheme, params, out, argv=argv,
                         show_progress=not args.quiet, health=_health(args.health))
    head = f"{case.NAME} {args.solver}-{result['scheme']}: {result['status']} {result['reason']}"
    print(head.rstrip())
    for name, value in result["metrics"].items():
        print(f"  {name} = {value:.6g}")
    for g in result["gates"]:
        print(f"  gate {g['metric']} <= {g['limit']:g}: {'pass' if g['pass'] else 'FAIL'}")
    print(f"  wrote {out}/result.json")
    return 0 if result["status"] == "ok" else 1


def _run_foam(case, params, args, argv):
    from validation.foam.runner import default_foam_dir, foam_module, run_interfoam

    foam = foam_module(case)
    cells = _int_arg("--cells", args.cells) if args.cells else foam.CELLS[0]
    nprocs = _int_arg("--np", args.np)
    out = args.out or default_foam_dir(case.NAME, cells, nprocs)
    if not args.quiet:
        print(f"{case.NAME}: interFoam, {cells} cells across, {nprocs} rank(s), in {out}/case")
    return run_interfoam(case, params, cells, out, nprocs=nprocs, argv=argv), out


def cmd_report(folder: Path = Path("reports")) -> int:
    """The report from an existing results.json, without running anything."""
    import json

    from validation.report import write_report

    path = folder / "results.json"
    try:
        data = json.loads(path.read_text())
    except (OSError, json.JSONDecodeError) as exc:
        raise InputError(f"{path}: cannot read it ({exc}); run make validate first") from None
    print(f"wrote {write_report(data['runs'], data['summary'], folder)}")
    return 0


def cmd_bench(quick: bool, folder: Path = Path("reports")) -> int:
    """``make bench``; afterwards the report's pages are rewritten (if there is a
    results.json) so that they link to the benchmark page."""
    from validation.bench.suite import run_bench

    data = run_bench(quick=quick, out=folder)
    print(f"wrote {folder / 'bench.json'} and {folder / 'bench.html'}")
    for name, v in data["verdicts"].items():
        value = f"{v['value']:.4g}" if isinstance(v["value"], float) else str(v["value"])
        print(f"  {name:28s} {value:>12}  {'met' if v['met'] else 'NOT met'}")
    if (folder / "results.json").exists():
        cmd_report(folder)
    return 0


def main(argv=None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    try:
        args = _parser().parse_args(argv)
        if args.command == "list":
            return cmd_list()
        if args.command == "validate":
            from validation.suite import validate

            return validate(quick=args.quick)
        if args.command == "report":
            return cmd_report()
        if args.command == "sweep":
            from validation.sweep import run_sweep

            return run_sweep(args.case, args.solver, args.scheme, args.dx, args.cells)
        if args.command == "bench":
            return cmd_bench(args.quick)
        if args.command == "openfoam-refs":
            from validation.foam.refs import regenerate

            return regenerate()
        return cmd_run(args, ["python", "-m", "validation", *argv])
    except InputError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
