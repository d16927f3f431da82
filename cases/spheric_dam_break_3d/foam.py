"""interFoam set-up of SPHERIC Test 2 in three dimensions: the experiment's tank (open
roof at 1 m), the box cut out of a block mesh whose lines run along the box's faces, the
water's faces and the door's plane (4 x 3 x 3 blocks less the box's), water under air,
free-slip walls as for wcsph. Probed at every time step (at most 1 ms, the experiment's
rate): the gauge pressure ``p`` in the cell against each sensor's face, and alpha in
every cell up each gauge's vertical line, whose sum times the cells' heights is the
gauge's wet length, as the particles' probe reads it.
"""

from __future__ import annotations

import itertools

import numpy as np

from validation.foam.read import series as read_series
from validation.foam.spec import AIR, WATER_NU, FoamSpec, Phase

CELLS = (6, 8, 12)  # meshes of make validate, cells over the depth (16: about 50 min)

# hex faces (OpenFOAM's vertex order of a block, outward normals) by (axis, side)
HEX_FACES = {(0, -1): (0, 4, 7, 3), (0, 1): (1, 2, 6, 5), (1, -1): (0, 1, 5, 4),
             (1, 1): (3, 7, 6, 2), (2, -1): (0, 3, 2, 1), (2, 1): (4, 5, 6, 7)}
CORNERS = ((0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1),
           (0, 1, 1))


def mesh_lines(p) -> list:
    """The block boundaries along x, y and z."""
    from cases.spheric_dam_break_3d import scene

    (bx0, by0, _), (bx1, by1, bz1) = scene.BOX
    return [[0.0, bx0, bx1, scene.WATER[0][0], scene.TANK[0]],
            [0.0, by0, by1, scene.TANK[1]], [0.0, bz1, p.depth, scene.TANK[2]]]


def blocks(p, h: float) -> dict:
    """The vertices, blocks (vertex indices and cell counts) and patch faces of the
    mesh of spacing about ``h``."""
    lines = mesh_lines(p)
    n = [len(a) for a in lines]
    index = lambda i, j, k: i + n[0] * (j + n[1] * k)  # noqa: E731
    verts = [(x, y, z) for z in lines[2] for y in lines[1] for x in lines[0]]
    counts = [[max(1, round((a[m + 1] - a[m]) / h)) for m in range(len(a) - 1)] for a in lines]
    box = (1, 1, 0)
    out = {"vertices": verts, "blocks": [], "walls": [], "atmosphere": [], "box": []}
    for k, j, i in itertools.product(*(range(m - 1) for m in reversed(n))):
        if (i, j, k) == box:
            continue
        ids = [index(i + a, j + b, k + c) for a, b, c in CORNERS]
        out["blocks"].append((ids, (counts[0][i], counts[1][j], counts[2][k])))
        for (axis, side), face in HEX_FACES.items():
            at = [i, j, k]
            at[axis] += side
            patch = _patch(at, n, axis, side, box)
            if patch:
                out[patch].append(tuple(ids[f] for f in face))
    z = lines[2]
    out["dz"] = [(b - a) / c for a, b, c in zip(z[:-1], z[1:], counts[2], strict=True)]
    out["z_lines"], out["counts"] = lines[2], counts
    return out


def _patch(at, n, axis: int, side: int, box) -> str:
    """The patch of a block face whose neighbour block would be ``at``, or ''."""
    if tuple(at) == box:
        return "box"
    if 0 <= at[axis] < n[axis] - 1:
        return ""
    return "atmosphere" if (axis, side) == (2, 1) else "walls"


def cell_centres_z(mesh: dict) -> tuple:
    """(z of each cell centre up a vertical line, each cell's height)."""
    zs, dz = [], []
    for a, c, d in zip(mesh["z_lines"][:-1], mesh["counts"][2], mesh["dz"], strict=True):
        zs += [a + d * (m + 0.5) for m in range(c)]
        dz += [d] * c
    return zs, dz


def foam_spec(p, cells: int) -> FoamSpec:
    """``cells`` over the water's depth."""
    from cases.spheric_dam_break_3d import scene

    h = p.depth / cells
    mesh = blocks(p, h)
    zs, dz = cell_centres_z(mesh)
    bx1, bz1 = scene.BOX[1][0], scene.BOX[1][2]
    hx = (scene.WATER[0][0] - bx1) / mesh["counts"][0][2]  # the cells beyond the face
    hz = (p.depth - bz1) / mesh["counts"][2][1]
    sensors = [(c[0] + 0.5 * hx, c[1], c[2]) if axis == 0 else (c[0], c[1], c[2] + 0.5 * hz)
               for c, axis in scene.sensors().values()]
    gauges = [(x, scene.GAUGE_Y, z) for x in scene.GAUGES.values() for z in zs]
    return FoamSpec(
        case="spheric_dam_break_3d", lo=(0.0, 0.0, 0.0), hi=scene.TANK,
        cells=tuple(sum(c) for c in mesh["counts"]),
        cell_count=sum(int(np.prod(c)) for _, c in mesh["blocks"]),
        patches=dict(walls="slip", box="slip", atmosphere="atmosphere"),
        water=Phase(rho=p.rho0, nu=WATER_NU), air=AIR, sigma=0.0, g=(0.0, 0.0, -p.g),
        t_end=p.t_end, write_interval=p.t_end / 40, max_co=0.5, max_dt=1.0 / p.sample_hz,
        init="setFields", templates=(("setFieldsDict.j2", "system/setFieldsDict"),),
        context=dict(mesh=mesh, water=(scene.WATER[0], (*scene.WATER[1][:2], p.depth)),
                     sensors=sensors, gauges=gauges, gauge_dz=dz))


def foam_series(p, spec: FoamSpec, case_dir) -> dict:
    from cases.spheric_dam_break_3d import GAUGE_NAMES, SENSOR_NAMES

    pressure = read_series(case_dir, "sensors", "p")
    alpha = read_series(case_dir, "gauges", "alpha.water")
    dz = np.asarray(spec.context["gauge_dz"])
    heights = alpha[:, 1:].reshape(len(alpha), len(GAUGE_NAMES), dz.size) @ dz
    out = {s: {"t": pressure[:, 0].tolist(), "y": pressure[:, 1 + k].tolist()}
           for k, s in enumerate(SENSOR_NAMES)}
    out.update({g: {"t": alpha[:, 0].tolist(), "y": heights[:, k].tolist()}
                for k, g in enumerate(GAUGE_NAMES)})
    return out


def foam_metrics(p, spec: FoamSpec, case_dir, series: dict) -> dict:
    from cases.spheric_dam_break_3d import score_series

    return score_series(p, series)


def _gates():
    from cases.spheric_dam_break_3d import GATES as SPH_GATES

    return [g.for_grid_solver() for g in SPH_GATES if g.engineering]


GATES = _gates()
