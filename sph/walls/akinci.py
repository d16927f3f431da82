"""Boundary particles of Akinci et al. (2012), "Versatile rigid-fluid coupling for
incompressible SPH", for summation-density schemes.

Each wall particle b gets the volume of its own layer, V_b = 1 / sum_k W_bk over the
wall particles k (eq. 4), and contributes Psi_b = rho0 V_b to the fluid's density
(eq. 6): rho_i = sum_j m_j W_ij + sum_b Psi_b W_ib, so a fluid particle next to a wall
no longer sees a density deficit. Its pressure force on fluid particle i mirrors i's own
pressure (eq. 10): a_i = - sum_b Psi_b p_i / rho_i^2 grad W_ib, which the mean-pressure
term gives when p_b = p_i and rho_b = rho_i (``mirror_walls``). The walls' faces still
reflect a particle that reaches them, as the plain scheme's do. With Morris laminar
viscosity the wall velocity the viscous term sees is extrapolated from the fluid, as
for dummy particles (:func:`velocity_pass`).
"""

import numpy as np
from numba import njit, prange

from sph.kernels import get_kernel, lattice_sum
from sph.loops.model import SCALAR, TIMES_VJ, Finisher, Term
from sph.walls import WALLS


@njit(cache=True, parallel=True)
def wall_volumes(x, nf, cutoff, w, h, norm, dim):
    """V_b = 1 / sum_k W(|x_b - x_k|) over the wall particles k >= nf (k = b included)."""
    n = x.shape[0]
    out = np.zeros(n - nf)
    for b in prange(nf, n):
        total = 0.0
        for k in range(nf, n):
            r2 = 0.0
            for d in range(x.shape[1]):
                dx = x[b, d] - x[k, d]
                r2 += dx * dx
            if r2 < cutoff * cutoff:
                total += w(np.sqrt(r2), h, norm, dim)
        out[b - nf] = 1.0 / total
    return out


def set_wall_masses(sim, kernel: str, h: float, rho0: float, rule: str = "akinci") -> None:
    """Give the wall particles the mass Psi_b = rho0 V_b and the density rho0: V_b from
    eq. 4 (``rule = "akinci"``), or the volume of their lattice cell dx^d over the
    lattice's kernel sum (``"lattice"``), the volume a fluid particle of the same lattice
    has, for walls sampled on the fluid's lattice."""
    s, nf = sim.state, sim.nf
    if s.x.shape[0] == nf:
        return
    k = get_kernel(kernel)
    dim = s.x.shape[1]
    if rule == "lattice":
        dx = sim.scheme.cfg.dx
        volumes = dx**dim / lattice_sum(kernel, h, dx, dim)
    else:
        volumes = wall_volumes(s.x, nf, k.support * h, k.impl.w, h, k.norm(dim, h), dim)
    s.m[nf:] = rho0 * volumes
    s.rho[nf:] = rho0


@WALLS.add("akinci")
def contribute(b):
    cfg = b.cfg
    if cfg.density != "summation":
        raise ValueError(f"walls=akinci needs summation density; the {cfg.scheme} scheme "
                         f"uses density={cfg.density}: use walls=adami (dummy particles) "
                         "or walls=none")
    from sph.walls import reflecting

    reflecting.contribute(b)
    b.parts[-1] = "walls:akinci (boundary particles, reflecting faces)"
    b.consts["mirror_walls"] = 1.0  # the pressure force mirrors p_i and rho_i onto them
    kernel, h, rho0 = cfg.density_kernel, b.consts["h"], cfg.rho0
    rule = cfg.wall_volume
    b.inits.insert(0, lambda sim: set_wall_masses(sim, kernel, h, rho0, rule))
    if cfg.viscosity == "laminar" and cfg.nu > 0:
        velocity_pass(b)


@njit(cache=True, inline="always")
def velocity_pair(i, j, r, xv, w, f, lap, s):
    return (w, w)


@njit(cache=True, inline="always")
def velocity_finish(i, s, vt_out, sumw, sumv, free_slip):
    """v~_b = 2 v_b - v_f (no-slip) or v_f (free-slip), v_f the Shepard mean of the fluid
    velocity around b (Adami et al. 2012, eq. 23)."""
    for d in range(s.x.shape[1]):
        vf = sumv[d] / sumw if sumw > 0.0 else s.v[i, d]
        vt_out[i, d] = vf if free_slip != 0.0 else 2.0 * s.v[i, d] - vf


def velocity_pass(b) -> None:
    """The wall velocity the laminar viscous term sees, extrapolated from the fluid as for
    Adami's dummy particles, so that no-slip holds at the wall's face rather than at the
    boundary particles' centres, half a spacing and more behind it."""
    term = Term(name="akinci_wall_velocity", module=__name__, kernel=b.cfg.kernel,
                needs=("w",), func="velocity_pair",
                slots=((SCALAR, "sumw"), (TIMES_VJ, "sumv")), compact=True)
    b.add_term("walls", term)
    b.finisher("walls", Finisher(__name__, "velocity_finish", ("vt",)))


contribute.wall_particles = True  # the case lays wall particles on its faces
