"""Probes of a three-dimensional scene that measure as a tank experiment's instruments
do, made the same way of every particle solver.

* :func:`column_height`: the height of the water column over a point of the floor, as a
  wave gauge (a vertical wire or capacitance probe) reads it: the length of the probe's
  line that is wet, h(x, y) = integral over z of c(x, y, z), with c the kernel-summed
  water fraction of the particles, sum_j V_j W(|r - r_j|), clipped to [0, 1]. The floor's
  image of each particle fills the kernel's support below the floor, so that c = 1 in the
  water down to the floor and a still layer of depth H reads H to within the smoothing of
  its surface. Spray above the surface adds what it wets, as it does on a wire.
* :func:`face_pressure`: the mean pressure over a circular sensor face on a wall, the
  face sampled on rings of points, each weighted by its share of the face's area, each
  point's pressure the Shepard average of the fluid within ``radius``
  (:func:`validation.probes.shepard_pressures`).

The water fraction's kernel is Wendland C2 at h = 1.3 dx, as in the two-dimensional
probes (:data:`validation.probe_loops.FRACTION_KERNEL`), in its three-dimensional form.
"""

from __future__ import annotations

import numpy as np

from validation.probe_loops import FRACTION_HDX, FRACTION_KERNEL, line_fraction
from validation.probes import shepard_pressures


def column_height(sim, at, dx: float, top: float, step: float = 0.25) -> float:
    """The wet length of a vertical line at ``at`` = (x, y) from the floor to ``top``:
    the integral of min(c, 1) over z, sampled every ``step`` dx (midpoint rule); c as
    above, summed in one pass (:func:`validation.probe_loops.line_fraction`)."""
    from sph.kernels import get_kernel

    s, nf = sim.state, sim.nf
    kernel = get_kernel(FRACTION_KERNEL)
    h = FRACTION_HDX * dx
    dz = step * dx
    z = (np.arange(int(np.ceil(top / dz))) + 0.5) * dz
    c = line_fraction(np.ascontiguousarray(s.x[:nf]), s.m[:nf] / s.rho[:nf],
                      float(at[0]), float(at[1]), z, h, kernel.norm(3, h), kernel.support * h)
    return float(np.minimum(c, 1.0).sum() * dz)


def face_points(centre, axis: int, diameter: float, rings: int = 3) -> tuple:
    """(points, areas) covering a disc of ``diameter`` about ``centre`` in the plane
    normal to coordinate ``axis``: the centre, for the disc of radius a / 2, then ring k
    (k = 1 .. rings - 1) of 6 k points at radius k a, each for its share of the annulus
    between (k - 1/2) a and (k + 1/2) a, a = R / (rings - 1/2); the areas sum to pi R^2."""
    centre = np.asarray(centre, float)
    u, v = [a for a in range(3) if a != axis]
    step = 0.5 * diameter / (rings - 0.5)
    points, areas = [centre], [np.pi * (0.5 * step) ** 2]
    for k in range(1, rings):
        theta = (np.arange(6 * k) + 0.5 * (k % 2)) * 2 * np.pi / (6 * k)
        ring = np.repeat(centre[None, :], 6 * k, axis=0)
        ring[:, u] += k * step * np.cos(theta)
        ring[:, v] += k * step * np.sin(theta)
        points.extend(ring)
        areas += [np.pi * step ** 2 * 2 * k / (6 * k)] * (6 * k)
    return np.array(points), np.array(areas)


def face_pressure(sim, centre, axis: int, diameter: float, radius: float) -> float:
    """The mean pressure over a circular sensor face, the area-weighted mean over
    :func:`face_points` of each point's Shepard average within ``radius``; 0 where no
    fluid is in range, as a dry sensor reads its ambient pressure."""
    points, areas = face_points(centre, axis, diameter)
    return float((areas * shepard_pressures(sim, points, radius)).sum() / areas.sum())
