"""The command line's parser: every command, its arguments and their help. The commands
themselves are :mod:`validation.cli`'s."""

from __future__ import annotations

import argparse
import math
import re

from validation.case import case_names
from validation.params import InputError, suggest
from validation.solvers import registry

HEALTH = ("max_compression, max_kinetic_energy, escape_margin, wall_tolerance, every, "
          "min_step_ratio, max_steps")


class Parser(argparse.ArgumentParser):
    def error(self, message):
        m = re.match(r"argument (\S+): invalid choice: '(.*?)' \(choose from (.*)\)", message)
        if m:
            what = m.group(1).lstrip("-").lower()
            allowed = [a.strip(" '") for a in m.group(3).split(",")]
            raise InputError(f"unknown {what} '{m.group(2)}'{suggest(m.group(2), allowed)}; "
                             f"allowed: {', '.join(allowed)}")
        raise InputError(message)


def bounds_args(p):
    p.add_argument("--max-wall", metavar="SECONDS",
                   help="refuse a run whose estimated wall time is longer")
    p.add_argument("--max-memory", metavar="GB",
                   help="refuse a run whose estimated peak memory is larger (GiB)")
    p.add_argument("--dry-run", action="store_true",
                   help="print the estimates (particles or cells, steps, memory, time) "
                        "and run nothing")


def workers_args(p):
    p.add_argument("--workers", metavar="N",
                   help="runs at a time (default: one per --threads cores of this machine)")
    p.add_argument("--threads", metavar="N",
                   help="threads of each run (default 1: with one worker per core, no "
                        "core runs two)")


def count(flag: str, text, default: int) -> int:
    """A positive integer from ``text`` (``default`` for None)."""
    if text is None:
        return default
    if not str(text).isdigit() or int(text) < 1:
        raise InputError(f"{flag} must be a positive integer, got {text!r}")
    return int(text)


def scheduler_arg(p):
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="a running Dask scheduler to submit the runs to, e.g. "
                        "tcp://host:8786 (default: $SPH_SUITE_SCHEDULER, else a local "
                        "cluster of one worker per core)")


def bound(flag: str, text):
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


def cases_arg(p):
    names = case_names(sets=True)
    p.add_argument("--case", nargs="+", default=[], choices=names, metavar="CASE",
                   help=f"only these cases (default: all): {', '.join(names)}")


def case_arg(p):
    names = case_names(sets=True)
    p.add_argument("case", choices=names, metavar="CASE",
                   help="the case folder under cases/, or one of its named parameter "
                        f"sets, <case>-<set>: {', '.join(names)}")


def scheme_args(p, many: bool):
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
        for size, help_text in size_flags().items():
            p.add_argument(f"--{size}", nargs="+", default=[], metavar=size.upper(),
                           help=help_text)


SIZE_HELP = {"dx": "the particle spacing", "cells": "cells across the case's length scale",
             "level": "the refinement level, 2^level cells across a box"}


def size_flags() -> dict:
    """{size: help} of the registered solvers' sizes (``--dx``, ``--cells``, ...)."""
    out = {}
    for s in registry.all_solvers():
        out.setdefault(s.size, []).append(s.name)
    return {size: f"{', '.join(names)}: {SIZE_HELP.get(size, size)}"
            for size, names in out.items()}


def parser() -> argparse.ArgumentParser:
    p = Parser(prog="python -m validation", description="SPH validation suite")
    sub = p.add_subparsers(dest="command", required=True, parser_class=Parser)
    ls = sub.add_parser("list", help="the cases, their parameters and metrics")
    ls.add_argument("--schemes", action="store_true",
                    help="the schemes instead: their parts and every option with its default")
    val = sub.add_parser("validate", help="every case with both schemes, gates checked")
    val.add_argument("--quick", action="store_true", help="coarser CI-size resolutions")
    val.add_argument("--full", action="store_true",
                     help="every run: the SPH levels finer than half a case's gated "
                          "spacing, the grid runs over the main job's budget and the peers "
                          "at every resolution too (default: the main job)")
    cases_arg(val)
    bounds_args(val)
    scheduler_arg(val)
    workers_args(val)
    run = sub.add_parser("run", help="run one case")
    case_arg(run)
    scheme_args(run, many=False)
    for size, help_text in size_flags().items():
        run.add_argument(f"--{size}", help=f"{help_text} (default: the case's)")
    run.add_argument("--t-end", help="end time in seconds (default: the case's)")
    run.add_argument("--out", help="output folder (default: runs/<case>/<solver>-...)")
    run.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                     help="any case parameter (list shows them), repeatable")
    run.add_argument("--np", default="1", help="interfoam: MPI ranks (default 1)")
    run.add_argument("--quiet", action="store_true", help="no progress bar")
    run.add_argument("--health", action="append", default=[], metavar="KEY=VALUE",
                     help=f"divergence bounds: {HEALTH}")
    bounds_args(run)
    for tool, folder in ((s.refs_command, s.name) for s in registry.all_solvers()
                         if s.refs_command):
        refs = sub.add_parser(tool, help=f"rerun and rewrite validation/reference/{folder}")
        cases_arg(refs)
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
    case_arg(sw)
    scheme_args(sw, many=True)
    bounds_args(sw)
    scheduler_arg(sw)
    workers_args(sw)
    sw.add_argument("--t-end", help="end time in seconds of every run (default: the case's)")
    sw.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="any case parameter of every run (list shows them), repeatable")
    sw.add_argument("--out", help="the folder the runs' folders go in (default: runs/<case>)")
    bench = sub.add_parser("bench", help="speed: PySPH side by side, ceiling, scaling, "
                           "start-up, specialisation; writes reports/bench.json and .html")
    bench.add_argument("--quick", action="store_true", help="the small version (minutes)")
    bench.add_argument("--only", choices=("interactive",), help="run this part alone and "
                       "replace it in the last reports/bench.json (the machine must be the "
                       "one that wrote it)")
    reg = sub.add_parser("regression-update", help="rerun the regression runs and rewrite "
                         "cases/<case>/regression.json")
    cases_arg(reg)
    return p
