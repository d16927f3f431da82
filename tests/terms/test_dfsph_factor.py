"""Summation density and the DFSPH factor alpha_i = rho_i / (|sum_j m_j grad W_ij|^2 +
sum_{j fluid} |m_j grad W_ij|^2) (Bender & Koschier 2015, eq. 8), boundary particles in the
first sum only; a particle with fewer than min_neighbours neighbours (j != i, within the
support, boundary particles included) marked deficient."""

import numpy as np
import pytest

from sph.terms import dfsph_factor
from terms.common import check_term, cubic_spline, pairs

pytestmark = pytest.mark.unit


def reference(st, c, nf, dim):
    xij, r, mask = pairs(st.x, c["cutoff"], include_self=True)
    w, f = cubic_spline(r, c["h"], dim)
    M, mj = mask[:nf], st.m[None, :]
    rho = np.where(M, mj * w[:nf], 0).sum(1)
    grad = (np.where(M, mj * f[:nf], 0)[..., None] * xij[:nf]).sum(1)
    fluid = (st.kind == 0)[None, :] & (r[:nf] > 0)
    squares = np.where(M & fluid, (mj * f[:nf] * r[:nf]) ** 2, 0).sum(1)
    den = (grad**2).sum(1) + squares
    count = (M & (r[:nf] > 0) & (w[:nf] > 0)).sum(1)
    full = np.where(count >= c["min_neighbours"], 1.0, 0.0)
    return {"rho": rho, "alpha": np.where(den > 0, rho / np.where(den > 0, den, 1), 0.0),
            "dfsph_full": full}


@pytest.mark.parametrize("dim", (2, 3))
def test_dfsph_factor(dim, rng):
    from sph.schemes import dfsph

    with pytest.MonkeyPatch.context() as mp:
        # the random set is sparser than a fluid's lattice: a count between its extremes
        mp.setitem(dfsph.DEFICIENT_BELOW, dim, {2: 7.0, 3: 3.0}[dim])
        want = check_term("dfsph_factor", reference, rng, dim, scheme="dfsph",
                          include_self=True, finisher=dfsph_factor.finisher, rtol=1e-11)
    assert 0 < want["dfsph_full"].sum() < len(want["dfsph_full"])  # both kinds are tested
