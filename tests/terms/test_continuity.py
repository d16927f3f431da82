"""Continuity density rate, drho_i/dt = sum_j m_j v_ij . grad_i W_ij (Monaghan 1992)."""

import numpy as np
import pytest

from terms.common import check_term, pairs, wendland_c2

pytestmark = pytest.mark.unit


def reference(st, c, nf, dim):
    xij, r, mask = pairs(st.x, c["cutoff"])
    _, f = wendland_c2(r, c["h"], dim)
    M, F, mj = mask[:nf], f[:nf], st.m[None, :]
    xv = (xij * (st.v[:, None, :] - st.v[None, :, :])).sum(-1)[:nf]
    return {"drho": np.where(M, mj * F * xv, 0.0).sum(1)}


@pytest.mark.parametrize("dim", (2, 3))
def test_continuity(dim, rng):
    check_term("continuity", reference, rng, dim, scheme="wcsph",
               gravity=(0, -9.81, 0)[:dim], nu=1e-3, U=2.0)
