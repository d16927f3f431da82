"""Wall treatments, registered by name: ``adami`` (dummy particles), ``reflect`` (the seed's
reflecting solid walls), ``akinci`` (boundary particles that add to summation density,
on reflecting faces) and ``none``."""

from sph.registry import Registry

WALLS = Registry("wall treatment")


def _register_all():
    from sph.walls import akinci, dummy_adami, none, reflecting  # noqa: F401


_register_all()
