"""PySPH's 2D dam-break scene, built for this project's ``wcsph``.

The scene of ``pysph.examples.dam_break_2d`` (Gomez-Gesteira et al. 2010): a water column
1 wide and 2 high in a 4 x 4 tank, rho0 = 1000, g = 9.81, c0 = 10 sqrt(2 g 2) = 62.6,
gamma = 7, Monaghan artificial viscosity alpha = 0.1 (beta = 0), no physical viscosity,
no delta-SPH, Wendland C2 with h = 1.3 dx, adaptive dt with CFL 0.3, end time 0.5 s.
The column has as many particles as PySPH's ``get_2d_block`` puts in it
(floor(L / dx) + 1 per side, so 34 x 67 at dx = 0.03).

What differs is the method's own choice, not the scene: the walls are Adami dummy
particles (PySPH: dynamic boundary particles with the Hughes-Graham correction), the
integrator is kick-drift-kick (PySPH: PEC), h is fixed (PySPH: Ferrari's update).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from cases import dam_break
from sph import Domain, Simulation
from sph.particles import Particles
from sph.schemes import make_scheme
from validation.geometry import with_walls
from validation.probes import Series

RHO0, G = 1000.0, 9.81
WIDTH, HEIGHT, TANK = 1.0, 2.0, 4.0
T_END = 0.5
PYSPH_DX = 0.03  # the stock example's own spacing


@dataclass(frozen=True)
class SceneParams:
    """The example's parameters, as the report lists them."""

    dx: float = PYSPH_DX
    hdx: float = 1.3
    rho0: float = RHO0
    g: float = G
    column: tuple = (WIDTH, HEIGHT)
    tank: tuple = (TANK, TANK)
    c0: float = 10.0 * math.sqrt(2 * G * HEIGHT)
    gamma: float = 7.0
    alpha: float = 0.1
    beta: float = 0.0
    nu: float = 0.0
    cfl: float = 0.3
    kernel: str = "Wendland C2"
    t_end: float = T_END


def column_counts(dx: float) -> tuple[int, int]:
    """Particles across and up the column, as PySPH's ``get_2d_block`` lays them."""
    return (int(math.floor(WIDTH / dx + 1e-9)) + 1, int(math.floor(HEIGHT / dx + 1e-9)) + 1)


def particles(dx: float, dim: int = 2, depth: float = 0.5,
              scheme: str = "wcsph") -> tuple[Particles, Domain]:
    """The column and the tank's walls as ``scheme`` makes them (wcsph: dummy particles);
    ``dim = 3`` extrudes the scene ``depth`` deep between two side walls (the scaling
    benchmark's 3D run)."""
    nx, ny = column_counts(dx)
    axes = [(np.arange(nx) + 0.5) * dx, (np.arange(ny) + 0.5) * dx]
    lo, hi = [0.0, 0.0], [TANK, TANK]
    faces = [(0, -1), (0, 1), (1, -1)]
    if dim == 3:
        axes.append((np.arange(int(round(depth / dx))) + 0.5) * dx)
        lo.append(0.0)
        hi.append(depth)
        faces += [(2, -1), (2, 1)]
    grid = np.meshgrid(*axes, indexing="ij")
    x = np.stack([g.ravel() for g in grid], axis=1)
    water = Particles(x=x, v=0.0, mass=RHO0 * dx**dim, rho=RHO0)
    return with_walls(water, scheme, None, lo, hi, dx, RHO0, faces), Domain(lo=lo, hi=hi)


def scheme_options(p: SceneParams, **extra) -> dict:
    opts = dict(rho0=p.rho0, gravity=(0.0, -p.g), U=p.c0 / 10.0, c0_factor=10.0,
                gamma=p.gamma, hdx=p.hdx, viscosity="artificial", alpha=p.alpha,
                diffusion="none", cfl=p.cfl)
    return {**opts, **extra}


def simulation(dx: float, dim: int = 2, shuffle: bool = False, **extra) -> Simulation:
    """The scene as a ready simulation; ``extra`` scheme options switch terms on or off;
    ``shuffle`` puts the fluid and the walls each in a random order (seeded)."""
    p = SceneParams(dx=dx)
    parts, domain = particles(dx, dim)
    if shuffle:
        rng = np.random.default_rng(0)
        nf = parts.n_fluid
        perm = np.r_[rng.permutation(nf), nf + rng.permutation(parts.n - nf)]
        parts = parts.permuted(perm)
    opts = scheme_options(p, **extra)
    if dim == 3:
        opts["gravity"] = (0.0, -p.g, 0.0)
    return Simulation(parts, make_scheme("wcsph", dim=dim, dx=dx, **opts), domain)


def probes(dx: float) -> list[Series]:
    """Front and back height every 0.02 sqrt(a / g), the dam-break case's own probes."""
    every = 0.02 * math.sqrt(WIDTH / G)
    case = dam_break.Params(a=WIDTH, g=G, dx=dx, tank_length=TANK / WIDTH)
    return [Series("front", lambda s: dam_break.front(s, case), every),
            Series("height", lambda s: dam_break.back_height(s, dx), every)]


def run_to_end(sim: Simulation, dx: float) -> tuple:
    """Run ``sim`` to the scene's end time with the front and height probes: its
    :class:`RunResult` and the series ``{"t", "front", "height"}`` as lists."""
    front, height = probes(dx)
    res = sim.run(T_END, callbacks=[front, height])
    t, xf = front.as_arrays()
    _, hb = height.as_arrays()
    return res, {"t": list(t), "front": list(xf), "height": list(hb)}


def score(t, front, height) -> dict:
    """The dam-break case's metrics against Martin & Moyce (1952) with a = 1 m (the
    scene's nominal column width)."""
    p = dam_break.Params(a=WIDTH, g=G, dx=PYSPH_DX)
    series = {"front": {"t": t, "y": front}, "height": {"t": t, "y": height}}
    # the scene is not the case's tank: no grid reference, only the experiment's metrics
    return dam_break.score_series(p, series, grid=series)
