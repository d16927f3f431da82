"""interFoam: case generation from the case parameters (unit), failure handling with a
fake interFoam on PATH (smoke), and the accuracy gates of real coarse runs (gates)."""

import os
import shutil
import stat

import pytest

from validation.case import case_names, get_case, optional_part
from validation.foam.generate import render_case
from validation.params import build_params
from validation.solvers.interfoam import foam_module, missing_tools, run_interfoam

HAVE_FOAM = not missing_tools()
NO_FOAM = ("OpenFOAM is not installed (apt-get install -y openfoam failed or was not "
           "allowed): the real interFoam runs were NOT checked")


def _spec(name, cells=10, **overrides):
    case = get_case(name)
    params = build_params(case.Params, overrides)
    return params, foam_module(case).foam_spec(params, cells)


@pytest.mark.unit
@pytest.mark.parametrize("name", [n for n in case_names()
                                  if optional_part(get_case(n), "foam")])
def test_every_case_generates_a_case_folder(name):
    _, spec = _spec(name)
    files = render_case(spec)
    for required in ("system/controlDict", "system/fvSchemes", "system/fvSolution",
                     "system/blockMeshDict", "constant/transportProperties", "constant/g",
                     "0/U", "0/p_rgh", "0/alpha.water", "Allrun"):
        assert required in files
    if "mesh" in spec.context:  # a 3D block mesh of the case's own: no empty faces
        assert "frontAndBack" not in files["system/blockMeshDict"]
        assert "empty" not in files["0/U"] and "hex" in files["system/blockMeshDict"]
    else:  # one cell thick, its front and back faces empty
        assert "frontAndBack" in files["system/blockMeshDict"]
        assert f"({spec.cells[0]} {spec.cells[1]} 1)" in files["system/blockMeshDict"]
    assert "bin/tools/RunFunctions" not in files["Allrun"] and "interFoam" in files["Allrun"]


@pytest.mark.unit
def test_generated_numbers_come_from_the_params():
    _, spec = _spec("hydrostatic_column", H=0.5, width=0.5)
    files = render_case(spec)
    assert "0.5 1)" in files["system/setFieldsDict"]  # the water depth
    assert f"endTime         {spec.t_end};" in files["system/controlDict"]
    _, spec = _spec("poiseuille", F=2e-4)
    files = render_case(spec)
    assert "0.2 0 0" in files["constant/fvOptions"]  # rho F = 1000 * 2e-4
    assert "cyclic" in files["0/U"] and "neighbourPatch right" in files["system/blockMeshDict"]


def _fake_tools(folder, rc_interfoam):
    folder.mkdir()
    for tool, rc, text in (("blockMesh", 0, "mesh"), ("setFields", 0, "set"),
                           ("interFoam", rc_interfoam, "Time = 0.001\n--> FOAM FATAL ERROR: "
                                                        "fake solver crash")):
        path = folder / tool
        path.write_text(f"#!/bin/sh\nprintf '{text}\\n'\nexit {rc}\n")
        path.chmod(path.stat().st_mode | stat.S_IEXEC)


@pytest.mark.smoke
def test_a_crashing_interfoam_gives_failed_with_the_log_tail(tmp_path, monkeypatch):
    _fake_tools(tmp_path / "bin", 1)
    monkeypatch.setenv("PATH", f"{tmp_path / 'bin'}{os.pathsep}{os.environ['PATH']}")
    case = get_case("hydrostatic_column")
    result = run_interfoam(case, build_params(case.Params, {}), 10, tmp_path / "out")
    assert result["status"] == "failed"
    assert "fake solver crash" in result["reason"]
    assert (tmp_path / "out" / "result.json").exists()
    assert (tmp_path / "out" / "case" / "Allrun").exists()


@pytest.mark.smoke
def test_a_failed_companion_run_leaves_its_metrics_nan_with_the_reason(tmp_path, monkeypatch):
    """The drop at rest runs beside a finished oscillating drop; when it crashes, its two
    metrics are NaN with the crash in their note, and the main run's metrics stand."""
    from validation.solvers.interfoam import with_companions

    _fake_tools(tmp_path / "bin", 1)
    monkeypatch.setenv("PATH", f"{tmp_path / 'bin'}{os.pathsep}{os.environ['PATH']}")
    case = get_case("droplet_oscillation")
    finished = {"status": "ok", "metrics": {"period_error": 0.17}, "cells_across": 10,
                "openfoam": "fake", "nprocs": 1}
    result = with_companions(case, build_params(case.Params, {}), finished, tmp_path)
    assert result["metrics"]["period_error"] == 0.17
    assert all(result["metrics"][k] != result["metrics"][k]  # NaN
               for k in ("laplace_jump_error", "spurious_speed"))
    note = result["metric_notes"]["laplace_jump_error"]
    assert note.startswith("the static run failed: ") and "last lines of log." in note
    assert result["companions"]["static"]["status"] == "failed"
    assert (tmp_path / "static" / "Allrun").exists() and (tmp_path / "result.json").exists()


@pytest.mark.smoke
def test_the_suite_goes_on_after_a_failed_interfoam(tmp_path, monkeypatch):
    from validation.job import Job
    from validation.suite import execute

    _fake_tools(tmp_path / "bin", 1)
    monkeypatch.setenv("PATH", f"{tmp_path / 'bin'}{os.pathsep}{os.environ['PATH']}")
    bad = execute(Job("hydrostatic_column", "interfoam", "interfoam", str(tmp_path / "f"),
                      size=10))
    good = execute(Job("hydrostatic_column", "sph", "wcsph", str(tmp_path / "s"),
                       overrides={"dx": 0.1, "t_end": 0.01}, size=0.1))
    assert bad["status"] == "failed" and good["status"] == "ok"


@pytest.mark.smoke
def test_missing_interfoam_is_reported_not_crashed(tmp_path, monkeypatch):
    empty = tmp_path / "empty"
    empty.mkdir()
    for tool in ("sh", "python3"):
        if shutil.which(tool):
            os.symlink(shutil.which(tool), empty / tool)
    monkeypatch.setenv("PATH", str(empty))
    case = get_case("poiseuille")
    result = run_interfoam(case, build_params(case.Params, {}), 10, tmp_path / "out")
    assert result["status"] == "failed" and "apt-get install -y openfoam" in result["reason"]


# case: (reason, {metric: bound}); a bound is the value measured at the coarse mesh plus
# about 15% of it, asserted before the gate so that a known failure that gets worse fails
KNOWN = {
    "droplet_oscillation": ("interFoam's period is 17.6% long at 10 cells across R: its "
                            "curvature from the compressed alpha field is biased, and the "
                            "Laplace jump of the drop at rest is 12% low",
                            {"period_error": 0.20, "laplace_jump_error": 0.14}),
}
COARSE = {"hydrostatic_column": 20, "poiseuille": 15, "dam_break": 10,
          "droplet_oscillation": 10}


@pytest.mark.gates
@pytest.mark.parametrize("name", [
    pytest.param(n, marks=pytest.mark.xfail(reason=KNOWN[n][0], strict=True,
                                            raises=AssertionError)) if n in KNOWN
    else n for n in COARSE])
def test_interfoam_gates_at_a_coarse_mesh(name, tmp_path, record_property):
    if not HAVE_FOAM:
        pytest.skip(NO_FOAM)
    case = get_case(name)
    result = run_interfoam(case, build_params(case.Params, {}), COARSE[name], tmp_path)
    for g in result["gates"]:
        record_property(g["metric"], g["value"])
    bounds = KNOWN.get(name, ("", {}))[1]
    worse = {m: result["metrics"].get(m) for m, b in bounds.items()
             if not result["metrics"].get(m, float("inf")) <= b}
    if result["status"] != "ok" or not result["gates"] or worse:
        # not an AssertionError, so that a strict expected failure cannot absorb it
        raise RuntimeError(f"{name}: {result['status']} {result['reason'][:300]}; gates "
                           f"{len(result['gates'])}; beyond a known failure's bound: {worse}")
    assert all(g["pass"] for g in result["gates"]), result["gates"]
