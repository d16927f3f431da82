"""Momentum-conserving pressure gradient (Monaghan 1992, eq. 3.3)."""

import numpy as np
import pytest

from terms.common import check_term, pairs, wendland_c2

pytestmark = pytest.mark.unit


def reference(st, c, nf, dim):
    xij, r, mask = pairs(st.x, c["cutoff"])
    w, f = wendland_c2(r, c["h"], dim)
    M, X, F = mask[:nf], xij[:nf], f[:nf]
    mj, rhoi, rhoj = st.m[None, :], st.rho[:nf, None], st.rho[None, :]
    pi, pj = st.p[:nf, None], st.p[None, :]
    coef = -mj * (pi / rhoi**2 + pj / rhoj**2) * F
    return {"acc": (np.where(M, coef, 0.0)[..., None] * X).sum(1)}


@pytest.mark.parametrize("dim", (2, 3))
def test_pressure_gradient(dim, rng):
    check_term("pressure_gradient", reference, rng, dim, scheme="wcsph",
               gravity=(0, -9.81, 0)[:dim], nu=1e-3, U=2.0)
