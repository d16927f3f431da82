"""The house's layering: no import circle in ``sph/`` or ``validation/``, the core imports
nothing above it, and no source file there is over 400 lines."""

from __future__ import annotations

from pathlib import Path

import pytest

from validation.imports import circles, closure, graph

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("sph", "validation")
MAX_LINES = 400

pytestmark = pytest.mark.unit


def test_no_import_circle():
    assert circles(graph(ROOT, PACKAGES)) == []


def test_the_circle_finder_finds_one():
    assert circles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]


def test_a_lazy_import_is_an_edge(tmp_path):
    (tmp_path / "p").mkdir()
    (tmp_path / "p" / "__init__.py").write_text("")
    (tmp_path / "p" / "a.py").write_text("def f():\n    from p import b\n")
    (tmp_path / "p" / "b.py").write_text("from . import a\n")
    found = graph(tmp_path, ("p",))
    assert found["p.a"] == {"p", "p.b"} and found["p.b"] == {"p", "p.a"}
    assert circles(found) == [["p.a", "p.b"]] and closure(found, ["p.a"]) == {"p", "p.a", "p.b"}


def test_the_core_imports_nothing_above_it():
    above = {name: sorted(t for t in targets if not t.startswith("sph"))
             for name, targets in graph(ROOT, PACKAGES).items() if name.startswith("sph")}
    assert {k: v for k, v in above.items() if v} == {}


def test_no_file_over_the_limit():
    long = {str(p.relative_to(ROOT)): n for pkg in PACKAGES for p in (ROOT / pkg).rglob("*.py")
            if (n := len(p.read_text().splitlines())) > MAX_LINES}
    assert long == {}
