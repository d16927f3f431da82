"""CSF surface tension as a Laplace pressure offset sigma kappa (Brackbill et al. 1992,
Morris 2000), applied with the symmetric pressure-gradient form."""

import numpy as np
import pytest

from terms.common import check_term, wendland_pairs

pytestmark = pytest.mark.unit


def reference(st, c, nf, dim):
    M, X, _, F, mj, rhoi, rhoj = wendland_pairs(st, c, nf, dim)
    k = st.curv_band[:nf, None]
    coef = c["sigma"] * k * mj * (1 / rhoi**2 + 1 / rhoj**2) * F
    return {"acc": (np.where(M, coef, 0.0)[..., None] * X).sum(1)}


@pytest.mark.parametrize("dim", (2, 3))
def test_surface_tension_csf(dim, rng):
    check_term("surface_tension_csf", reference, rng, dim, scheme="wcsph",
               gravity=(0, -9.81, 0)[:dim], nu=1e-3, U=2.0, sigma=0.07)
