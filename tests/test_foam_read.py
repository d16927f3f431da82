"""The interFoam readers on a small committed case tree (``tests/fixtures/foam_case``,
3 x 2 cells of 0.1 m made by blockMesh, with hand-written fields and tables), without
OpenFOAM."""

from pathlib import Path

import numpy as np
import pytest

from validation.foam import read

pytestmark = pytest.mark.unit
CASE = Path(__file__).parent / "fixtures" / "foam_case"


def test_written_times_and_cell_fields():
    assert read.written_times(CASE) == [0.0, 0.5]
    f = read.cell_fields(CASE)  # the last time
    assert f.t == 0.5
    order = np.lexsort((f.xy[:, 0], f.xy[:, 1]))
    assert np.allclose(f.xy[order], [[0.05, 0.05], [0.15, 0.05], [0.25, 0.05],
                                     [0.05, 0.15], [0.15, 0.15], [0.25, 0.15]])
    assert np.allclose(f.area, 0.01)
    assert np.allclose(f["alpha.water"][order], [1, 1, 0, 1, 0, 0])
    assert np.allclose(read.cell_fields(CASE, 0.1)["alpha.water"], 1.0)  # nearest: t = 0


def test_series_joins_restarts_in_time_order():
    rows = read.series(CASE, "probes", "p")
    assert np.allclose(rows, [[0, 1000], [0.1, 1010.5], [0.2, 1020]])
    with pytest.raises(FileNotFoundError):
        read.series(CASE, "probes", "U")


def test_sampled_lines_and_the_last_crossing():
    [(t, x, alpha)] = read.sampled_lines(CASE, "lines", "floor", "alpha.water")
    assert t == 0.5 and np.allclose(x, [0.05, 0.15, 0.25])
    assert read.last_crossing(x, alpha) == pytest.approx(0.15 + 0.3 / 0.6 * 0.1)
    assert np.isnan(read.last_crossing(x, np.zeros(3)))
    assert read.last_crossing(x, np.ones(3)) == 0.25
