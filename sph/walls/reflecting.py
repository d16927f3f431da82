"""Reflecting walls on the domain faces (the seed's solid objects; Müller et al. 2003, sec. 5):
after each drift a particle that touches a face is pushed back out and its normal velocity
reversed with a restitution coefficient. Applied by the integrator as a position constraint.
"""

import numpy as np

from sph.updates import reflect
from sph.walls import WALLS


@WALLS.add("reflect")
def contribute(b):
    cfg = b.cfg
    offset = cfg.wall_offset * cfg.dx
    restitution = cfg.restitution

    def constrain(sim):
        d = sim.domain
        reflect(
            sim.state.x,
            sim.state.v,
            sim.nf,
            np.asarray(d.lo),
            np.asarray(d.hi),
            sim.cells.periodic,
            restitution,
            offset,
        )

    b.constraints.append(constrain)
    b.parts.append("walls:reflect")
