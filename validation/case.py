"""What a case provides, and the cases themselves: every folder ``cases/<name>/`` with an
``__init__.py`` is a case, discovered at run time. Nothing outside a case's folder names it.

A case module provides what :class:`CaseModule` lists; ``cases/<name>/foam.py`` (an
interFoam set-up) and ``cases/<name>/plots.py`` (the comparison plots of its page) are
optional. :func:`check_case` says, on one line, what a module lacks.
"""

from __future__ import annotations

import importlib
import math
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path
from typing import Protocol, runtime_checkable

from validation.params import InputError, suggest

CASES_DIR = Path(__file__).resolve().parents[1] / "cases"
REQUIRED = ("NAME", "Params", "setup", "metrics", "METRICS", "PRIMARY", "SCALE", "GATES")


@runtime_checkable
class CaseModule(Protocol):
    """The contract of ``cases/<name>/__init__.py``: the required names below, and the
    optional ones of :data:`OPTIONAL`; the files a case folder may hold beside it, and the
    hooks the harness reads in each, are :data:`PARTS`. A case's own tables, analytic
    solution and known failures live in its folder, and nothing outside the folder
    names it.

    Required:

    * ``NAME``: the folder's name;
    * ``Params``: a frozen dataclass of the physical and numerical parameters, ``dx`` and
      ``t_end`` among them, with an optional ``check()`` raising ``InputError``;
    * ``setup(params, scheme, options) -> Setup``: particles, domain, scheme options and
      probes; ``options`` are the run's own scheme options over the case's (None: none),
      for the helpers of :mod:`validation.geometry` that lay the walls a scheme needs;
    * ``metrics(params, sim, setup) -> dict``: the case's metrics at the end of a run (a
      :class:`Metrics` carries the reason of a metric that has no value);
    * ``METRICS``: ``{metric: one-line definition}``;
    * ``PRIMARY``: the metric the convergence and cost charts use;
    * ``SCALE``: the length the resolution is counted across (a ``Params`` field name);
    * ``GATES``: a list of :class:`Gate`.
    """

    NAME: str
    Params: type
    METRICS: dict
    PRIMARY: str
    SCALE: str
    GATES: list

    def setup(self, params, scheme: str, options: dict | None = None): ...

    def metrics(self, params, sim, setup): ...


OPTIONAL = {
    "profiles": "profiles(params, sim, setup) -> dict: profiles at the end, for the page",
    "companions": "companions(params) -> {name: Companion}: further runs of the same "
                  "solver and scheme whose end states the metrics read (metrics then "
                  "takes companions={name: CompanionRun})",
    "surrounded": "surrounded(params, scheme, rho_out, options) -> Setup: the set-up with "
                  "the fluid in a surrounding fluid of density rho_out, for a peer whose "
                  "surface tension is written for two phases",
    "score_series": "score_series(params, series, grid=None) -> dict: the metrics from the "
                    "probe series of any solver; grid, the grid reference's series",
    "REFERENCES": "the paths of the tables in the folder that the page cites",
    "FREE_SURFACE": "True: the page shows particle snapshots",
    "ORDER": "an integer placing the case in lists (default 100, then by name)",
    "SWEEP": "the dx factors of the particle sweep (default 2, 1, 0.5)",
    "SWEEP_QUICK": "the dx factors of the quick sweep (default 2.5, 2, 1.5)",
    "PARAMETER_SETS": "{name: validation.case_sets.ParameterSet}: named sets of the "
                      "parameters, each run as a case of its own, <case>-<set>",
    "EXPECTED_ORDER": "{method or solver: (order, reason)}: the convergence order "
                      "expected on this case where it is not the solver's own",
}

PARTS = {
    "plots.py": {"plots": "plots(runs, folder) -> [png]: the page's comparison plots",
                 "findings": "findings(runs) -> [sentence]: what the runs show, for the page"},
    "foam.py": {"CELLS": "cells across the scale of each interFoam mesh",
                "foam_spec": "foam_spec(params, cells) -> FoamSpec",
                "foam_series": "foam_series(params, spec, case_dir) -> series",
                "foam_metrics": "foam_metrics(params, spec, case_dir, series) -> metrics",
                "foam_profiles": "foam_profiles(params, spec, case_dir) -> profiles",
                "foam_companions": "foam_companions(params, cells) -> {name: FoamSpec}",
                "foam_companion_metrics": "(params, name, spec, case_dir) -> metrics",
                "COMPANION_METRICS": "{companion: metrics it gives}",
                "GATES": "interFoam's gates"},
    "gerris.py": {"LEVELS": "the refinement levels of the sweep",
                  "BOXES": "boxes of the Gerris domain along each axis",
                  "gerris_files": "gerris_files(params, level) -> [(template, name, context)]",
                  "gerris_series": "gerris_series(params, case_dir) -> series",
                  "gerris_metrics": "gerris_metrics(params, series, case_dir) -> metrics",
                  "cells_across": "cells_across(params, level) -> float",
                  "GATES": "Gerris's gates"},
    "stability.py": {"MAPS": "a tuple of validation.stability.StabilityMap"},
    "analytic.py": {},  # the case's analytic solution, written once for all its set-ups
    "known_failures.toml": {},  # the known-failure ledger (validation.ledger)
    "verdict.toml": {},  # the solutions compared between solvers, the noise floor
    "regression.json": {},  # the regression tier's stored values
}


# metrics every run has, whatever its case
RUN_METRICS = {
    "unfinished": "the fraction of t_end a run did not reach: 0 when it ended ok",
}


@dataclass(frozen=True)
class Gate:
    """An accuracy gate: ``metric <= limit`` for the listed schemes, with where the limit
    comes from. ``variant`` (a named variant of the scheme, ``sph.schemes.variant_of``)
    restricts it to the runs of that variant. A gate counts at the gate resolution and at
    every finer one (``validation.verdict``); ``every_level`` makes it count at the coarser
    resolutions of the sweep too."""

    metric: str
    limit: float
    why: str
    schemes: tuple | None = None  # None: the engineering schemes (an engineering gate)
    variant: str | None = None
    every_level: bool = False

    def for_grid_solver(self, note: str = "") -> Gate:
        """The same limit for a grid solver, its reason saying so."""
        return Gate(self.metric, self.limit, f"the limit of SPH{note}: {self.why}")

    @property
    def engineering(self) -> bool:
        """Whether this is an engineering gate: one on every scheme that declares itself
        an engineering method (:func:`sph.schemes.engineering`)."""
        return self.schemes is None

    def scored(self) -> tuple:
        """The schemes the gate scores."""
        from sph.schemes import engineering

        return engineering() if self.schemes is None else tuple(self.schemes)

    def applies(self, scheme: str | None, variant: str | None) -> bool:
        """Whether the gate scores a run of ``scheme`` (None: any) in ``variant``."""
        if scheme is None:
            return True
        return scheme in self.scored() and self.variant in (None, variant or "plain")

    def check(self, value: float, status: str = "ok") -> dict:
        """The gate checked against ``value`` of a run that ended with ``status``: a run
        that did not end ``ok`` fails every gate, whatever its value."""
        ok = bool(status == "ok" and value == value and value <= self.limit)
        out = {"metric": self.metric, "value": value, "limit": self.limit, "pass": ok,
               "why": self.why, "status": status}
        if self.variant:
            out["variant"] = self.variant
        if self.every_level:
            out["every_level"] = True
        return out


def check_gates(gates, metrics: dict, scheme: str | None = None,
                variant: str | None = None, status: str = "ok") -> list:
    """Each gate of ``gates`` that applies to ``scheme`` in ``variant`` (all of them when
    ``scheme`` is None), checked against ``metrics`` of a run that ended with ``status``;
    a metric that is missing or null (NaN as stored in JSON) counts as NaN and fails, and
    so does every gate of a run that did not end ``ok``."""
    def value(name):
        v = metrics.get(name)
        return math.nan if v is None else v

    return [g.check(value(g.metric), status) for g in gates if g.applies(scheme, variant)]


@dataclass
class Setup:
    """Everything a run needs, built from a case's parameters for one scheme."""

    particles: object
    domain: object
    scheme_options: dict
    probes: list = field(default_factory=list)
    notes: dict = field(default_factory=dict)
    # the fluid starts at the pressure its particles carry: the runner sets their density
    # from it with the built scheme's EOS (:func:`sph.eos.start_at_pressure`)
    start_at_pressure: bool = False


@dataclass
class Companion:
    """A further run of a case, by the same solver and scheme as the main run: its
    parameters, its end time and the probes it feeds."""

    params: object
    t_end: float
    probes: list = field(default_factory=list)


@dataclass
class CompanionRun:
    """A companion as its run left it: the simulation (or a peer's replay of it, None
    when nothing ran), how it ended and its probes."""

    sim: object
    status: str
    reason: str
    probes: list


class Metrics(dict):
    """A case's metrics, {metric: value}, with their reasons in a field of their own:
    ``reasons`` = {metric: why it has no value (NaN), or what it stands on}."""

    def __init__(self, values=(), reasons: dict | None = None):
        super().__init__(values)
        self.reasons = dict(reasons or {})


def split_metrics(metrics) -> tuple[dict, dict]:
    """(values, reasons) of a case's metrics; a plain dict has no reasons."""
    return dict(metrics), dict(getattr(metrics, "reasons", {}))


def scheme_options(scheme: str, common: dict, own: dict) -> dict:
    """A case's scheme options for ``scheme``: ``common`` with the case's own choices for
    that scheme (``own``: {scheme: options}) over them."""
    return {**common, **own.get(scheme, {})}


def case_metrics(case, params, sim, setup, run_companion) -> dict:
    """``case.metrics`` at the end of a run, its companions first run by
    ``run_companion(name, Companion) -> CompanionRun`` (the solver's own way)."""
    if not hasattr(case, "companions"):
        return case.metrics(params, sim, setup)
    done = {name: run_companion(name, c) for name, c in case.companions(params).items()}
    return case.metrics(params, sim, setup, companions=done)


def check_case(module) -> None:
    """Raise ``InputError`` naming what ``module`` lacks of :class:`CaseModule`."""
    missing = [name for name in REQUIRED if not hasattr(module, name)]
    if missing:
        raise InputError(f"case {module.__name__} lacks {', '.join(missing)} "
                         "(see validation.case.CaseModule)")
    folder = module.__name__.rsplit(".", 1)[-1]
    if module.NAME != folder:
        raise InputError(f"case {module.__name__}: NAME is {module.NAME!r}, expected "
                         f"its folder's name {folder!r}")
    unknown = [g.metric for g in module.GATES
               if g.metric not in module.METRICS and g.metric not in RUN_METRICS]
    if module.PRIMARY not in module.METRICS or unknown:
        raise InputError(f"case {module.NAME}: PRIMARY and every gate's metric must be in "
                         f"METRICS; not there: {', '.join([module.PRIMARY] + unknown)}")


def _folders() -> list[str]:
    return sorted(p.parent.name for p in CASES_DIR.glob("*/__init__.py")
                  if not p.parent.name.startswith(("_", ".")))


@cache
def case_names(sets: bool = False) -> tuple:
    """The names of the case folders, ordered by their ``ORDER`` and then by name; with
    ``sets``, each followed by its named parameter sets (``<case>-<set>``,
    :mod:`validation.case_sets`)."""
    from validation.case_sets import SEP, sets_of

    mods = sorted((get_case(name) for name in _folders()),
                  key=lambda m: (getattr(m, "ORDER", 100), m.NAME))
    return tuple(n for m in mods
                 for n in [m.NAME, *(f"{m.NAME}{SEP}{k}" for k in sets_of(m) if sets)])


def get_case(name: str):
    """The case module ``cases.<name>``, checked against :class:`CaseModule`; for
    ``<case>-<set>``, the module at its named parameter set."""
    from validation.case_sets import CaseWithSet, sets_of, split

    folder, key = split(name)
    folders = _folders()
    if folder not in folders:
        raise InputError(f"unknown case '{name}'{suggest(name, folders)}; "
                         f"allowed: {', '.join(case_names(sets=True))}")
    module = importlib.import_module(f"cases.{folder}")
    check_case(module)
    if key is None:
        return module
    sets = sets_of(module)
    if key not in sets:
        raise InputError(f"case {folder} has no parameter set '{key}'; allowed: "
                         f"{', '.join(sets) or 'none'}")
    return CaseWithSet(module, key, sets[key])


def case_dir(name: str) -> Path:
    """Where case ``name``'s own ledger, verdict and regression files are: its folder, or
    ``cases/<case>/<set>/`` for a parameter set."""
    from validation.case_sets import split

    folder, key = split(name)
    return CASES_DIR / folder / key if key else CASES_DIR / folder


def optional_part(case, part: str):
    """``cases.<case>.<part>`` (``foam``, ``plots``), or None when the case has none; at
    a parameter set, with the set's gates for that part where it gives them."""
    from validation.case_sets import SetPart, folder_of, set_of

    folder = folder_of(case)
    if not (CASES_DIR / folder / f"{part}.py").exists():
        return None
    module = importlib.import_module(f"cases.{folder}.{part}")
    pset = set_of(case)
    if pset is not None and part in pset.grid_gates:
        return SetPart(module, pset.grid_gates[part])
    return module


def solver_part(case, part: str, solver: str):
    """``cases.<case>.<part>``, the case's set-up for a grid ``solver``; a one-line error
    when the case has none."""
    from validation.params import InputError

    module = optional_part(case, part)
    if module is None:
        raise InputError(f"case {case.NAME} has no {solver} set-up "
                         f"(cases/{case.NAME}/{part}.py); run it with --solver sph")
    return module
