"""Reuse of finished runs: every kind of input change forces a rerun, an unchanged run is
reused, an unfinished one is not, and a change of post-processing code makes a reused
interFoam run be read again."""

import dataclasses
import json

import pytest

from validation import reuse as suite
from validation.case import get_case
from validation.foam.generate import case_key
from validation.params import build_params
from validation.plan import sph_job
from validation.solvers.interfoam import SOLVER as FOAM
from validation.solvers.interfoam import build_case, foam_module
from validation.solvers.sph import key_of

pytestmark = pytest.mark.unit


def _key(job, digest="code1"):
    params = build_params(get_case(job.case).Params, job.overrides)
    return key_of(job, params, digest)


def test_each_sph_input_changes_the_key():
    base = sph_job("hydrostatic_column", "wcsph", 0.05)
    keys = {
        "base": _key(base),
        "dx": _key(sph_job("hydrostatic_column", "wcsph", 0.04)),
        "scheme": _key(sph_job("hydrostatic_column", "muller", 0.05)),
        "option": _key(sph_job("hydrostatic_column", "wcsph", 0.05, {"cfl": 0.2})),
        "parameter": _key(dataclasses.replace(base, overrides={"dx": 0.05, "t_end": 1.0})),
        "code": _key(base, "code2"),
        "threads": _key(dataclasses.replace(base, threads=2)),
        "budget": _key(dataclasses.replace(base, max_steps=100)),
    }
    assert len(set(keys.values())) == len(keys), keys
    assert _key(base) == keys["base"]  # and the same inputs give the same key


def test_code_digest_follows_the_sources(tmp_path, monkeypatch):
    files = {"sph/a.py": "x = 1\n", "cases/__init__.py": "", "validation/__init__.py": "",
             "validation/runner.py": "def run():\n    from validation import geo\n",
             "validation/geo.py": "g = 1\n", "validation/score.py": "s = 1\n",
             "validation/unused.py": "u = 1\n", "validation/report/page.py": "y = 1\n",
             "cases/flow/__init__.py": "from validation import score\n",
             "cases/flow/plots.py": "y = 1\n", "cases/other/__init__.py": "x = 1\n"}
    for rel, text in files.items():
        (tmp_path / rel).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / rel).write_text(text)
    monkeypatch.setattr(suite, "ROOT", tmp_path)

    def edit(rel, text="z = 2\n"):
        (tmp_path / rel).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / rel).write_text(text)
        return suite.code_digest("flow"), suite.code_digest("other"), suite.code_digest()

    first = edit("validation/unused.py", "u = 1\n")
    for rel in ("validation/report/page.py", "cases/flow/plots.py", "validation/unused.py"):
        assert edit(rel) == first, rel  # the report, the plots, a module no run imports
    flow, other, whole = edit("cases/other/__init__.py")  # another case
    assert flow == first[0] and other != first[1] and whole != first[2]
    new = edit("cases/new/__init__.py", "x = 3\n")  # a case added
    assert new[:2] == (flow, other) and new[2] != whole
    after = edit("validation/score.py")  # imported by flow's module only
    assert after[0] != flow and after[1] == other
    after = edit("validation/geo.py")  # on every run's path
    assert after[0] != flow and after[1] != other
    for rel in ("cases/flow/__init__.py", "sph/a.py"):  # its own folder, the core
        before, after = after, edit(rel, "k = 5\n" if rel == "sph/a.py" else "k = 5\n"
                                    "from validation import score\n")
        assert after[0] != before[0], rel


def test_cached_reuses_only_finished_runs_with_the_same_key(tmp_path):
    (tmp_path / "result.json").write_text(json.dumps({"status": "ok", "input_key": "k1"}))
    assert suite.cached(tmp_path, "k1")["status"] == "ok"
    assert suite.cached(tmp_path, "k2") is None
    (tmp_path / "result.json").write_text(json.dumps({"status": "interrupted",
                                                      "input_key": "k1"}))
    assert suite.cached(tmp_path, "k1") is None
    (tmp_path / "result.json").write_text('{"status": "ok", "inp')  # truncated
    assert suite.cached(tmp_path, "k1") is None


def test_interfoam_key_follows_mesh_templates_and_version():
    case = get_case("hydrostatic_column")
    foam = foam_module(case)
    params = build_params(case.Params, {})
    _, files, key = build_case(foam, params, 10, 1, "v1912")
    assert key == build_case(foam, params, 10, 1, "v1912")[2]
    assert key != build_case(foam, params, 12, 1, "v1912")[2]
    assert key != build_case(foam, params, 10, 1, "v2006")[2]
    edited = dict(files, **{"system/fvSchemes": files["system/fvSchemes"] + "\n// edit\n"})
    assert case_key(edited, "v1912") != key  # a template edit changes the case files


def test_a_stale_post_key_reads_the_case_again(tmp_path, monkeypatch):
    case = get_case("hydrostatic_column")
    params = build_params(case.Params, {})
    (tmp_path / "case").mkdir()
    calls = []

    def fake_post(foam, p, spec, case_dir):
        calls.append(case_dir)
        return {"pressure_l2": 1e-6}, {}, {}

    monkeypatch.setattr("validation.solvers.interfoam.post_process", fake_post)
    result = {"status": "ok", "cells_across": 10, "case_dir": "case", "metrics": {},
              "post_key": FOAM.post_key(case)}
    assert FOAM.refresh(case, params, result, tmp_path) is result and not calls
    stale = dict(result, post_key="old")
    fresh = FOAM.refresh(case, params, stale, tmp_path)
    assert calls and fresh["metrics"] == {"pressure_l2": 1e-6}
    assert fresh["post_key"] == FOAM.post_key(case) and fresh["gates"][0]["pass"]
    assert json.loads((tmp_path / "result.json").read_text())["post_key"] == \
        FOAM.post_key(case)


@pytest.mark.parametrize("content", [b"null", b"[1, 2]", b'"str"', b"\xff\xfe\x00binary",
                                     b'{"status": "ok", "input_key": "k1"'])
def test_a_damaged_result_is_treated_as_absent(tmp_path, content):
    (tmp_path / "result.json").write_bytes(content)
    assert suite.cached(tmp_path, "k1") is None
