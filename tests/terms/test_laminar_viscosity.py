"""Morris et al. (1997) laminar viscosity,
2 mu m_j F r^2 / (rho_i rho_j (r^2 + eta^2)) v_ij."""

import numpy as np
import pytest

from terms.common import check_term, pairs, wall_velocity, wendland_c2

pytestmark = pytest.mark.unit


def reference(st, c, nf, dim):
    _, r, mask = pairs(st.x, c["cutoff"])
    _, f = wendland_c2(r, c["h"], dim)
    M, F = mask[:nf], f[:nf]
    mj, rhoi, rhoj = st.m[None, :], st.rho[:nf, None], st.rho[None, :]
    R = r[:nf]
    coef = 2 * c["mu"] * mj * F * R**2 / (rhoi * rhoj * (R**2 + c["eta2"]))
    return {"acc": (np.where(M, coef, 0.0)[..., None] * wall_velocity(st, nf)[:nf]).sum(1)}


@pytest.mark.parametrize("dim", (2, 3))
def test_laminar_viscosity(dim, rng):
    check_term("laminar_viscosity", reference, rng, dim, scheme="wcsph",
               gravity=(0, -9.81, 0)[:dim], nu=1e-3, U=2.0)
