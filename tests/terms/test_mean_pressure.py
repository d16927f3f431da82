"""Mueller, Charypar & Gross (2003) symmetric pressure force with the spiky gradient,
divided by rho_j (the paper) or by rho_i (the seed's description)."""

import numpy as np
import pytest

from terms.common import check_term, pairs, spiky_f

pytestmark = pytest.mark.unit


def reference(st, c, nf, dim):
    xij, r, mask = pairs(st.x, c["h"])
    M, X = mask[:nf], xij[:nf]
    mj, rhoi, rhoj = st.m[None, :], st.rho[:nf, None], st.rho[None, :]
    rden = rhoi if c["divide_by_rho_i"] else rhoj
    p = st.p
    coef = -mj * (p[:nf, None] + p[None, :]) / (2 * rden * rhoi) * spiky_f(r, c["h"], dim)[:nf]
    if c["mirror_walls"]:  # Akinci et al. (2012), eq. 10: -Psi_b p_i / rho_i^2 grad W
        wall = (st.kind != 0)[None, :]
        mirror = -mj * p[:nf, None] / rhoi**2 * spiky_f(r, c["h"], dim)[:nf]
        coef = np.where(wall, mirror, coef)
    return {"acc": (np.where(M, coef, 0)[..., None] * X).sum(1)}


@pytest.mark.parametrize("form", ("rho_j", "rho_i"))
@pytest.mark.parametrize("dim", (2, 3))
def test_mean_pressure(dim, form, rng):
    check_term("mean_pressure", reference, rng, dim, scheme="muller", nu=1e-3, sigma=0.07,
               pressure_form=form)


@pytest.mark.parametrize("dim", (2, 3))
def test_mean_pressure_mirrors_the_pressure_on_akinci_boundary_particles(dim, rng):
    check_term("mean_pressure", reference, rng, dim, scheme="muller", nu=1e-3,
               walls="akinci")
