"""Kick-drift-kick leapfrog (velocity Verlet), one neighbour build per step
(Monaghan 2005, sec. 4.2; Adami et al. 2012, sec. 2.3):

v^{n+1/2} = v^n + dt/2 a^n,  x^{n+1} = x^n + dt v^{n+1/2},
evaluate at x^{n+1}: the density phase advances rho^{n+1} = rho^n + dt drho(x^{n+1}, v^{n+1/2})
before the EOS, so the pressure is in step with the positions, then a^{n+1},
v^{n+1} = v^{n+1/2} + dt/2 a^{n+1}.

Taking the pressure from a density half a step behind the positions (integrating
drho in two half kicks around the evaluation) delays the acoustic restoring force and
makes every resting column grow an oscillation; hence the density update sits inside the
evaluation.
"""

from sph.integrators import INTEGRATORS
from sph.updates import drift, kick


@INTEGRATORS.add("kdk")
class KickDriftKick:
    def __init__(self, cfg=None):
        self.cfg = cfg

    def step(self, sim, dt):
        s, nf = sim.state, sim.nf
        kick(s.v, s.acc, nf, 0.5 * dt)
        drift(s.x, s.v, nf, dt, sim.cells.lo, sim.cells.box, sim.cells.periodic)
        sim.constrain()
        sim.evaluate(dt)
        kick(s.v, s.acc, nf, 0.5 * dt)
