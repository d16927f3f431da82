"""``muller`` — Müller, Charypar & Gross (2003), as in the seed: poly6 summation density,
p = k (rho - rho0), mean pressure with the spiky gradient, viscosity-kernel Laplacian,
colour-field surface tension (or CSF, ``surface_tension=csf``), reflecting walls,
symplectic Euler with the adaptive step of the limits below (a fixed step when the
option ``dt`` is set). Its defaults follow one rule, the same for every case: a support
radius of 3 dx (about 28 neighbours in 2D, pi 3^2, against about 21 in wcsph's Wendland
support of 2.6 dx) and k = (3 U)^2, U the scene's velocity scale (sqrt(2 g H) for a
collapsing column of height H, so k = 18 g H; sqrt(g H) for a column at rest;
sqrt(sigma / (rho R)) for a drop of radius R): a Mach number of 1/3 and density
variations of about (U / c)^2 = 11% (Monaghan 1994), a soft fluid that buys the large
steps interactive use wants; wcsph's c0 = 10 U keeps them near 1%.
The colour-field force, eq. (19), f = -sigma lap(c) n / |n|, takes -lap(c) / |n| for the
curvature; where only the fluid carries the colour, lap(c) at the surface is the second
derivative across the fluid's half of the interface, of order 1 / h, not the curvature
1 / R, so the pull on a drop's rim grows as the support shrinks. CSF's
kappa = -div(n / |n|) does not carry that term.
"""

from __future__ import annotations

import math
from dataclasses import replace

from sph import scheme_parts as parts
from sph.builder import SchemeBuilder
from sph.eos import EOS
from sph.schemes import add_scheme
from sph.terms import TERMS
from sph.terms.mean_pressure import PAIR_SCALE
from sph.walls import WALLS

MULLER_DEFAULTS = dict(kernel="poly6", density_kernel="poly6", pressure_kernel="spiky",
                       viscosity_kernel="viscosity", hdx=3.0, c0_factor=3.0, eos="linear",
                       gamma=1.0,
                       density="summation", viscosity="muller", walls="reflect",
                       surface_tension="colour", integrator="symplectic_euler",
                       normal_threshold=1.0)
# the fixes graphics implementations apply to Müller's method, each a scheme option
MULLER_VARIANTS = {
    "plain": {},
    "clamped": {"eos": "clamped"},  # p = max(0, k (rho - rho0))
    "akinci": {"walls": "akinci"},  # Akinci et al. (2012) boundary particles
    "clamped+akinci": {"eos": "clamped", "walls": "akinci"},
}



@add_scheme("muller", MULLER_DEFAULTS, MULLER_VARIANTS)
def muller(cfg):
    """Mueller, Charypar & Gross (2003): poly6 summation density, p = k (rho - rho0), spiky
    mean pressure, viscosity-kernel Laplacian, colour-field tension, reflecting walls."""
    b = SchemeBuilder(cfg)
    h = cfg.h  # support radius, as in Müller et al. (2003)
    k = cfg.stiffness if cfg.stiffness > 0 else cfg.c0**2
    parts.common_consts(b, k * cfg.rho0, 1.0, h)
    for name in {cfg.density_kernel, cfg.pressure_kernel, cfg.viscosity_kernel}:
        b.add_kernel_consts(name, h)
    if cfg.density == "summation":
        parts.summation(b)
    else:
        parts.continuity(b, replace(cfg, kernel=cfg.pressure_kernel))
    EOS.get(cfg.eos)(b)
    WALLS.get(cfg.walls)(b)
    parts.surface_tension(b, h)
    b.consts["pair_scale"] = PAIR_SCALE[cfg.value("pressure_pair")]
    b.add_term("forces", TERMS.get("mean_pressure")(cfg))
    viscous = parts.viscosity(b)
    parts.gravity(b)
    parts.integrator(b)
    c = math.sqrt(k)
    parts.dt_limits(b, 0.5 * h, viscous, lambda vmax: c + vmax)
    return b.build(cutoff=h, h_eff=0.5 * h)

