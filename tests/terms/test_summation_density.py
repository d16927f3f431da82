"""Summation density rho_i = sum_j m_j W_ij, j = i included."""

import numpy as np
import pytest

from terms.common import check_term, pairs, wendland_c2

pytestmark = pytest.mark.unit


def reference(st, c, nf, dim):
    _, r, mask = pairs(st.x, c["cutoff"], include_self=True)
    w, _ = wendland_c2(r, c["h"], dim)
    M, mj = mask[:nf], st.m[None, :]
    return {"rho": np.where(M, mj * w[:nf], 0.0).sum(1)}


@pytest.mark.parametrize("dim", (2, 3))
def test_summation_density(dim, rng):
    check_term("summation_density", reference, rng, dim, scheme="wcsph",
               gravity=(0, -9.81, 0)[:dim], nu=1e-3, U=2.0, include_self=True)
