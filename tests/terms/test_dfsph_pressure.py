"""The DFSPH pressure acceleration of a stiffness kappa = p / rho (Bender & Koschier 2017):
a_i = -sum_j m_j (kappa_i / rho_i + kappa_j / rho_j) grad W_ij, and for a boundary particle
b (Akinci et al. 2012) -Psi_b kappa_i / rho_i grad W_ib."""

import numpy as np
import pytest

from terms.common import check_term, cubic_spline, pairs

pytestmark = pytest.mark.unit


def reference(st, c, nf, dim):
    xij, r, mask = pairs(st.x, c["cutoff"])
    _, f = cubic_spline(r, c["h"], dim)
    ki = (st.kappa / st.rho)[:nf, None]
    kj = (st.kappa / st.rho)[None, :]
    wall = (st.kind != 0)[None, :]
    coef = -st.m[None, :] * np.where(wall, ki, ki + kj) * f[:nf]
    return {"dvp": (np.where(mask[:nf], coef, 0)[..., None] * xij[:nf]).sum(1)}


@pytest.mark.parametrize("dim", (2, 3))
def test_dfsph_pressure(dim, rng):
    check_term("dfsph_pressure", reference, rng, dim, scheme="dfsph")
