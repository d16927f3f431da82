"""Pair terms: one file each, discovered. Every module of this package is imported here, and
registers itself on import:

* ``@TERMS.add("name")`` on a builder ``build(cfg) -> Term``, which reads the scheme
  configuration ``cfg`` (a :class:`sph.config.SchemeConfig`) and returns the
  :class:`sph.loops.model.Term` that feeds its ``@njit`` pair function into a pass. The pair
  function's signature is documented in :mod:`sph.loops`; its parameters after the
  standard ones are the names of the scheme constants or options it receives.
* ``OPTIONS = {"name": sph.config.option(...)}``: options of its own, which a scheme then
  accepts (``--option name=value``) and binds to the pair parameter of the same name.
* ``FIELDS = {"name": "scalar" | "vector" | "tensor"}``: per-particle arrays of its own,
  added to :class:`sph.state.State`.

A scheme that uses a term names it in one line: ``b.add_term(phase, TERMS.get("name")(cfg))``.
"""

import importlib

from sph.registry import Registry, part_modules

TERMS = Registry("term")
OPTIONS: dict = {}
FIELDS: dict = {}
OWNERS: dict = {}  # option: the module that declares it


def _register_all() -> None:
    for name in part_modules(__name__):
        module = importlib.import_module(name)
        for table, own in ((OPTIONS, "OPTIONS"), (FIELDS, "FIELDS")):
            for key, value in getattr(module, own, {}).items():
                if key in table and table[key] != value:
                    raise ValueError(f"{own} '{key}' of {module.__name__} is declared twice")
                table[key] = value
        OWNERS.update(dict.fromkeys(getattr(module, "OPTIONS", {}), name))


_register_all()
