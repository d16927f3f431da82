"""The SPHERIC Test 2 scene's geometry: water and box filled to their exact faces, the
tank's wall rows half a spacing and more beyond each face at any spacing, the interFoam
block mesh with the box cut out, and the series measures its metrics read."""

import importlib
import math

import numpy as np
import pytest

from validation.case import get_case

pytestmark = pytest.mark.unit
CASE = "spheric_dam_break_3d"


def _scene():
    return get_case(CASE), importlib.import_module(f"cases.{CASE}.scene")


@pytest.mark.parametrize("dx", [0.1, 0.075, 0.05, 0.033])
def test_the_water_and_the_box_fill_their_boxes_to_the_faces(dx):
    _, scene = _scene()
    for lo, hi in (scene.WATER, scene.BOX):
        parts = scene.filled(lo, hi, dx, 1000.0)
        volume = float(np.prod(np.subtract(hi, lo)))
        assert math.isclose(parts.mass.sum(), 1000.0 * volume, rel_tol=1e-12)
        step = np.subtract(hi, lo) / np.rint(np.subtract(hi, lo) / dx).clip(1)
        assert np.allclose(parts.x.min(axis=0), np.add(lo, step / 2))
        assert np.allclose(parts.x.max(axis=0), np.subtract(hi, step / 2))


@pytest.mark.parametrize("dx", [0.1, 0.075, 0.05])
def test_every_wall_row_stands_half_a_spacing_and_more_beyond_its_face(dx):
    case, scene = _scene()
    lo, hi = (0.0, 0.0, 0.0), (*scene.TANK[:2], case.TANK_TOP)
    walls = scene.tank_walls(lo, hi, dx, 3, 1000.0, case.FACES).x
    assert not np.all((walls > lo) & (walls < np.asarray(hi)), axis=1).any()
    for axis, side in case.FACES:
        face = (lo if side < 0 else hi)[axis]
        beyond = np.round((walls[:, axis] - face) * side / dx, 9)
        rows = np.unique(beyond[beyond > 0])
        assert rows.tolist() == [0.5, 1.5, 2.5]
    assert walls[:, 2].max() < hi[2]  # the roof is open


def test_the_block_mesh_leaves_the_box_out_and_names_its_faces():
    case, _ = _scene()
    foam = importlib.import_module(f"cases.{CASE}.foam")
    mesh = foam.blocks(case.Params(), 0.55 / 6)
    assert len(mesh["blocks"]) == 4 * 3 * 3 - 1
    assert len(mesh["box"]) == 5  # four sides and the top; the floor is under it
    assert len(mesh["atmosphere"]) == 4 * 3  # the roof over every column of blocks
    zs, dz = foam.cell_centres_z(mesh)
    assert math.isclose(sum(dz), 1.0) and zs == sorted(zs)


def test_the_return_wave_and_the_window_error_read_a_series_as_defined():
    case, _ = _scene()
    t = np.linspace(0.0, 3.2, 3201)
    h = np.where(t < 2.5, 0.5 - 0.15 * t, 0.125 + 0.5 * (t - 2.5))  # falls, then rises
    assert math.isclose(case.return_time(t, h), 2.6, abs_tol=2e-3)
    assert math.isnan(case.return_time(t[:2000], h[:2000]))  # ends before the window does
    assert math.isclose(case.window_error(t, h + 0.01, t, h, (0.0, 2.0)), 0.01)
    assert math.isnan(case.window_error(t[:100], h[:100], t, h, (0.0, 2.0)))


def test_gerris_reads_a_gauge_as_its_wet_length_and_a_sensor_as_its_pressure(tmp_path):
    """From ``OutputLocation`` tables as gerris3D writes them: a gauge whose lowest k of
    2^level cells are full reads k / 2^level m, a half-full cell half of one; a sensor
    reads its point's P."""
    gerris = importlib.import_module("cases.spheric_dam_break_3d.gerris")
    case = get_case("spheric_dam_break_3d")
    p, level = case.Params(), 3
    probes = gerris.probe_points(p, level)
    n = 2**level
    assert len(probes["gauges"]) == 4 * n and len(probes["sensors"]) == 8
    header = "# 1:t 2:x 3:y 4:z 5:P 6:T\n"
    wet = {0: 2.5, 1: 0.0, 2: 3.0, 3: 5.0}  # cells of water up each gauge
    rows = []
    for t in (0.0, 0.005):
        for g, full in wet.items():
            for k in range(n):
                x, y, z = probes["gauges"][g * n + k]
                rows.append(f"{t} {x} {y} {z} 0 {np.clip(full - k, 0.0, 1.0)}")
    (tmp_path / "gauges").write_text(header + "\n".join(rows) + "\n")
    rows = [f"{t} 0 0 0 {100.0 * (k + 1) + t} 0" for t in (0.0, 0.005) for k in range(8)]
    (tmp_path / "sensors").write_text(header + "\n".join(rows) + "\n")
    series = gerris.gerris_series(p, tmp_path)
    for g, full in zip(("H1", "H2", "H3", "H4"), wet.values(), strict=True):
        assert series[g]["y"] == pytest.approx([full / n] * 2), g
    assert series["P1"]["y"] == [100.0, 100.005] and series["P8"]["y"][0] == 800.0
    assert series["H4"]["t"] == [0.0, 0.005]
