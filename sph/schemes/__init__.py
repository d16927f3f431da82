"""The schemes, one file each, discovered (``@add_scheme``, after Dedalus): each is a list
of registered parts and of the shared building blocks of :mod:`sph.scheme_parts`.

A term the physics does not need is not added: no viscosity when nu = 0, no surface
tension when sigma = 0, no body force when g = 0.
"""

from __future__ import annotations

from sph.config import make_config, unread_options
from sph.registry import Registry, UnknownName, closest

SCHEMES = Registry("scheme", __name__)


def add_scheme(name: str, defaults: dict, variants: dict | None = None,
               engineering: bool = False):
    """Register a scheme factory with its default options, its named variants (sets of
    options over the defaults; ``plain`` is the scheme as defined) and whether it is an
    engineering method, held to the engineering gates (``engineering``)."""
    def deco(fn):
        fn.defaults = defaults
        fn.variants = variants or {"plain": {}}
        fn.engineering = engineering
        return SCHEMES.add(name)(fn)

    return deco


def engineering() -> tuple:
    """The schemes that declare themselves engineering methods, in name order."""
    return tuple(n for n in SCHEMES.names() if SCHEMES.get(n).engineering)


def variant_options(scheme: str, name: str) -> dict:
    """The options of variant ``name`` of ``scheme``; a one-line error naming the allowed
    variants otherwise."""
    variants = SCHEMES.get(scheme).variants
    if name not in variants:
        raise UnknownName(f"variant of {scheme} must be one of {', '.join(variants)}; got "
                          f"{name!r}{closest(name, variants)}")
    return dict(variants[name])


def variant_of(scheme: str, options: dict | None) -> str:
    """The named variant of ``scheme`` that ``options`` select: the one whose options are
    exactly those of ``options`` among the keys any variant sets; ``plain`` when those
    keys are absent or at the scheme's defaults, ``custom`` otherwise."""
    variants = SCHEMES.get(scheme).variants
    options = options or {}
    keys = {k for v in variants.values() for k in v}
    chosen = {k: options[k] for k in keys if k in options}
    for name, opts in variants.items():
        if opts == chosen:
            return name
    defaults = SCHEMES.get(scheme).defaults
    if all(defaults.get(k) == v for k, v in chosen.items()):
        return "plain"
    return "custom"


def make_scheme(name: str, *, dim: int, dx: float, **options):
    """Build scheme ``name`` for a ``dim``-dimensional scene with spacing ``dx``."""
    factory = SCHEMES.get(name)
    cfg = make_config(name, {**factory.defaults, "dim": dim, "dx": dx}, options)
    scheme = factory(cfg)
    unread_options(name, options, scheme.parts)
    return scheme

