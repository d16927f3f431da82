"""delta-SPH density diffusion (Molteni & Colagrossi 2009) with the hydrostatic
part removed (Fourtakas et al. 2019) when ``hydrostatic`` = 1."""

import numpy as np
import pytest

from terms.common import check_term, wendland_pairs

pytestmark = pytest.mark.unit


def reference(st, c, nf, dim):
    M, X, _, F, mj, rhoi, rhoj = wendland_pairs(st, c, nf, dim)
    g = np.array([c["gx"], c["gy"], c["gz"]][:dim])
    base = 1 - c["rho0"] * (X @ g) / c["b_tait"]
    rho_h = c["rho0"] * (np.clip(base, 1e-300, None) ** c["inv_gamma"] - 1) * c["hydrostatic"]
    drho = rhoj - rhoi - rho_h
    return {"drho": np.where(M, -2 * c["delta_coef"] * drho * F * mj / rhoj, 0.0).sum(1)}


@pytest.mark.parametrize("dim", (2, 3))
def test_density_diffusion(dim, rng):
    check_term("density_diffusion", reference, rng, dim, scheme="wcsph",
               gravity=(0, -9.81, 0)[:dim], nu=1e-3, U=2.0, diffusion="fourtakas")


def test_the_root_series_matches_the_power_on_both_branches():
    """Against expm1(a log1p(u)), which has no cancellation at small u (the plain power
    minus one loses about 1e-16 / |u| of its digits)."""
    from sph.terms.density_diffusion import root_minus_one

    for a in (1 / 7, 1.0 / 3.0, 1.0):
        for u in np.r_[np.geomspace(1e-9, 0.0099, 30), -np.geomspace(1e-9, 0.0099, 30),
                       -0.5, 0.02, 0.3]:
            exact = np.expm1(a * np.log1p(u))
            assert abs(root_minus_one(u, a) - exact) <= 1e-13 * abs(exact), (a, u)
