"""Momentum-conserving pressure gradient (Monaghan 1992, eq. 3.3), with and without a
background pressure p_b (Morris et al. 1997), and beside walls that never pull."""

import numpy as np
import pytest

from terms.common import check_term, wendland_pairs

pytestmark = pytest.mark.unit


def reference(st, c, nf, dim):
    M, X, _, F, mj, rhoi, rhoj = wendland_pairs(st, c, nf, dim)
    pb = c["p_back"]
    pi = np.broadcast_to(st.p[:nf, None], M.shape)
    if not c["wall_suction"]:
        pi = np.where(st.kind[None, :] != 0, np.maximum(pi, 0.0), pi)
    pi, pj = pi + pb, st.p[None, :] + pb
    coef = -mj * (pi / rhoi**2 + pj / rhoj**2) * F
    return {"acc": (np.where(M, coef, 0.0)[..., None] * X).sum(1)}


@pytest.mark.parametrize("dim", (2, 3))
def test_pressure_gradient(dim, rng):
    check_term("pressure_gradient", reference, rng, dim, scheme="wcsph",
               gravity=(0, -9.81, 0)[:dim], nu=1e-3, U=2.0)


@pytest.mark.parametrize("dim", (2, 3))
def test_pressure_gradient_with_a_background_pressure(dim, rng):
    check_term("pressure_gradient", reference, rng, dim, scheme="wcsph",
               gravity=(0, -9.81, 0)[:dim], nu=1e-3, U=2.0, pressure_background=3.0)


@pytest.mark.parametrize("dim", (2, 3))
def test_a_fluid_in_tension_is_not_drawn_into_a_wall_that_never_pulls(dim):
    opts = dict(scheme="wcsph", gravity=(0, -9.81, 0)[:dim], nu=1e-3, U=2.0)
    clamped = check_term("pressure_gradient", reference, np.random.default_rng(5), dim,
                         wall_suction=False, **opts)
    pulled = check_term("pressure_gradient", reference, np.random.default_rng(5), dim, **opts)
    assert not np.allclose(clamped["acc"], pulled["acc"])  # the clamp has work to do


def test_the_background_is_in_rho0_u_squared():
    from sph.schemes import make_scheme

    built = make_scheme("wcsph", dim=2, dx=0.05, rho0=1000.0, U=2.0, pressure_background=3.0)
    assert built.consts["p_back"] == pytest.approx(3.0 * 1000.0 * 2.0**2)
