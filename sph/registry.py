"""Name registries for the physics parts (kernels, EOS, terms, walls, integrators, schemes).

Each part registers itself under a name with ``@registry.add("name")``; a scheme is then a
list of names resolved here. Unknown names raise :class:`UnknownName`, whose one-line
message lists the allowed values and suggests the closest one.
"""

from __future__ import annotations

import difflib


class UnknownName(ValueError):
    """A name that is not in a registry; the message names the field and the allowed values."""


def closest(name: str, allowed) -> str:
    """A ' (did you mean X?)' hint for the closest allowed name, or ''."""
    match = difflib.get_close_matches(str(name), list(allowed), n=1, cutoff=0.5)
    return f" (did you mean '{match[0]}'?)" if match else ""


class Registry:
    """A mapping from names to registered parts of one kind."""

    def __init__(self, kind: str):
        self.kind = kind
        self._items: dict[str, object] = {}

    def add(self, name: str):
        """Decorator that registers an object under ``name``."""

        def deco(obj):
            if name in self._items:
                raise ValueError(f"{self.kind} '{name}' registered twice")
            self._items[name] = obj
            return obj

        return deco

    def get(self, name: str):
        try:
            return self._items[name]
        except KeyError:
            allowed = ", ".join(sorted(self._items))
            raise UnknownName(
                f"unknown {self.kind} '{name}'{closest(name, self._items)}; allowed: {allowed}"
            ) from None

    def names(self) -> list[str]:
        return sorted(self._items)

    def __contains__(self, name) -> bool:
        return name in self._items
