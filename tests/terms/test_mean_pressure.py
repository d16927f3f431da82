"""Mueller, Charypar & Gross (2003) symmetric pressure force with the spiky gradient,
divided by rho_j (the paper) or by rho_i (the seed's description)."""

import numpy as np
import pytest

from sph.schemes import make_scheme
from terms.common import check_term, pairs, spiky_f

pytestmark = pytest.mark.unit


def reference(st, c, nf, dim):
    xij, r, mask = pairs(st.x, c["h"])
    M, X = mask[:nf], xij[:nf]
    mj, rhoi, rhoj = st.m[None, :], st.rho[:nf, None], st.rho[None, :]
    rden = rhoi if c["divide_by_rho_i"] else rhoj
    p = st.p
    half = 0.5 if c["pair_scale"] == 0.5 else 1.0  # the mean of the paper, or the sum
    coef = -half * mj * (p[:nf, None] + p[None, :]) / (rden * rhoi) * spiky_f(r, c["h"], dim)[:nf]
    if c["mirror_walls"]:  # Akinci et al. (2012), eq. 10: -Psi_b p_i / rho_i^2 grad W
        wall = (st.kind != 0)[None, :]
        mirror = -2 * half * mj * p[:nf, None] / rhoi**2 * spiky_f(r, c["h"], dim)[:nf]
        coef = np.where(wall, mirror, coef)
    return {"acc": (np.where(M, coef, 0)[..., None] * X).sum(1)}


@pytest.mark.parametrize("pair", ("mean", "sum"))
@pytest.mark.parametrize("form", ("rho_j", "rho_i"))
@pytest.mark.parametrize("dim", (2, 3))
def test_mean_pressure(dim, form, pair, rng):
    check_term("mean_pressure", reference, rng, dim, scheme="muller", nu=1e-3, sigma=0.07,
               pressure_form=form, pressure_pair=pair)


@pytest.mark.parametrize("pair", ("mean", "sum"))
@pytest.mark.parametrize("dim", (2, 3))
def test_mean_pressure_mirrors_the_pressure_on_akinci_boundary_particles(dim, pair, rng):
    check_term("mean_pressure", reference, rng, dim, scheme="muller", nu=1e-3,
               walls="akinci", pressure_pair=pair)


@pytest.mark.parametrize("pair, share", (("mean", 0.5), ("sum", 1.0)))
def test_the_pair_gives_its_share_of_a_uniform_pressure_gradient(pair, share):
    """On a lattice at the scheme's support of 3 dx, p = x gives a_x = -share grad p / rho
    (the lattice's own moment sum_j V_j F x_ij^2 stands in for -1)."""
    g = np.arange(-6, 7, dtype=float)
    x = np.stack(np.meshgrid(g, g, indexing="ij"), -1).reshape(-1, 2)
    r = np.hypot(x[:, 0], x[:, 1])
    near = (r > 0) & (r < 3.0)
    f = spiky_f(r[near], 3.0, 2)
    moment = -(f * x[near, 0] ** 2).sum()
    mean = (0.5 * x[near, 0] * f * -x[near, 0]).sum()  # sum_j V_j (p_i + p_j) / 2 F x_ij
    assert mean / moment == pytest.approx(0.5, abs=1e-12)
    scheme = make_scheme("muller", dim=2, dx=1.0, pressure_pair=pair)
    assert scheme.consts["pair_scale"] == share
