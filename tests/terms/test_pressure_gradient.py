"""Momentum-conserving pressure gradient (Monaghan 1992, eq. 3.3)."""

import numpy as np
import pytest

from terms.common import check_term, wendland_pairs

pytestmark = pytest.mark.unit


def reference(st, c, nf, dim):
    M, X, _, F, mj, rhoi, rhoj = wendland_pairs(st, c, nf, dim)
    pi, pj = st.p[:nf, None], st.p[None, :]
    coef = -mj * (pi / rhoi**2 + pj / rhoj**2) * F
    return {"acc": (np.where(M, coef, 0.0)[..., None] * X).sum(1)}


@pytest.mark.parametrize("dim", (2, 3))
def test_pressure_gradient(dim, rng):
    check_term("pressure_gradient", reference, rng, dim, scheme="wcsph",
               gravity=(0, -9.81, 0)[:dim], nu=1e-3, U=2.0)
