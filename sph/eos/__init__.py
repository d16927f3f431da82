"""Equations of state, registered by name. The first two are p = B ((rho/rho0)^gamma - 1):

* ``tait``    — gamma = 7, B = rho0 c0^2 / gamma (Monaghan 1994; Batchelor 1967);
* ``linear``  — gamma = 1, B = k rho0, i.e. p = k (rho - rho0) (Müller et al. 2003, eq. 12);
* ``clamped`` — max(0, k (rho - rho0)), the linear law without tension.

One file each, discovered.
"""

from sph.registry import Registry
from sph.updates import tait_pressure

EOS = Registry("equation of state", __name__)


def density_for(p, consts: dict):
    """The density whose pressure is ``p``: rho = rho0 (1 + p / B)^(1 / gamma), the
    inverse of either law, with the constants of a built scheme (``scheme.consts``); an
    incompressible scheme (B = 0) holds rho0 at every pressure."""
    if consts["b_tait"] == 0.0:
        return consts["rho0"] + 0.0 * p
    return consts["rho0"] * (1.0 + p / consts["b_tait"]) ** (1.0 / consts["gamma"])


def start_at_pressure(particles, consts: dict) -> None:
    """Give the fluid particles the density of their pressure ``particles.p`` under the
    scheme's equation of state, each keeping its volume m / rho (so its mass scales with
    its density). Done once the scheme is built, so that options which change the EOS
    (c0_factor, stiffness) start from the same pressure field."""
    fluid = particles.kind == 0
    volume = particles.mass[fluid] / particles.rho[fluid]
    particles.rho[fluid] = density_for(particles.p[fluid], consts)
    particles.mass[fluid] = volume * particles.rho[fluid]


def contribute_power_law(b, name: str) -> None:
    """The EOS update p = B ((rho/rho0)^gamma - 1) with the scheme's constants b_tait and
    gamma, as part ``eos:<name>``."""
    c = b.consts
    rho0, bb, gamma = c["rho0"], c["b_tait"], c["gamma"]

    def eos(sim):
        tait_pressure(sim.state.rho, sim.state.p, sim.nf, rho0, bb, gamma)

    b.add_update("eos", eos)
    b.parts.append(f"eos:{name}")
