"""Time integrators, registered by name. An integrator advances ``sim`` by ``dt`` through
``sim.evaluate()`` (neighbours, passes, updates) and the compiled kicks and drifts."""

from sph.registry import Registry

INTEGRATORS = Registry("integrator")


def _register_all():
    from sph.integrators import dfsph, kdk, symplectic_euler  # noqa: F401


_register_all()
