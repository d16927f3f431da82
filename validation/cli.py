"""Command line: ``python -m validation list|run|sweep|validate|report|bench|...``.

Bad input prints one line naming the field and the allowed values and exits with code 2.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import re
import sys
from pathlib import Path

from validation.case import case_names, get_case
from validation.params import InputError, build_params, scheme_options, suggest
from validation.solvers import registry

HEALTH = ("max_compression, max_kinetic_energy, escape_margin, wall_tolerance, every, "
          "max_steps")


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        m = re.match(r"argument (\S+): invalid choice: '(.*?)' \(choose from (.*)\)", message)
        if m:
            what = m.group(1).lstrip("-").lower()
            allowed = [a.strip(" '") for a in m.group(3).split(",")]
            raise InputError(f"unknown {what} '{m.group(2)}'{suggest(m.group(2), allowed)}; "
                             f"allowed: {', '.join(allowed)}")
        raise InputError(message)


def _bounds_args(p):
    p.add_argument("--max-wall", metavar="SECONDS",
                   help="refuse a run whose estimated wall time is longer")
    p.add_argument("--max-memory", metavar="GB",
                   help="refuse a run whose estimated peak memory is larger (GiB)")
    p.add_argument("--dry-run", action="store_true",
                   help="print the estimates (particles or cells, steps, memory, time) "
                        "and run nothing")


def _scheduler_arg(p):
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="a running Dask scheduler to submit the runs to, e.g. "
                        "tcp://host:8786 (default: $SPH_SUITE_SCHEDULER, else a local "
                        "cluster of one worker per core)")


def _bound(flag: str, text):
    """A positive finite number from ``text`` (None stays None)."""
    if text is None:
        return None
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not (math.isfinite(value) and value > 0):
        raise InputError(f"{flag}: expected a positive finite number, got {text!r}")
    return value


def _cases_arg(p):
    p.add_argument("--case", nargs="+", default=[], choices=case_names(), metavar="CASE",
                   help=f"only these cases (default: all): {', '.join(case_names())}")


def _case_arg(p):
    names = case_names()
    p.add_argument("case", choices=names, metavar="CASE",
                   help=f"the case folder under cases/: {', '.join(names)}")


def _scheme_args(p, many: bool):
    solvers = registry.names()
    own = registry.own()
    p.add_argument("--solver", default=own.name, choices=solvers,
                   help=f"{own.name} (default: this suite's SPH) or another solver: "
                        f"{', '.join(solvers[1:])}")
    schemes = "; ".join(f"{s.name}: {', '.join(s.scheme_names())}"
                        for s in registry.all_solvers() if s.family == "particles")
    p.add_argument("--scheme", default=None,
                   help=f"the solver's scheme ({schemes}; default: each solver's first, "
                        "wcsph for this suite's); see list --schemes")
    p.add_argument("--option", action="append", default=[], metavar="KEY=VALUE",
                   help="any scheme option (list --schemes shows them), repeatable")
    p.add_argument("--variant", default="plain",
                   help="a named variant of the scheme, a set of options under any "
                        "--option (list --schemes shows them; default plain)")
    if many:
        for size, help_text in _size_flags().items():
            p.add_argument(f"--{size}", nargs="+", default=[], metavar=size.upper(),
                           help=help_text)


SIZE_HELP = {"dx": "the particle spacing", "cells": "cells across the case's length scale",
             "level": "the refinement level, 2^level cells across a box"}


def _size_flags() -> dict:
    """{size: help} of the registered solvers' sizes (``--dx``, ``--cells``, ...)."""
    out = {}
    for s in registry.all_solvers():
        out.setdefault(s.size, []).append(s.name)
    return {size: f"{', '.join(names)}: {SIZE_HELP.get(size, size)}"
            for size, names in out.items()}


def _parser() -> argparse.ArgumentParser:
    p = _Parser(prog="python -m validation", description="SPH validation suite")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)
    ls = sub.add_parser("list", help="the cases, their parameters and metrics")
    ls.add_argument("--schemes", action="store_true",
                    help="the schemes instead: their parts and every option with its default")
    val = sub.add_parser("validate", help="every case with both schemes, gates checked")
    val.add_argument("--quick", action="store_true", help="coarser CI-size resolutions")
    val.add_argument("--full", action="store_true",
                     help="every run: the grid runs over the main job's budget and the "
                          "peers at every resolution too (default: the main job)")
    _cases_arg(val)
    _bounds_args(val)
    _scheduler_arg(val)
    run = sub.add_parser("run", help="run one case")
    _case_arg(run)
    _scheme_args(run, many=False)
    for size, help_text in _size_flags().items():
        run.add_argument(f"--{size}", help=f"{help_text} (default: the case's)")
    run.add_argument("--t-end", help="end time in seconds (default: the case's)")
    run.add_argument("--out", help="output folder (default: runs/<case>/<solver>-...)")
    run.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                     help="any case parameter (list shows them), repeatable")
    run.add_argument("--np", default="1", help="interfoam: MPI ranks (default 1)")
    run.add_argument("--quiet", action="store_true", help="no progress bar")
    run.add_argument("--health", action="append", default=[], metavar="KEY=VALUE",
                     help=f"divergence bounds: {HEALTH}")
    _bounds_args(run)
    for tool, folder in ((s.refs_command, s.name) for s in registry.all_solvers()
                         if s.refs_command):
        refs = sub.add_parser(tool, help=f"rerun and rewrite validation/reference/{folder}")
        _cases_arg(refs)
    rep = sub.add_parser("report", help="rewrite the report from reports/results.json")
    rep.add_argument("--markdown", metavar="FILE",
                     help="also write the measured tables as Markdown to FILE")
    rep.add_argument("--blocks", metavar="FILE", nargs="+", default=[],
                     help="with --markdown: also rewrite the generated blocks (verdicts, "
                          "variants, DFSPH, speed) in each FILE, between their markers")
    rep.add_argument("--picture", metavar="PNG",
                     help="with --markdown: also write the verdict-matrix picture to PNG "
                          "(the verdict block shows it)")
    led = sub.add_parser("ledger", help="rewrite each case's known_failures.toml from the "
                         "failing gates of reports/results.json, spreads measured")
    led.add_argument("--results", default="reports/results.json", metavar="FILE",
                     help="the judged results of a validate (default: reports/results.json)")
    led.add_argument("--peers", action="store_true",
                     help="rewrite only each entry's peer and finding, from the peer codes' "
                          "runs, and leave its levels as they are")
    sw = sub.add_parser("sweep", help="one case at several resolutions, with the order "
                        "of convergence")
    _case_arg(sw)
    _scheme_args(sw, many=True)
    _bounds_args(sw)
    _scheduler_arg(sw)
    bench = sub.add_parser("bench", help="speed: PySPH side by side, ceiling, scaling, "
                           "start-up, specialisation; writes reports/bench.json and .html")
    bench.add_argument("--quick", action="store_true", help="the small version (minutes)")
    reg = sub.add_parser("regression-update", help="rerun the regression runs and rewrite "
                         "cases/<case>/regression.json")
    _cases_arg(reg)
    return p


def key_values(flag: str, items) -> dict:
    """{key: text} of repeated ``flag KEY=VALUE`` arguments."""
    out = {}
    for item in items:
        if "=" not in item:
            raise InputError(f"{flag}: expected KEY=VALUE, got {item!r}")
        key, value = item.split("=", 1)
        out[key.strip()] = value
    return out


def _overrides(args) -> dict:
    out = key_values("--set", args.set)
    if args.dx is not None:
        out["dx"] = args.dx
    if args.t_end is not None:
        out["t_end"] = args.t_end
    return out


def _health(items):
    from sph.simulation import Health

    try:
        return Health.from_options(key_values("--health", items))
    except ValueError as exc:
        raise InputError(f"--health: {exc}") from None


def cmd_list(schemes: bool) -> int:
    if schemes:
        from validation.schemes_doc import describe_schemes

        print(describe_schemes())
        return 0
    for name in case_names():
        case = get_case(name)
        print(f"{name}: {case.__doc__.strip().splitlines()[0]}")
        for f in dataclasses.fields(case.Params):
            print(f"    {f.name} = {f.default!r}")
        print("  metrics: " + ", ".join(case.METRICS))
    return 0


def _options(args) -> dict:
    """The scheme options of ``--variant`` and ``--option``, the latter winning."""
    from sph.schemes import variant_options

    try:
        chosen = variant_options(args.scheme, args.variant)
    except ValueError as exc:
        raise InputError(f"--variant: {exc}") from None
    return {**chosen, **scheme_options(key_values("--option", args.option))}


def _own_options(solver, args) -> dict:
    """The scheme options of ``--variant`` and ``--option``: this suite's schemes' only,
    a one-line error for another solver, whose own set-up decides them."""
    if solver.own:
        return _options(args)
    if args.option or args.variant != "plain":
        raise InputError(f"--option and --variant set this suite's scheme options; "
                         f"--solver {solver.name} takes none")
    return {}


def cmd_run(args, argv) -> int:
    case = get_case(args.case)
    solver = registry.solver(args.solver)
    args.scheme = solver.check_scheme(case, args.scheme)
    params = build_params(case.Params, _overrides(args))
    args.health_bounds = _health(args.health)
    job = _run_job(case, solver, params, args)
    try:
        estimate = _preflight(case, params, solver, job, args)
    except (OverflowError, ZeroDivisionError) as exc:  # from the case's own arithmetic
        given = ", ".join([*args.set, *args.option]) or "the defaults"
        raise InputError(f"{case.NAME}: the parameters are out of range for the case's "
                         f"formulas ({exc}); given: {given}") from None
    if estimate is None:
        return 0
    result, out = solver.run(case, params, job, args, argv, estimate)
    head = f"{case.NAME} {solver.method(result)}: {result['status']} {result['reason']}"
    print(head.rstrip())
    for name, value in result["metrics"].items():
        print(f"  {name} = {value:.6g}")
    for g in result["gates"]:
        status = "" if result["status"] == "ok" else f" (the run {result['status']})"
        print(f"  gate {g['metric']} <= {g['limit']:g}: "
              f"{'pass' if g['pass'] else 'FAIL'}{status}")
    print(f"  wrote {out}/result.json")
    return 0 if result["status"] == "ok" else 1


def _run_job(case, solver, params, args):
    """The job of ``run``: a particle solver at the parameters' dx, a grid solver at
    ``--cells`` or ``--level`` (default: the case's first), in ``--out`` when given."""
    if solver.family == "particles":
        size = params.dx
    else:
        text = getattr(args, solver.size, None)
        size = solver.parse_size(text) if text else solver.default_size(case)
    job = solver.job(case.NAME, args.scheme, size, _own_options(solver, args))
    return dataclasses.replace(job, out=str(args.out)) if args.out else job


def _preflight(case, params, solver, job, args):
    """The run's estimate, printed; None for a dry run. A run that cannot finish within
    the memory available or the given bounds is refused with a one-line error."""
    from validation.preflight import describe, refusal

    estimate = solver.estimate(case, params, job)
    print(describe(estimate), flush=True)
    why = refusal(estimate, _bound("--max-wall", args.max_wall),
                  _bound("--max-memory", args.max_memory))
    if args.dry_run:
        if why:
            print(f"  it would be refused: {why}")
        return None
    if why:
        raise InputError(f"{case.NAME}: refused before it started: {why}")
    return estimate


def cmd_report(folder: Path = Path("reports"), markdown: str | None = None,
               blocks: tuple = (), picture: str | None = None) -> int:
    """The report from an existing results.json, without running anything."""
    import json

    from validation.report import write_report

    path = folder / "results.json"
    try:
        data = json.loads(path.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise InputError(f"{path}: cannot read it ({exc}); run make validate first") from None
    if not (isinstance(data, dict) and isinstance(data.get("runs"), list)
            and isinstance(data.get("summary"), dict)):
        raise InputError(f"{path}: not the results of a validate (an object with 'runs' "
                         "and 'summary'); run make validate first")
    index = write_report(data["runs"], data["summary"], folder, data.get("cross_check", []),
                         data.get("peer_check", []))
    print(f"wrote {index}")
    if markdown:
        from validation.report.markdown import write_markdown

        written = write_markdown(data, Path(markdown), [Path(b) for b in blocks],
                                 folder / "bench.json", Path(picture) if picture else None)
        print(f"wrote {written}")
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


def _dispatch(args, argv) -> int:
    if args.command == "list":
        return cmd_list(args.schemes)
    if args.command == "validate":
        from validation.suite import validate

        return validate(quick=args.quick, cases=args.case or None,
                        max_wall=_bound("--max-wall", args.max_wall),
                        max_memory=_bound("--max-memory", args.max_memory),
                        dry_run=args.dry_run, scheduler=args.scheduler, full=args.full)
    if args.command == "report":
        return cmd_report(markdown=args.markdown, blocks=args.blocks, picture=args.picture)
    if args.command == "sweep":
        from validation.sweep import run_sweep

        solver = registry.solver(args.solver)
        args.scheme = solver.check_scheme(get_case(args.case), args.scheme)
        options = _own_options(solver, args)
        return run_sweep(args.case, args.solver, args.scheme, getattr(args, solver.size),
                         options=options, max_wall=_bound("--max-wall", args.max_wall),
                         max_memory=_bound("--max-memory", args.max_memory),
                         dry_run=args.dry_run, scheduler=args.scheduler)
    if args.command == "bench":
        return cmd_bench(args.quick)
    refs = [s for s in registry.all_solvers() if s.refs_command == args.command]
    if refs:
        return refs[0].regenerate(cases=args.case or None)
    if args.command == "ledger":
        from validation.ledger_update import rewrite

        return rewrite(Path(args.results), peers_only=args.peers)
    if args.command == "regression-update":
        from validation.regression import update

        return update(args.case or None)
    return cmd_run(args, ["python", "-m", "validation", *argv])


def main(argv=None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    try:
        return _dispatch(_parser().parse_args(argv), argv)
    except InputError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
