"""The clamped linear law of graphics practice: p = max(0, k (rho - rho0)).

Müller et al.'s p = k (rho - rho0) turns negative wherever summation density falls short
of rho0: along a free surface and a wall without boundary particles a particle misses
the part of its kernel support that lies outside the fluid (half of it on a flat
surface), and the tension it gives pairs particles (the tensile instability). Clamping
the pressure at zero removes the tension, at the cost of the cohesion that a liquid's
surface does have (e.g. Becker & Teschner 2007; Ihmsen et al. 2014, sec. 3, "clamping").
"""

from numba import njit, prange

from sph.eos import EOS


@njit(cache=True, parallel=True)
def clamped_pressure(rho, p, nf, rho0, k):
    """p_i = max(0, k (rho_i - rho0)) for the fluid particles."""
    for i in prange(nf):
        p[i] = max(0.0, k * (rho[i] - rho0))


@EOS.add("clamped")
def contribute(b):
    c = b.consts
    if c["gamma"] != 1.0:
        raise ValueError("eos=clamped is the Müller scheme's linear law clamped at zero; "
                         f"the {b.cfg.scheme} scheme's EOS has gamma = {c['gamma']:g}: "
                         "use eos=tait or eos=linear")
    rho0, k = c["rho0"], c["b_tait"] / c["rho0"]

    def eos(sim):
        clamped_pressure(sim.state.rho, sim.state.p, sim.nf, rho0, k)

    b.add_update("eos", eos)
    b.parts.append("eos:clamped")
