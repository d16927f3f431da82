"""Name registries for the physics parts (kernels, EOS, terms, walls, integrators, schemes).

Each part is one file of its kind's package and registers itself under a name with
``@registry.add("name")``; a scheme is then a list of names resolved here. A registry
made with its ``package`` discovers the parts on first use, by importing every module
of that package whose name does not start with "_": nothing lists them, and a new part
is one new file. Unknown names raise :class:`UnknownName`, whose one-line message lists
the allowed values and suggests the closest one.
"""

from __future__ import annotations

import difflib
import importlib
import pkgutil


class UnknownName(ValueError):
    """A name that is not in a registry; the message names the field and the allowed values."""


def closest(name: str, allowed) -> str:
    """A ' (did you mean X?)' hint for the closest allowed name, or ''."""
    match = difflib.get_close_matches(str(name), list(allowed), n=1, cutoff=0.5)
    return f" (did you mean '{match[0]}'?)" if match else ""


class Registry:
    """A mapping from names to registered parts of one kind."""

    def __init__(self, kind: str, package: str | None = None):
        self.kind = kind
        self.package = package
        self._items: dict[str, object] = {}
        self._options: dict = {}
        self._owners: dict = {}  # option: the module that declares it
        self._discovered = package is None

    def discover(self) -> None:
        """Import every part module of ``package`` once, so that each registers itself,
        and collect the scheme options the modules declare (``OPTIONS``)."""
        if self._discovered:
            return
        self._discovered = True
        for name in part_modules(self.package):
            module = importlib.import_module(name)
            for key, value in getattr(module, "OPTIONS", {}).items():
                if key in self._options:
                    raise ValueError(f"option '{key}' of {name} is declared twice")
                self._options[key] = value
                self._owners[key] = name

    def options(self) -> dict:
        """{name: dataclasses.Field} of the options its parts declare."""
        self.discover()
        return dict(self._options)

    def owners(self) -> dict:
        """{option: the module that declares it} of the options its parts declare."""
        self.discover()
        return dict(self._owners)

    def module_of(self, name: str) -> str:
        """The module that registered part ``name``; "" for a name it does not hold."""
        self.discover()
        return getattr(self._items.get(name), "__module__", "")

    def add(self, name: str):
        """Decorator that registers an object under ``name``."""

        def deco(obj):
            if name in self._items:
                raise ValueError(f"{self.kind} '{name}' registered twice")
            self._items[name] = obj
            return obj

        return deco

    def get(self, name: str):
        self.discover()
        try:
            return self._items[name]
        except KeyError:
            allowed = ", ".join(sorted(self._items))
            raise UnknownName(
                f"unknown {self.kind} '{name}'{closest(name, self._items)}; allowed: {allowed}"
            ) from None

    def names(self) -> list[str]:
        self.discover()
        return sorted(self._items)

    def __contains__(self, name) -> bool:
        self.discover()
        return name in self._items


def part_modules(package: str) -> list[str]:
    """The modules of ``package`` that are parts: every one whose name does not start
    with "_", in name order."""
    path = importlib.import_module(package).__path__
    return [f"{package}.{m.name}" for m in sorted(pkgutil.iter_modules(path),
                                                   key=lambda m: m.name)
            if not m.name.startswith("_")]
