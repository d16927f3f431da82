"""Frozen parameter dataclasses that reject unknown keys and bad values with one line."""

from __future__ import annotations

import dataclasses
import math
import typing

from sph.registry import closest as suggest


class InputError(ValueError):
    """Bad user input; the CLI prints the message on one line and exits with code 2."""


def finite(name: str, value: float) -> float:
    """``value``, or an :class:`InputError` when it is nan or infinite."""
    if not math.isfinite(value):
        raise InputError(f"{name}: expected a finite number, got {value!r}")
    return value


def _coerce(name: str, kind, value):
    if isinstance(value, str):
        text = value.strip()
        try:
            if kind is bool:
                if text.lower() in ("1", "true", "yes", "on"):
                    return True
                if text.lower() in ("0", "false", "no", "off"):
                    return False
                raise ValueError
            if kind is int:
                return int(text)
            number = float(text) if kind is float else None
        except ValueError:
            raise InputError(
                f"{name}: expected {kind.__name__}, got {value!r}"
            ) from None
        return text if number is None else finite(name, number)
    if kind is float and isinstance(value, int | float) and not isinstance(value, bool):
        return finite(name, float(value))
    if kind is int and isinstance(value, int) and not isinstance(value, bool):
        return value
    if kind is bool and isinstance(value, bool):
        return value
    if kind is str and isinstance(value, str):
        return value
    raise InputError(f"{name}: expected {kind.__name__}, got {value!r}")


def build_params(cls, overrides: dict | None = None):
    """An instance of the frozen dataclass ``cls`` from its defaults and ``overrides``.

    Unknown keys raise :class:`InputError` naming the closest key; values are coerced to
    the field's type; then ``cls.check()`` (if any) validates ranges.
    """
    overrides = dict(overrides or {})
    hints = typing.get_type_hints(cls)
    names = [f.name for f in dataclasses.fields(cls)]
    values = {}
    for key, value in overrides.items():
        if key not in names:
            raise InputError(
                f"unknown parameter '{key}' for {cls.__name__}{suggest(key, names)}; "
                f"allowed: {', '.join(names)}"
            )
        values[key] = _coerce(key, hints[key], value)
    params = cls(**values)
    check = getattr(params, "check", None)
    if check is not None:
        check()
    return params


def require_positive(params, *names: str) -> None:
    for name in names:
        value = getattr(params, name)
        if not value > 0:
            raise InputError(f"{name} must be > 0, got {value!r}")


def require_non_negative(params, *names: str) -> None:
    for name in names:
        value = getattr(params, name)
        if not value >= 0:
            raise InputError(f"{name} must be >= 0, got {value!r}")


def require_resolution(name: str, length: float, dx: float, minimum: int = 4) -> None:
    """At least ``minimum`` particles across ``length``."""
    if length / dx < minimum:
        raise InputError(
            f"dx = {dx:g} is too coarse: it puts {length / dx:.2g} particles across {name} "
            f"({length:g}); need dx <= {length / minimum:g}"
        )


def as_dict(params) -> dict:
    return dataclasses.asdict(params)


def scheme_options(items: dict) -> dict:
    """``{name: text}`` of ``--option`` arguments as typed scheme options: each value is
    read as the type of the option's default (a comma-separated list for a vector)."""
    from sph.config import all_options

    known = all_options()
    out = {}
    for key, text in items.items():
        if key not in known:
            raise InputError(f"--option: unknown scheme option '{key}'{suggest(key, known)}; "
                             f"allowed: {', '.join(sorted(known))}")
        default = known[key][0]
        if isinstance(default, tuple):
            out[key] = tuple(_coerce(key, float, v) for v in str(text).split(","))
        else:
            out[key] = _coerce(key, type(default), text)
    return out
