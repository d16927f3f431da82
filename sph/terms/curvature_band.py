"""Surface curvature carried over the free-surface band, for the CSF pressure offset.

kappa_band_i = sum_j V_j W_ij s_j kappa_j / max(sum_j V_j W_ij s_j, S_min), over the
particles j (i itself included) whose curvature :mod:`sph.terms.curvature` computed
(kappa_j != 0), each with its surface weight s_j. Where the weight sum exceeds S_min this
is a Shepard interpolation (Shepard 1968) of the surface curvature. S_min = 0.2 is just
below the sum a second-layer particle has (0.21 under a ring rim at R/20 and R/40, where
the rim itself has 0.59, the third layer 0.004), so the first two layers get the full
value, while a particle whose only weighted neighbour is a barely weighted one (s ~ 0,
whose own curvature rests on few neighbours) does not inherit that neighbour's value
whole: on the drop at eps = 0.1 such an interior particle got kappa = -3 and the run
diverged. The band value does two things the raw kappa does not:

* it smooths kappa along the surface over one support, which takes out the particle-scale
  (2 dx) noise of the discrete divergence of the normals;
* it gives the second layer, which the normal threshold leaves out, the same offset as
  the surface layer above it. Its truncated kernel sum is not zero either, and a layer
  without the offset next to one with it is a pressure jump of sigma kappa inside the
  liquid.

On the 2D oscillating drop (R/20 and R/40) the raw kappa let a surface-layer mode grow
until the run diverged within two periods; with the band value it did not.
"""

from numba import njit

from sph.loops.model import SCALAR, Finisher, Term
from sph.terms import TERMS
from sph.terms.curvature import weight_of

S_MIN = 0.2  # the floor of the weight sum (see above)


FIELDS = {"curv_band": "scalar"}  # curvature carried over the surface band

@njit(cache=True, inline="always")
def pair(i, j, r, xv, w, f, lap, s, normal_threshold):
    k = s.curv[j]
    if k == 0.0:
        return (0.0, 0.0)
    vw = s.m[j] / s.rho[j] * w * weight_of(s, j, normal_threshold)
    return (vw, vw * k)


@njit(cache=True)
def finish(i, s, out, wsum, ksum):
    out[i] = ksum / max(wsum, S_MIN)


@TERMS.add("curvature_band")
def build(cfg) -> Term:
    return Term(
        name="curvature_band",
        module=__name__,
        kernel=cfg.kernel,
        needs=("w",),
        slots=((SCALAR, "band_w"), (SCALAR, "band_k")),
        compact=True,
    )


def finisher(cfg):
    return Finisher(__name__, "finish", ("curv_band",))
