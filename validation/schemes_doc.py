"""``python -m validation list --schemes``: each scheme's parts, as built for a 2D scene
with gravity, viscosity and surface tension, and every scheme option with its default,
its allowed values and its meaning."""

from __future__ import annotations

from sph.config import all_options, allowed_values
from sph.schemes import SCHEMES, make_scheme


def _value(v) -> str:
    return repr(v) if not isinstance(v, float) else f"{v:g}"


def summary(doc: str) -> str:
    """The first paragraph of a docstring, on one line: whole sentences."""
    first = doc.strip().split("\n\n")[0]
    return " ".join(line.strip() for line in first.splitlines())


def describe_schemes() -> str:
    lines = []
    opts = all_options()
    for name in SCHEMES.names():
        factory = SCHEMES.get(name)
        built = make_scheme(name, dim=2, dx=0.01, gravity=(0.0, -9.81), nu=1e-6, sigma=0.07)
        lines.append(f"{name}: {summary(factory.__doc__ or '')}")
        lines.append("  parts (with gravity, viscosity and surface tension): "
                     + ", ".join(built.parts))
        lines.append("  defaults that differ from the option defaults: "
                     + ", ".join(f"{k}={_value(v)}" for k, v in sorted(factory.defaults.items())
                                 if opts.get(k, (None,))[0] != v))
        if len(factory.variants) > 1:
            lines.append("  variants (--variant NAME): " + "; ".join(
                f"{v} ({', '.join(f'{k}={o}' for k, o in kv.items()) or 'as defined'})"
                for v, kv in factory.variants.items()))
    lines.append("options (--option KEY=VALUE):")
    for key, (default, meta) in sorted(opts.items()):
        allowed = ", ".join(allowed_values(meta))
        bound = meta.get("lower", "")
        extra = f" [{allowed}]" if allowed else (f" [{bound}]" if bound else "")
        lines.append(f"  {key} = {_value(default)}{extra}: {meta.get('doc', '')}")
    return "\n".join(lines)
