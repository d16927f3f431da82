"""The guides' examples work: the code blocks of ``docs/adding_a_case.md``,
``docs/adding_a_term.md`` and ``docs/adding_a_solver.md`` are written into a fresh copy
of the project, with no other edit, and the new case appears in ``list``, ``run``,
``validate --quick`` and the report; the new term in ``list --schemes``, its own NumPy
test and a run; the new solver in ``run --solver``, with the results of this suite's own
SPH reproduced through the peer path."""

import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
pytestmark = pytest.mark.smoke
BLOCK = re.compile(r"^```(?:python|toml) ([^\n]*)\n(.*?)^```", re.M | re.S)


def _apply(guide: Path, root: Path) -> list:
    """Write every ``file=PATH`` block of ``guide`` under ``root`` (a block with
    ``after=TEXT`` goes in after the line holding TEXT); returns the paths."""
    written = []
    for info, code in BLOCK.findall(guide.read_text()):
        path = root / re.search(r"file=(\S+)", info).group(1)
        anchor = re.search(r"after=(\S+)", info)
        if anchor:
            lines = path.read_text().splitlines(keepends=True)
            at = next(k for k, line in enumerate(lines) if anchor.group(1) in line)
            path.write_text("".join(lines[: at + 1]) + code + "".join(lines[at + 1:]))
        else:
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(code)
        written.append(path)
    return written


@pytest.fixture(scope="module")
def copy(tmp_path_factory):
    root = tmp_path_factory.mktemp("project")
    for folder in ("sph", "validation", "cases", "tests"):
        shutil.copytree(ROOT / folder, root / folder,
                        ignore=shutil.ignore_patterns("__pycache__", "regression.json"))
    shutil.copy(ROOT / "pyproject.toml", root)
    for guide in ("adding_a_case.md", "adding_a_term.md", "adding_a_solver.md"):
        assert _apply(ROOT / "docs" / guide, root), guide
    return root


def _run(root, *args, timeout=600):
    env = dict(os.environ, PYTHONPATH=str(root))
    return subprocess.run([sys.executable, *args], cwd=root, env=env, capture_output=True,
                          text=True, timeout=timeout)


def test_the_guide_case_runs_through_list_run_validate_and_the_report(copy):
    listed = _run(copy, "-m", "validation", "list")
    assert listed.returncode == 0 and "shear_wave:" in listed.stdout, listed.stderr
    assert "shear_wave-re20:" in listed.stdout and "nu = 0.05" in listed.stdout
    at_set = _run(copy, "-m", "validation", "run", "shear_wave-re20", "--dry-run")
    assert at_set.returncode == 0 and "estimate" in at_set.stdout, at_set.stderr
    run = _run(copy, "-m", "validation", "run", "shear_wave", "--quiet")
    assert run.returncode == 0, run.stdout + run.stderr
    assert "gate decay_rate_error <= 0.1: pass" in run.stdout
    suite = copy / "reports" / "results.json"  # the whole suite's, which must stay
    suite.parent.mkdir(exist_ok=True)
    suite.write_text('{"runs": [], "summary": {}}')
    val = _run(copy, "-m", "validation", "validate", "--quick", "--case", "shear_wave")
    assert val.returncode == 0, val.stdout[-3000:] + val.stderr[-3000:]
    data = json.loads((copy / "reports" / "shear_wave" / "results.json").read_text())
    assert {(r["case"], r["scheme"]) for r in data["runs"]} == {
        ("shear_wave", "wcsph"), ("shear_wave", "muller"), ("shear_wave", "dfsph")}
    own = copy / "reports" / "shear_wave"  # its own report: the suite's stays as it is
    page = (own / "shear_wave.html").read_text()
    assert "no grid-solver set-up" in page and "decay_rate_error" in page
    assert 'href="shear_wave.html"' in (own / "index.html").read_text()
    assert suite.read_text() == '{"runs": [], "summary": {}}'


def test_the_guide_case_uses_every_optional_hook_but_surrounded(copy):
    """``surrounded`` only means something for a fluid with surface tension."""
    code = _run(copy, "-c", "import json; import cases.shear_wave as c; "
                "from validation.case import OPTIONAL; "
                "print(json.dumps(sorted(k for k in OPTIONAL if not hasattr(c, k))))")
    assert json.loads(code.stdout) == ["surrounded"], code.stderr
    page = (copy / "reports" / "shear_wave" / "shear_wave.html").read_text()
    assert "the decay rate at dx =" in page and "shear_wave_rms_speed.png" in page


def _digests(root) -> dict:
    code = ("import json; from validation.case import case_names; "
            "from validation.reuse import code_digest; "
            "print(json.dumps({n: code_digest(n) for n in case_names()}))")
    done = _run(root, "-c", code)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout)


def test_adding_the_guide_case_redoes_no_other_case_s_runs(tmp_path):
    """The guide's case folder, on its own in a fresh copy, leaves the reuse key of every
    other case's runs as it is; so does an edit of a case's plots."""
    for folder in ("sph", "validation", "cases"):
        shutil.copytree(ROOT / folder, tmp_path / folder,
                        ignore=shutil.ignore_patterns("__pycache__"))
    before = _digests(tmp_path)
    assert all(p.is_relative_to(tmp_path / "cases" / "shear_wave")
               for p in _apply(ROOT / "docs" / "adding_a_case.md", tmp_path))
    after = _digests(tmp_path)
    assert set(after) == set(before) | {"shear_wave"}
    assert {n: after[n] for n in before} == before
    plots = tmp_path / "cases" / "shear_wave" / "plots.py"
    plots.write_text(plots.read_text() + "\n# an edit of the page only\n")
    assert _digests(tmp_path) == after


def test_the_guide_term_is_registered_tested_and_runs(copy):
    listed = _run(copy, "-m", "validation", "list", "--schemes")
    assert "beta = 0 [>=0]" in listed.stdout, listed.stderr
    tests = _run(copy, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                 "tests/terms/test_artificial_viscosity_beta.py",
                 "tests/terms/test_every_term.py")
    assert tests.returncode == 0, tests.stdout[-3000:]
    assert "artificial_viscosity_beta" in _run(
        copy, "-m", "pytest", "--collect-only", "-q", "tests/terms").stdout
    out = copy / "beta_run"
    run = _run(copy, "-m", "validation", "run", "dam_break", "--option", "beta=1",
               "--dx", "0.0095", "--t-end", "0.02", "--quiet", "--out", str(out))
    assert run.returncode == 0, run.stdout + run.stderr
    result = json.loads((out / "result.json").read_text())
    assert result["status"] == "ok"
    assert "term:artificial_viscosity_beta" in result["scheme_parts"]["parts"]
    assert result["scheme_overrides"] == {"beta": 1.0}


def test_the_guide_kernel_and_wall_are_one_file_each_tested_and_run(copy):
    listed = _run(copy, "-m", "validation", "list", "--schemes").stdout
    assert "lucy_quartic" in listed and "friction = 0.5 [(0,1]]" in listed
    assert re.search(r"walls = 'adami' \[[^]]*friction", listed)
    tests = _run(copy, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-k", "lucy_quartic",
                 "tests/test_kernels.py", "tests/test_wall_friction.py")
    assert tests.returncode == 0 and " passed" in tests.stdout, tests.stdout[-3000:]
    for name, opts in (("hydrostatic_column", ["kernel=lucy_quartic", "hdx=2.6"]),
                       ("dam_break", ["walls=friction"])):
        out = copy / f"guide_{name}"
        scheme = "muller" if name == "dam_break" else "wcsph"
        run = _run(copy, "-m", "validation", "run", name, "--scheme", scheme,
                   *[a for o in opts for a in ("--option", o)], "--t-end", "0.05",
                   "--quiet", "--out", str(out))
        assert run.returncode == 0, run.stdout + run.stderr
        result = json.loads((out / "result.json").read_text())
        assert result["status"] == "ok", result["reason"]
    assert "walls:friction (reflecting faces with friction)" in result["scheme_parts"]["parts"]


@pytest.mark.parametrize("name, dx, t_end", [("hydrostatic_column", "0.1", "0.6"),
                                             ("dam_break", "0.0047625", "0.1")])
def test_the_guide_solver_reproduces_this_suites_sph_through_the_peer_path(copy, name, dx,
                                                                            t_end):
    got = {}
    for solver in ("sph", "loopback"):
        run = _run(copy, "-m", "validation", "run", name, "--solver", solver, "--dx", dx,
                   "--t-end", t_end, "--quiet", "--out", f"runs/guide-{solver}-{name}")
        assert run.returncode == 0, run.stdout[-2000:] + run.stderr[-2000:]
        got[solver] = json.loads((copy / f"runs/guide-{solver}-{name}" / "result.json")
                                 .read_text())
    assert got["loopback"]["solver"] == "loopback" and got["loopback"]["metrics"]
    assert got["loopback"]["metrics"] == got["sph"]["metrics"]
    assert got["loopback"]["series"] == got["sph"]["series"]
    assert [g["pass"] for g in got["loopback"]["gates"]] == [g["pass"] for g in
                                                             got["sph"]["gates"]]
