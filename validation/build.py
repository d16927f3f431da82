"""A case's simulation with a scheme, as a run, a pilot and the bench build it."""

from __future__ import annotations

from sph.eos import start_at_pressure
from sph.registry import UnknownName
from sph.schemes import SCHEMES, make_scheme
from sph.simulation import Health, Simulation
from validation.params import InputError


def build_simulation(case, scheme_name: str, params, scheme_overrides: dict | None = None,
                     health: Health | None = None):
    """The simulation of ``case`` with ``scheme_name``; ``scheme_overrides`` replace the
    case's scheme options (the stability maps vary cfl, c0_factor, stiffness this way)."""
    if scheme_name not in SCHEMES:
        raise InputError(f"unknown scheme '{scheme_name}'; allowed: {', '.join(SCHEMES.names())}")
    setup = case.setup(params, scheme_name, dict(scheme_overrides or {}))
    setup.scheme_options.update(scheme_overrides or {})
    try:
        scheme = make_scheme(scheme_name, dim=setup.domain.dim, dx=params.dx,
                             **setup.scheme_options)
    except (UnknownName, ValueError) as exc:
        raise InputError(str(exc)) from None
    if setup.start_at_pressure:
        start_at_pressure(setup.particles, scheme.consts)
    return Simulation(setup.particles, scheme, setup.domain, health=health), setup
