"""Time integrators, registered by name, one file each, discovered. An integrator
advances ``sim`` by ``dt`` through ``sim.evaluate()`` (neighbours, passes, updates) and
the compiled kicks and drifts."""

from sph.registry import Registry

INTEGRATORS = Registry("integrator", __name__)

