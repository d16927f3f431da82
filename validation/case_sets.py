"""Named sets of a case's parameters: a case module's ``PARAMETER_SETS`` = {name:
:class:`ParameterSet`} declares further runs of the same physics at other parameters
(the cavity at Re = 1000 beside its Re = 100, say). Each set is a case of its own to the
harness, named ``<case>-<set>``: its runs, gates, ledger, pages and verdicts are its
own, and its ledger, ``verdict.toml`` and regression file live in ``cases/<case>/<set>/``.
Everything else (set-up, probes, metrics, plots, grid set-ups) is the folder's, read with
the set's parameters. A set runs in the full main job; in the quick one only when it says
so (``quick``).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

SEP = "-"  # <case>-<set>: a folder's name is a Python identifier and has none


@dataclass(frozen=True)
class ParameterSet:
    """A named set of parameter values over the case's defaults.

    ``values``: {Params field: value}; ``why``: one line on what the set tests, for the
    page and ``list``; ``gates``: the set's own gates (None: the case's); ``sweep``: its
    own dx factors (None: the case's); ``grid_gates``: {part: gates} standing for the
    ``GATES`` of the grid set-ups (``foam``, ``gerris``) where they differ; ``quick``:
    whether the quick job runs it.
    """

    values: dict
    why: str
    gates: list | None = None
    sweep: tuple | None = None
    grid_gates: dict = field(default_factory=dict)
    quick: bool = False


class SetPart:
    """A grid set-up module read for a parameter set: the module's names, with the
    set's gates standing for the module's ``GATES`` where the set gives them."""

    def __init__(self, module, gates):
        self._module, self.GATES = module, gates

    def __getattr__(self, name):
        return getattr(self._module, name)


class CaseWithSet:
    """Case module ``module`` at its parameter set ``key``: the module's names, with
    ``NAME``, ``Params`` (the set's values as the defaults), ``GATES`` and ``SWEEP`` of
    the set, and ``FOLDER``, the folder the module lives in."""

    def __init__(self, module, key: str, pset: ParameterSet):
        self._module, self.PARAMETER_SET, self.SET = module, key, pset
        self.NAME, self.FOLDER = f"{module.NAME}{SEP}{key}", module.NAME
        self.Params = with_defaults(module.Params, pset.values)
        self.GATES = module.GATES if pset.gates is None else pset.gates
        if pset.sweep is not None:
            self.SWEEP = pset.sweep
        shown = ", ".join(f"{k} = {v:g}" if isinstance(v, float) else f"{k} = {v}"
                          for k, v in pset.values.items())
        first, _, rest = (module.__doc__ or "").strip().partition("\n")
        self.__doc__ = f"{first} At {shown}.\n\nParameter set {key}: {pset.why}\n{rest}"

    def __getattr__(self, name):
        return getattr(self._module, name)


def with_defaults(params: type, values: dict) -> type:
    """A frozen dataclass like ``params`` with ``values`` as the defaults of its fields;
    a one-line error naming a value that is not one of its fields."""
    from validation.params import InputError

    names = [f.name for f in dataclasses.fields(params)]
    unknown = sorted(set(values) - set(names))
    if unknown:
        raise InputError(f"parameter set: {', '.join(unknown)} not among the case's "
                         f"parameters ({', '.join(names)})")
    ns = {"__annotations__": {k: params.__dataclass_fields__[k].type for k in values},
          "__module__": params.__module__, "__doc__": params.__doc__, **values}
    return dataclass(frozen=True)(type(params.__name__, (params,), ns))


def folder_of(module) -> str:
    """The folder a case module (or a case at a parameter set) lives in."""
    return getattr(module, "FOLDER", module.NAME)


def set_of(module) -> ParameterSet | None:
    """The parameter set a case is at; None for a folder's own defaults."""
    return getattr(module, "SET", None)


def sets_of(module) -> dict:
    """{key: ParameterSet} of a case module (none: {})."""
    return dict(getattr(module, "PARAMETER_SETS", {}) or {})


def split(name: str) -> tuple:
    """(folder, set key or None) of a case name."""
    folder, sep, key = name.partition(SEP)
    return folder, (key if sep else None)
