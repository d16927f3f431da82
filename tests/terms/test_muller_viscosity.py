"""Mueller, Charypar & Gross (2003) viscosity with the viscosity kernel's Laplacian
(eq. 14)."""

import numpy as np
import pytest

from terms.common import check_term, pairs, viscosity_lap, wall_velocity

pytestmark = pytest.mark.unit


def reference(st, c, nf, dim):
    _, r, mask = pairs(st.x, c["h"])
    M = mask[:nf]
    mj, rhoi, rhoj = st.m[None, :], st.rho[:nf, None], st.rho[None, :]
    rden = rhoi if c["divide_by_rho_i"] else rhoj
    coef = -c["mu"] * mj / (rden * rhoi) * viscosity_lap(r, c["h"], dim)[:nf]
    return {"acc": (np.where(M, coef, 0)[..., None] * wall_velocity(st, nf)[:nf]).sum(1)}


@pytest.mark.parametrize("form", ("rho_j", "rho_i"))
@pytest.mark.parametrize("dim", (2, 3))
def test_muller_viscosity(dim, form, rng):
    check_term("muller_viscosity", reference, rng, dim, scheme="muller", nu=1e-3, sigma=0.07,
               pressure_form=form)
