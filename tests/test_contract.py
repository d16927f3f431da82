"""The case contract is complete: every name the harness reads of a case module, or of a
part beside it (plots, interFoam and Gerris set-ups, stability maps), is declared in
``validation.case`` (``REQUIRED``, ``OPTIONAL`` or ``PARTS``), and the cases hold what
belongs to them."""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

from validation.case import OPTIONAL, PARTS, REQUIRED, case_names, get_case

ROOT = Path(__file__).resolve().parents[1]
HOLDERS = ("case", "foam", "part")  # the names the harness gives a case module or part

pytestmark = pytest.mark.unit


def read_hooks() -> dict:
    """{name: [file]} of every name read of a case module or part in ``validation/``: an
    attribute of a variable named in ``HOLDERS``, or a getattr / hasattr on one."""
    found: dict = {}
    for path in sorted((ROOT / "validation").rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            name = None
            if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) \
                    and node.value.id in HOLDERS:
                name = node.attr
            elif isinstance(node, ast.Call) and isinstance(node.func, ast.Name) \
                    and node.func.id in ("getattr", "hasattr") and len(node.args) >= 2 \
                    and isinstance(node.args[1], ast.Constant) \
                    and any(h in ast.unparse(node.args[0]) for h in HOLDERS):
                name = node.args[1].value
            if name and not name.startswith("__"):
                found.setdefault(name, []).append(str(path.relative_to(ROOT)))
    return found


def test_every_hook_the_harness_reads_is_declared():
    declared = set(REQUIRED) | set(OPTIONAL) | {h for hooks in PARTS.values() for h in hooks}
    undeclared = {k: v for k, v in read_hooks().items() if k not in declared}
    assert undeclared == {}


def test_the_scan_finds_the_hooks_it_should():
    found = read_hooks()
    assert {"SWEEP", "score_series", "findings", "BOXES", "foam_series"} <= set(found)


def imports_of(path: Path, names) -> list:
    return [n for n in names if re.search(rf"\bcases\.{n}\b|from cases import {n}\b",
                                          path.read_text())]


def test_no_case_imports_another_and_the_harness_names_none():
    """The benchmark (``validation/bench``) is the one exception: its scene is the dam
    break's, scored with that case's own metrics."""
    names = case_names()
    for name in names:
        for path in (ROOT / "cases" / name).rglob("*.py"):
            others = [n for n in imports_of(path, names) if n != name]
            assert others == [], f"{path.relative_to(ROOT)} imports {others}"
    for folder in ("sph", "validation"):
        for path in (ROOT / folder).rglob("*.py"):
            if "bench" not in path.relative_to(ROOT).parts:
                assert imports_of(path, names) == [], path


def test_a_case_cites_only_tables_in_its_own_folder():
    for name in case_names():
        for table in getattr(get_case(name), "REFERENCES", ()):
            assert Path(table).parent == ROOT / "cases" / name and Path(table).is_file()


NAMES = r"(wcsph|muller|dfsph|adami|akinci|reflect|friction)"
COMPARED = re.compile(rf"(==|!=) *\"{NAMES}\"|\"{NAMES}\" *(==|!=)|\bin \(\"{NAMES}\"")


def test_no_scheme_or_wall_name_is_tested_outside_its_own_module():
    """A scheme or wall is asked (its defaults, ``engineering``, ``wall_particles``),
    never compared by name, outside ``sph/schemes`` and ``sph/walls``; a peer solver's
    module maps the peer's own scheme names to this suite's."""
    assert COMPARED.search('if scheme == "wcsph":') and COMPARED.search('w != "akinci"')
    own = ("sph/schemes/", "sph/walls/", "validation/solvers/")
    found = [f"{p.relative_to(ROOT)}:{k + 1}" for folder in ("sph", "validation", "cases")
             for p in (ROOT / folder).rglob("*.py")
             if not str(p.relative_to(ROOT)).startswith(own)
             for k, line in enumerate(p.read_text().splitlines()) if COMPARED.search(line)]
    assert found == []
