"""Command line: ``python -m validation list|run|sweep|validate|report|bench|...``.

Bad input prints one line naming the field and the allowed values and exits with code 2.
"""

from __future__ import annotations

import dataclasses
import math
import sys
from pathlib import Path

from validation.case import case_names, get_case
from validation.cli_parser import bound, count, parser
from validation.params import InputError, build_params, scheme_options
from validation.result import params_suffix
from validation.solvers import registry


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
    for name in case_names(sets=True):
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
    solver.check_args(args)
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
    notes = result.get("metric_notes", {})
    for g in result["gates"]:
        status = "" if result["status"] == "ok" else f" (the run {result['status']})"
        value = g["value"] if isinstance(g["value"], int | float) else math.nan
        judged = not (g["metric"] in notes and not math.isfinite(value))
        verdict = ("pass" if g["pass"] else "FAIL") if judged else \
            f"not judged: {notes[g['metric']]}"
        print(f"  gate {g['metric']} <= {g['limit']:g}: {verdict}{status}")
    from validation.diagnosis import past_wall  # scipy: only once a run has ended

    flagged = past_wall(result)
    if flagged:
        print(f"  flag: {flagged}")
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
    out = args.out or job.out + params_suffix(case, params)
    return dataclasses.replace(job, out=str(out))


def _preflight(case, params, solver, job, args):
    """The run's estimate, printed; None for a dry run. A run that cannot finish within
    the memory available or the given bounds is refused with a one-line error."""
    from validation.preflight import describe, refusal

    bounds = bound("--max-wall", args.max_wall), bound("--max-memory", args.max_memory)
    estimate = solver.estimate(case, params, job)
    if not args.dry_run and not refusal(estimate, *bounds):  # a pilot: a run that may start
        estimate = solver.estimate(case, params, dataclasses.replace(job, pilot=True))
    print(describe(estimate), flush=True)
    why = refusal(estimate, *bounds)
    if why:
        verb = "it would be refused" if args.dry_run else "refused"
        raise InputError(f"{case.NAME}: {verb} before it started: {why}")
    return None if args.dry_run else estimate


def cmd_report(folder: Path = Path("reports"), markdown: str | None = None,
               blocks: tuple = (), picture: str | None = None) -> int:
    """The report from an existing results.json, without running anything."""
    import json

    from validation.report import write_report

    for flag, target in (("--markdown", markdown), ("--picture", picture)):
        if target and not Path(target).resolve().parent.is_dir():
            raise InputError(f"{flag}: the folder of {target} does not exist; create it or "
                             "name a file in an existing folder")
    missing = [b for b in blocks if not Path(b).is_file()]
    if missing:
        raise InputError(f"--blocks: no such file {', '.join(missing)}; name Markdown files "
                         "that hold the generated blocks' markers")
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


def cmd_bench(quick: bool, folder: Path = Path("reports"), only: str | None = None) -> int:
    """``make bench`` (``only``: one part into the last bench.json); afterwards the
    report's pages are rewritten (if there is a results.json) so that they link to the
    benchmark page."""
    from validation.bench.suite import rerun_part, run_bench

    data = rerun_part(only, quick, folder) if only else run_bench(quick=quick, out=folder)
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

        threads = count("--threads", args.threads, 1)
        return validate(quick=args.quick, cases=args.case or None,
                        max_wall=bound("--max-wall", args.max_wall),
                        max_memory=bound("--max-memory", args.max_memory),
                        dry_run=args.dry_run, scheduler=args.scheduler, full=args.full,
                        workers=count("--workers", args.workers, 0), threads=threads)
    if args.command == "report":
        return cmd_report(markdown=args.markdown, blocks=args.blocks, picture=args.picture)
    if args.command == "sweep":
        from validation.sweep import run_sweep

        solver = registry.solver(args.solver)
        args.scheme = solver.check_scheme(get_case(args.case), args.scheme)
        options, sizes = _own_options(solver, args), getattr(args, solver.size)
        args.dx = None  # the sweep's sizes are its own, not a parameter over the case's
        return run_sweep(args.case, args.solver, args.scheme, sizes,
                         options=options, max_wall=bound("--max-wall", args.max_wall),
                         max_memory=bound("--max-memory", args.max_memory),
                         dry_run=args.dry_run, scheduler=args.scheduler,
                         overrides=_overrides(args), out=args.out,
                         workers=count("--workers", args.workers, 0),
                         threads=count("--threads", args.threads, 1))
    if args.command == "bench":
        return cmd_bench(args.quick, only=args.only)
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
        return _dispatch(parser().parse_args(argv), argv)
    except InputError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
