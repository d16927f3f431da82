"""A compact Numba SPH core: Müller-style SPH and weakly-compressible SPH, 2D and 3D.

Typical use::

    from sph import Domain, Simulation, block, make_scheme
    scheme = make_scheme("wcsph", dim=2, dx=0.01, gravity=(0, -9.81), U=2.0, nu=1e-6)
    sim = Simulation(particles, scheme, domain)
    result = sim.run(1.0)
"""

from sph.domain import Domain
from sph.output import SnapshotWriter, read_pvd
from sph.particles import FLUID, WALL, Particles, block, lattice, wall_layers
from sph.schemes import SCHEMES, make_scheme
from sph.simulation import Health, RunResult, Simulation

__all__ = [
    "Domain",
    "FLUID",
    "Health",
    "Particles",
    "RunResult",
    "SCHEMES",
    "Simulation",
    "SnapshotWriter",
    "WALL",
    "block",
    "lattice",
    "make_scheme",
    "read_pvd",
    "wall_layers",
]
