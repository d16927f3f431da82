"""Interface curvature kappa = -div_s n^ (Morris 2000, eq. 19), with the gradient corrected
by M = sum_j V_j F x_ij x_ij^T (Bonet & Lok 1999) and restricted to the tangent plane of
n^_i: kappa = -tr((E^T (-M) E)^-1 E^T T E), T = sum_j V_j s_j F x_ij (n^_j - n^_i)^T, each
neighbour with its surface weight s_j (and M likewise); 0 where s_i = 0 or the
tangential block is (near) singular."""

import numpy as np
import pytest

from sph.terms import curvature
from terms.common import check_term, pairs, surface_weight, wendland_c2

pytestmark = pytest.mark.unit


def _tangent_basis(n, dim):
    if dim == 2:
        return np.array([[-n[1]], [n[0]]])
    helper = np.array([1.0, 0, 0]) if abs(n[0]) < 0.9 else np.array([0, 1.0, 0])
    e1 = np.cross(n, helper)
    e1 /= np.linalg.norm(e1)
    return np.stack([e1, np.cross(n, e1)], axis=1)


def reference(st, c, nf, dim):
    xij, r, mask = pairs(st.x, c["cutoff"])
    _, f = wendland_c2(r, c["h"], dim)
    norm = np.linalg.norm(st.nrm, axis=1)
    sw = surface_weight(st.nrm, c["normal_threshold"])
    ok = sw > 0
    unit = np.where(ok[:, None], st.nrm / np.where(ok, norm, 1.0)[:, None], 0.0)
    kappa = np.zeros(nf)
    for i in np.nonzero(ok[:nf])[0]:
        js = np.nonzero(mask[i] & ok)[0]
        wgt = (st.m[js] / st.rho[js] * f[i, js] * sw[js])[:, None]
        X = xij[i, js]
        E = _tangent_basis(unit[i], dim)
        Ms = E.T @ (-((wgt * X).T @ X)) @ E
        Ts = E.T @ ((wgt * X).T @ (unit[js] - unit[i])) @ E
        if dim == 2 and Ms[0, 0] <= 1e-12 or \
                dim == 3 and abs(np.linalg.det(Ms)) <= 1e-8 * np.trace(Ms) ** 2:
            continue
        kappa[i] = -np.trace(np.linalg.solve(Ms, Ts))
    return {"curv": kappa}


def _disc_normals(st, rng, thr):
    """Normals of a disc (sphere) pointing outward, with noise, a share of unreliable
    (short) normals and a share on the smooth surface-weight ramp."""
    centre = st.x.mean(0)
    out = st.x - centre
    st.nrm[:] = out / np.linalg.norm(out, axis=1)[:, None] * 30.0
    st.nrm[:] += rng.standard_normal(st.nrm.shape) * 3.0
    st.nrm[rng.random(len(st.x)) < 0.2] *= 1e-3
    ramp = rng.random(len(st.x)) < 0.2  # |n| between 2/3 and 4/3 of the threshold
    unit = st.nrm[ramp] / np.linalg.norm(st.nrm[ramp], axis=1)[:, None]
    st.nrm[ramp] = unit * thr * rng.uniform(0.7, 1.3, (ramp.sum(), 1))


@pytest.mark.parametrize("dim", (2, 3))
def test_curvature(dim, rng):
    thr = 0.3 / (1.3 * 0.05)  # the wcsph normal threshold over h
    # the 2x2 tangent-block solve amplifies the sums' round-off by its condition number
    # (up to ~1e4 on random sparse neighbours), hence 1e-8 here instead of 1e-12
    want = check_term("curvature", reference, rng, dim, U=2.0, sigma=0.07,
                      finisher=curvature.finisher, rtol=1e-8,
                      prepare=lambda st, rng: _disc_normals(st, rng, thr))
    assert np.count_nonzero(want["curv"]) > 150 // 2
