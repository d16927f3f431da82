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
