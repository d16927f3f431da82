"""Semi-implicit (symplectic) Euler, as used with Müller et al. (2003):

evaluate a^n at (x^n, v^n),  v^{n+1} = v^n + dt a^n,  x^{n+1} = x^n + dt v^{n+1}.
With continuity density the evaluation advances rho by dt before the EOS.
"""

from sph.integrators import INTEGRATORS
from sph.updates import drift, kick


@INTEGRATORS.add("symplectic_euler")
class SymplecticEuler:
    def __init__(self, cfg=None):
        self.cfg = cfg

    def step(self, sim, dt):
        s, nf = sim.state, sim.nf
        sim.evaluate(dt)
        kick(s.v, s.acc, nf, dt)
        drift(s.x, s.v, nf, dt, sim.cells.lo, sim.cells.box, sim.cells.periodic)
        sim.constrain()
