"""Wall treatments, registered by name: ``adami`` (dummy particles), ``reflect`` (the seed's
reflecting solid walls), ``akinci`` (boundary particles that add to summation density,
on reflecting faces) and ``none``; one file each, discovered. A wall treatment is a
function ``contribute(b)`` of the :class:`sph.builder.SchemeBuilder` that adds its
terms, updates and constants."""

from sph.registry import Registry

WALLS = Registry("wall treatment", __name__)

