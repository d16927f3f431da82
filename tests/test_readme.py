"""The falling-block snippet of docs/core.md runs both schemes and writes VTU/PVD files that
meshio reads back with the documented arrays."""

import re
from pathlib import Path

import meshio
import numpy as np
import pytest

from sph import read_pvd

pytestmark = pytest.mark.smoke
README = Path(__file__).resolve().parents[1] / "docs" / "core.md"


def test_readme_snippet_writes_readable_snapshots(tmp_path, monkeypatch, capsys):
    code = re.search(r"## The core in ten lines.*?```python\n(.*?)```", README.read_text(),
                     re.S).group(1)
    monkeypatch.chdir(tmp_path)
    exec(compile(code, "docs/core.md", "exec"), {})
    printed = capsys.readouterr().out
    assert re.search(r"^wcsph ok t=0.500 \d+ steps", printed, re.M), printed
    for name in ("wcsph", "muller"):
        found = re.search(rf"^{name} (ok|diverged) t=([0-9.]+) \d+ steps", printed, re.M)
        assert found, printed
        series = read_pvd(tmp_path / "runs" / "falling_block" / name / "snapshots.pvd")
        times = [t for t, _ in series]
        assert times == sorted(times) and times[0] == 0.0
        assert times[-1] == pytest.approx(float(found.group(2)), abs=1e-3)
        assert len(series) >= (11 if found.group(1) == "ok" else 2)
        mesh = meshio.read(series[-1][1])
        for array in ("velocity", "density", "pressure", "mass", "kind"):
            assert array in mesh.point_data
        assert mesh.point_data["velocity"].shape == (len(mesh.points), 3)
        assert set(np.unique(mesh.point_data["kind"])) <= {0, 1}
        fluid = mesh.point_data["kind"] == 0
        assert fluid.sum() == 400
        assert np.all(np.isfinite(mesh.point_data["pressure"]))
