"""Shepard interpolation of the surface curvature over the free-surface band,
sum_j V_j W_ij s_j kappa_j / max(sum_j V_j W_ij s_j, 0.2) over the particles with
kappa_j != 0, j = i included."""

import numpy as np
import pytest

from sph.terms import curvature_band
from terms.common import check_term, pairs, surface_weight, wendland_c2

pytestmark = pytest.mark.unit


def reference(st, c, nf, dim):
    xij, r, mask = pairs(st.x, c["cutoff"], include_self=True)
    w, _ = wendland_c2(r, c["h"], dim)
    sw = surface_weight(st.nrm, c["normal_threshold"])
    vw = np.where(mask & (st.curv != 0)[None, :], st.m / st.rho * w * sw, 0.0)[:nf]
    return {"curv_band": (vw * st.curv[None, :]).sum(1) / np.maximum(vw.sum(1), 0.2)}


def _ramp(st, rng):
    """Few particles with a curvature, normals on and around the surface-weight ramp."""
    thr = 0.3 / (1.3 * 0.05)
    n = len(st.x)
    st.curv[:] = (1 + rng.random(n)) * (rng.random(n) < 0.1)
    st.nrm[:] = rng.standard_normal(st.nrm.shape)
    st.nrm[:] *= (thr * rng.uniform(0.5, 1.5, n) / np.linalg.norm(st.nrm, axis=1))[:, None]


@pytest.mark.parametrize("dim", (2, 3))
def test_curvature_band(dim, rng):
    """A particle with none of them in its support gets 0, one with a small weight sum a
    value scaled down by the floor."""
    want = check_term("curvature_band", reference, rng, dim, U=2.0, sigma=0.07,
                      include_self=True, finisher=curvature_band.finisher, prepare=_ramp)
    band = want["curv_band"]
    assert 0 < np.count_nonzero(band) < len(band)
    assert np.any((band != 0) & (np.abs(band) < 0.5))
