"""The README and the docs as a reader meets them: the README is short, and every
picture the README and the docs show is written by a command (``make docs``: the
report's verdict-matrix picture), never placed by hand; the verdict block and the
picture come from the results."""

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
pytestmark = pytest.mark.unit
README_LINES = 150  # what a reader takes in before going to the docs


def _pictures(path: Path) -> set:
    return {m for m in re.findall(r"!\[[^\]]*\]\(([^)]+)\)", path.read_text())}


def test_the_readme_is_short():
    assert len((ROOT / "README.md").read_text().splitlines()) <= README_LINES


def test_every_picture_of_the_readme_and_docs_is_written_by_make_docs():
    make = (ROOT / "Makefile").read_text()
    docs_target = make[make.index("\ndocs:"):].split("\n\n")[0]
    written = set(re.findall(r"--picture (\S+)", docs_target))
    assert written == {"docs/summary.png"}
    for page in [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]:
        for picture in _pictures(page):
            target = (page.parent / picture).resolve().relative_to(ROOT).as_posix()
            assert target in written, f"{page.name} shows {picture}, which no command writes"


def test_the_verdict_block_and_its_picture_come_from_the_results(tmp_path, monkeypatch):
    from validation.report import write_report
    from validation.report.blocks import VERDICTS, write_blocks

    monkeypatch.chdir(tmp_path)
    gate = {"metric": "pressure_l2", "value": 0.004, "limit": 0.01, "pass": True,
            "counts": True, "verdict": "pass"}
    runs = [{"case": "hydrostatic_column", "solver": "sph", "scheme": "wcsph",
             "group": "sweep", "gated": True, "status": "ok", "out": "runs/a",
             "params": {"H": 1.0, "dx": 1 / 30}, "wall_s": 1.0,
             "metrics": {"pressure_l2": 0.004}, "gates": [gate]},
            {"case": "hydrostatic_column", "solver": "interfoam", "scheme": "interfoam",
             "group": "sweep", "gated": True, "status": "ok", "cells_across": 40,
             "params": {"H": 1.0, "dx": 1 / 30}, "wall_s": 2.0,
             "metrics": {"pressure_l2": 0.02},
             "gates": [{**gate, "value": 0.02, "pass": False, "verdict": "known failure"}]}]
    summary = {"code": "abc", "quick": False, "runs": 2, "gates": 2, "verdicts": {},
               "interfoam_source": "runs"}
    write_report(runs, summary, tmp_path / "reports", [])
    readme = tmp_path / "README.md"
    readme.write_text(f"intro\n{VERDICTS[0]}\nstale\n{VERDICTS[1]}\nend\n")
    write_blocks({"runs": runs, "summary": summary}, [readme], tmp_path / "docs" / "m.png")
    text = readme.read_text()
    assert "stale" not in text and "![Each case against each method" in text
    assert "(docs/m.png)" in text and (tmp_path / "docs" / "m.png").stat().st_size > 5000
    assert "| sph-wcsph | 0.004 pass |" in text
    assert "| interfoam | 0.02 known |" in text


def test_a_case_docstring_reads_as_prose_on_its_page():
    from validation.report.prose import prose

    html = str(prose("One line.\n\nPhysics: a column, ``H`` high, see\n:func:`sph.eos.tait`;"
                     " *free* slip.\nReference: p < rho g H.\n\n- first\n  item\n- second"))
    assert html.startswith("<p>One line.</p>\n<p><b>Physics:</b> a column, <code>H</code>")
    assert "see <code>sph.eos.tait</code>; <em>free</em> slip.</p>" in html
    assert "<p><b>Reference:</b> p &lt; rho g H.</p>" in html
    assert html.endswith("<ul><li>first item</li><li>second</li></ul>")
