"""No wall treatment: for fully periodic or free (floating) scenes."""

from sph.walls import WALLS


@WALLS.add("none")
def contribute(b):
    b.parts.append("walls:none")
