"""Mueller et al. (2003) colour field: its gradient n_i and Laplacian with poly6,
j = i included."""

import numpy as np
import pytest

from terms.common import check_term, pairs, poly6

pytestmark = pytest.mark.unit


def reference(st, c, nf, dim):
    xij, r, mask = pairs(st.x, c["h"], include_self=True)
    M, X = mask[:nf], xij[:nf]
    mj, rhoj = st.m[None, :], st.rho[None, :]
    _, f6, lap6 = (a[:nf] for a in poly6(r, c["h"], dim))
    vj = mj / rhoj
    return {"nrm": (np.where(M, vj * f6, 0)[..., None] * X).sum(1),
            "curv": np.where(M, vj * lap6, 0).sum(1)}


@pytest.mark.parametrize("form", ("rho_j", "rho_i"))
@pytest.mark.parametrize("dim", (2, 3))
def test_colour_field(dim, form, rng):
    check_term("colour_field", reference, rng, dim, scheme="muller", nu=1e-3, sigma=0.07,
               pressure_form=form, include_self=True)
