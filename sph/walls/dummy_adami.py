"""Dummy-particle walls with the generalized wall boundary condition of Adami, Hu & Adams
(2012), eqs. (22)-(23):

p_w = (sum_f p_f W_wf + (g - a_w) . sum_f rho_f x_wf W_wf) / sum_f W_wf,
rho_w = rho0 (1 + p_w / B)^(1/gamma)   (the inverse Tait EOS),
v~_w = 2 v_w - v_f,  v_f = sum_f v_f W_wf / sum_f W_wf   (no-slip);
free-slip keeps the wall's own normal velocity and the fluid's tangential one,
v~_w = v_f - ((v_f - v_w) . n) n, with n the unit vector from the wall particle towards
the fluid, -sum_f rho_f x_wf W_wf normalised (the sum the pressure already needs).

The walls are fixed (a_w = 0); v_w is the prescribed wall velocity stored in ``s.v``.

Where a wall rises above a free surface, the extrapolation's hydrostatic part
g . x_wf < 0 makes p_w negative on the wall particles above the water: the wall then
pulls the fluid near it and holds a particle at its face against gravity. With
``wall_suction`` off, p_w = max(p_w, 0), the clamp PySPH applies to its Adami walls
(``ClampWallPressure``): a wall under a free surface at zero pressure pushes the fluid
and never pulls it. The extrapolation then also takes the fluid's pressures as
max(p_f, 0), so that a fluid layer in tension beside a wall does not lower the wall's
pressure under that of the fluid in compression around it.
"""

from numba import njit

from sph.config import option
from sph.loops.model import SCALAR, TIMES_VJ, TIMES_XIJ, Finisher, Term
from sph.walls import WALLS

OPTIONS = {"wall_suction": option(True, "adami walls: the extrapolated wall pressure may be "
                                  "negative (off: p_w = max(p_w, 0) from max(p_f, 0), and "
                                  "the fluid's own tension does not act across a pair with "
                                  "the wall: a wall that pushes the fluid and never pulls)")}


@njit(cache=True, inline="always")
def pair(i, j, r, xv, w, f, lap, s, wall_suction):
    pj = s.p[j] if wall_suction != 0.0 else max(s.p[j], 0.0)
    return (w, pj * w, s.rho[j] * w, w)


@njit(cache=True, inline="always")
def finish(i, s, p_out, rho_out, vt_out, sumw, sump, sumrx, sumv, gx, gy, gz, rho0, b_tait,
           inv_gamma, free_slip, wall_suction):
    dim = s.x.shape[1]
    if sumw > 0.0:
        g = (gx, gy, gz)
        gdot = 0.0
        for d in range(dim):
            gdot += g[d] * sumrx[d]
        p = (sump + gdot) / sumw
    else:
        p = 0.0
    if wall_suction == 0.0:
        p = max(p, 0.0)
    p_out[i] = p
    base = 1.0 + p / b_tait
    if base == 1.0:
        rho_out[i] = rho0  # a wall without fluid near: no power to take
    else:
        rho_out[i] = rho0 * max(base, 1e-3) ** inv_gamma
    norm2 = 0.0
    un = 0.0
    for d in range(dim):
        norm2 += sumrx[d] * sumrx[d]
        vf = sumv[d] / sumw if sumw > 0.0 else s.v[i, d]
        un -= (vf - s.v[i, d]) * sumrx[d]
        vt_out[i, d] = vf if free_slip != 0.0 else 2.0 * s.v[i, d] - vf
    if free_slip != 0.0 and norm2 > 0.0:
        for d in range(dim):
            vt_out[i, d] += un * sumrx[d] / norm2  # remove the normal part: v_w's remains


@WALLS.add("adami")
def contribute(b):
    term = Term(
        name="adami_wall",
        module=__name__,
        kernel=b.cfg.kernel,
        needs=("w",),
        slots=((SCALAR, "sumw"), (SCALAR, "sump"), (TIMES_XIJ, "sumrx"), (TIMES_VJ, "sumv")),
        compact=True,
    )
    b.add_term("walls", term)
    b.finisher("walls", Finisher(__name__, "finish", ("p", "rho", "vt")))
    b.parts.append(f"walls:adami ({b.cfg.wall_velocity})")


contribute.wall_particles = True  # the case lays wall particles on its faces
