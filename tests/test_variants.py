"""Named scheme variants, the gates that name one, the fraction of t_end a run missed, and
the numbers that say why a run diverged."""

import json
import math
from types import SimpleNamespace

import numpy as np
import pytest

from sph.schemes import variant_of, variant_options
from validation.case import Gate, check_gates
from validation.diagnosis import closest_pair, diagnose, sentence
from validation.plan import sweep_jobs
from validation.report.analysis import method, variants_table
from validation.runner import unfinished
from validation.solvers.sph import variants

pytestmark = pytest.mark.unit


@pytest.mark.parametrize("options, name", [
    ({}, "plain"), ({"eos": "clamped"}, "clamped"), ({"walls": "akinci"}, "akinci"),
    ({"eos": "clamped", "walls": "akinci", "hdx": 4.0}, "clamped+akinci"),
    ({"eos": "linear", "walls": "reflect"}, "plain"), ({"eos": "tait"}, "custom"),
])
def test_a_run_names_the_variant_its_options_select(options, name):
    assert variant_of("muller", options) == name


def test_an_unknown_variant_is_a_one_line_error_naming_the_allowed_ones():
    assert variant_options("muller", "clamped") == {"eos": "clamped"}
    with pytest.raises(ValueError, match="one of plain, clamped, akinci, clamped.akinci; "
                                         "got 'clampd' .did you mean 'clamped'"):
        variant_options("muller", "clampd")
    with pytest.raises(ValueError, match="variant of wcsph must be one of plain"):
        variant_options("wcsph", "clamped")


def test_a_gate_naming_a_variant_scores_only_that_variant():
    gate = Gate("unfinished", 0.0, "why", schemes=("muller",), variant="clamped",
                every_level=True)
    plain = Gate("front_speed_error", 0.1, "why", schemes=("muller",))
    assert [g["metric"] for g in check_gates([gate, plain], {"unfinished": 0.0},
                                             "muller", "clamped")] == ["unfinished",
                                                                        "front_speed_error"]
    assert [g["metric"] for g in check_gates([gate, plain], {}, "muller", None)] == [
        "front_speed_error"]
    assert check_gates([gate], {"unfinished": 0.0}, "wcsph", "clamped") == []
    [checked] = check_gates([gate], {"unfinished": 0.3}, "muller", "clamped")
    assert not checked["pass"] and checked["every_level"] and checked["variant"] == "clamped"


def test_unfinished_is_zero_only_for_a_run_that_ended_ok():
    assert unfinished("ok", 1.0, 1.0) == 0.0
    assert unfinished("diverged", 0.25, 1.0) == pytest.approx(0.75)
    assert unfinished("interrupted", 1.0, 1.0) > 0.0
    assert unfinished("failed", 0.0, 0.0) == 1.0


def test_variants_that_set_what_a_case_sets_itself_do_not_apply():
    assert set(variants("dam_break", "muller")) == {"plain", "clamped", "akinci",
                                                    "clamped+akinci"}
    assert set(variants("droplet_oscillation", "muller")) == {"plain", "clamped"}
    assert set(variants("dam_break", "wcsph")) == {"plain", "shifting"}
    assert set(variants("dam_break", "dfsph")) == {"plain"}
    for quick, count in ((False, 4 * 3), (True, 3 + 3)):  # quick: variants at the gate only
        jobs = [j for j in sweep_jobs(quick, ["dam_break"]) if j.scheme == "muller"]
        assert len(jobs) == count and len({j.out for j in jobs}) == len(jobs)
        assert sum(j.gated for j in jobs) == 4


def test_closest_pair_matches_brute_force(rng):
    x = rng.random((200, 2))
    d = np.linalg.norm(x[:, None] - x[None], axis=-1) + np.eye(len(x)) * 9
    assert closest_pair(x) == pytest.approx(d.min(), rel=1e-12)
    assert closest_pair(x[:1]) == math.inf


def _sim(eos: str):
    cfg = SimpleNamespace(U=2.0, rho0=1000.0, dx=0.1, eos=eos)
    x = np.array([[0.0, 0.0], [0.05, 0.0], [1.0, 1.0], [9.0, 9.0]])  # the last is a wall
    state = SimpleNamespace(m=np.array([1.0, 1.0, 2.0, 50.0]), x=x)
    scheme = SimpleNamespace(cfg=cfg, consts={"b_tait": 9.0 * 4.0 * 1000.0})
    return SimpleNamespace(scheme=scheme, state=state, nf=3)


def test_the_diagnosis_measures_the_mechanisms_of_a_divergence():
    log = [(1, 0.1, 0.1, "cfl", 2.0, 0.2), (2, 0.2, 0.1, "cfl", 12.0, 0.6)]
    d = diagnose(_sim("linear"), log)
    assert d["density_deviation_start"] == 0.2
    assert d["tension_start"] == pytest.approx(9.0 * 0.2)  # k rho0 0.2 / (rho0 U^2)
    assert d["kinetic_energy_peak"] == pytest.approx(12.0 / (0.5 * 4.0 * 4.0))
    assert d["closest_pair"] == pytest.approx(0.5)
    assert diagnose(_sim("clamped"), log)["tension_start"] == 0.0
    text = sentence({"t_reached": 0.2, "t_end": 1.0, "steps": 2, "reason": "compression",
                     "diagnosis": d})
    assert "compression" in text and "20%" in text and "0.5 dx" in text and "1.5 times" in text


def test_the_variants_table_links_each_gated_run(tmp_path, monkeypatch):
    def run(case, variant, status="ok", value=0.05):
        return {"case": case, "solver": "sph", "scheme": "muller", "variant": variant,
                "group": "sweep", "gated": True, "status": status, "out": f"runs/{variant}",
                "metrics": {"front_speed_error": value, "front_vs_reference": value,
                            "unfinished": 0.0 if status == "ok" else 0.5}}

    runs = [run("dam_break", "plain", "diverged"), run("dam_break", "clamped")]
    assert method(runs[1]) == "sph-muller+clamped" and method(runs[0]) == "sph-muller"
    monkeypatch.chdir(tmp_path)
    [table] = variants_table(runs, "reports")
    assert table["scheme"] == "muller" and table["cases"] == ["dam_break"]
    rows = {r["variant"]: r["cells"][0] for r in table["rows"]}
    assert rows["clamped"]["link"] == "../runs/clamped/result.json"
    assert rows["clamped"]["error"] == 0.05 and rows["clamped"]["status"] == "ok"
    assert math.isnan(rows["plain"]["error"]) and rows["plain"]["status"] == "diverged"
    assert rows["akinci"] == {"note": "not run"}


def test_the_readme_block_is_rewritten_between_its_markers_only(tmp_path, monkeypatch):
    from validation.report.blocks import VARIANTS
    from validation.report.markdown import write_markdown

    BEGIN, END = VARIANTS

    monkeypatch.chdir(tmp_path)
    runs = [{"case": "dam_break", "solver": "sph", "scheme": "muller", "variant": "clamped",
             "group": "sweep", "gated": True, "status": "ok", "out": "runs/c",
             "params": {"a": 1.0, "dx": 0.04},
             "metrics": {"front_vs_reference": 0.07, "unfinished": 0.0},
             "gates": [{"metric": "unfinished", "value": 0.0, "limit": 0.0, "pass": True,
                        "every_level": True, "variant": "clamped"}]}]
    data = {"runs": runs, "summary": {"code": "abc", "quick": False, "runs": 1}}
    readme = tmp_path / "README.md"
    readme.write_text(f"intro\n{BEGIN}\nstale 0.5\n{END}\noutro\n")
    write_markdown(data, tmp_path / "results.md", readme)
    text = readme.read_text()
    assert text.startswith(f"intro\n{BEGIN}\n") and text.endswith(f"{END}\noutro\n")
    assert "stale" not in text and "front_vs_reference 0.07" in text
    assert "sph-muller+clamped: `unfinished` met at 1 of 1 resolutions (25 across)" in text
    assert "## Scheme variants" in (tmp_path / "results.md").read_text()


def test_the_speed_block_comes_from_bench_json(tmp_path):
    from validation.report.blocks import SPEED
    from validation.report.markdown import write_markdown

    bench = {"quick": False, "machine": {"cpu": "cpu-x", "cores": 2},
             "targets": {"roofline_multiple": {"limit": 3.0, "bound": "<="}},
             "verdicts": {"roofline_multiple": {"value": 6.62, "met": False}},
             "roofline": {"step_multiple": {"2": 6.62}, "bandwidth_bytes_per_s": {"2": 18.5e9},
                          "flops_per_s": {"2": 10.9e9}, "step_multiple_peak": {"2": 9.5},
                          "pair_loop_flops_per_s": {"2": {"density": 4.2e9}}},
             "loop_trials": {"neighbour_skin": {
                 "options": {"neighbour_skin": 0.1}, "largest_relative_difference": 2e-12,
                 "speed": [{"threads": 1, "speedup": 1.1}, {"threads": 2, "speedup": 1.15}],
                 "is_default": True}},
             "variants": {"shifting": {"scheme": "wcsph", "options": {"shifting": True}, "speed": [
                 {"threads": 1, "cost_ratio": 1.6, "base": {"front_err": 0.15},
                  "option": {"front_err": 0.14}},
                 {"threads": 2, "cost_ratio": 1.7, "base": {"front_err": 0.15},
                  "option": {"front_err": 0.13}}]}},
             "scaling": {"exponent": 1.01, "exponent_fluid": 0.97, "rounds": 5,
                         "per_decade": [{"dim": 2, "from": 9938, "to": 99975, "exponent": 1.02}],
                         "cell_order": {"dim": 2, "particles": 999554, "speedup": 2.0,
                                        "unordered_s_per_step": 0.5,
                                        "ordered_s_per_step": 0.25,
                                        "rows_s_per_step": 0.3, "tiles_over_rows": 1.2,
                                        "tiles": {"dim": 3, "particles": 1014324,
                                                  "rows_s_per_step": 0.26,
                                                  "tiles_s_per_step": 0.2,
                                                  "speedup": 1.3}}},
             "record_blocking": {"sizes": [{"dim": 2, "particles": 9938},
                                           {"dim": 2, "particles": 999554}],
                                 "cost_ratio": {"density": 0.98, "forces": 1.04},
                                 "bound_share_of_step": 0.015}}
    (tmp_path / "bench.json").write_text(json.dumps(bench))
    readme = tmp_path / "README.md"
    readme.write_text(f"a\n{SPEED[0]}\nold\n{SPEED[1]}\nb\n")
    data = {"runs": [], "summary": {"code": "c", "quick": True}}
    write_markdown(data, tmp_path / "r.md", readme, tmp_path / "bench.json")
    text = readme.read_text()
    assert "old" not in text and text.endswith(f"{SPEED[1]}\nb\n")
    assert "| roofline_multiple | 6.62 | <= 3 | no |" in text
    assert "| 2 | 18.5 | 10.9 | density 4.2 | 6.62 | 9.5 |" in text
    assert "exponent 1.01 against all particles, 0.97 against the fluid" in text
    assert "cpu-x, 2 cores" in text
    assert "| neighbour_skin=0.1 | 1.1 | 1.15 | 2e-12 | yes |" in text
    assert "| wcsph shifting | 1.6 | 1.7 | 0.15, 0.13 |" in text
    assert "2D, 9,938 to 99,975 particles: exponent 1.02." in text
    assert "speed-up 2; tiles over rows 1.2)" in text
    assert "3D, 1,014,324 particles: 0.26 s per step in rows of cells, 0.2 s in tiles " \
        "(speed-up 1.3)." in text
    assert "bounded (2D)" in text and "at most 1.5% of the larger step" in text


def test_the_interactive_blocks_come_from_bench_json(tmp_path):
    from validation.report.blocks import INTERACTIVE, SPEED
    from validation.report.markdown import write_markdown

    budget = {"1": {"30": {"particles": 3000, "how": "below"},
                    "60": {"particles": 3000, "how": "below"}},
              "2": {"30": {"particles": 41234, "how": "measured", "steps_per_s": 31.2,
                           "next_failing": 45000},
                    "60": {"particles": 1000000, "how": "above"}}}
    bench = {"quick": False, "machine": {"cpu": "cpu-x", "cores": 2}, "verdicts": {},
             "interactive": {"rates": [30, 60], "threads": [1, 2],
                             "schemes": {"wcsph": {"2": {"budget": budget},
                                                   "3": {"budget": budget}}}}}
    (tmp_path / "bench.json").write_text(json.dumps(bench))
    readme, page = tmp_path / "README.md", tmp_path / "bench.md"
    readme.write_text(f"a\n{INTERACTIVE[0]}\nold\n{INTERACTIVE[1]}\n")
    page.write_text(f"{SPEED[0]}\n{SPEED[1]}\n")
    write_markdown({"runs": [], "summary": {"code": "c", "quick": True}}, tmp_path / "r.md",
                   [readme, page], tmp_path / "bench.json")
    text = readme.read_text()  # the most threads: counts as measured, never extrapolated
    assert "old" not in text and "at 2 threads on cpu-x" in text
    assert "| wcsph | 41,234 | > 1,000,000 | 41,234 | > 1,000,000 |" in text
    assert "| wcsph 3D | < 3,000 | 41,234 (31) | < 3,000 | > 1,000,000 |" in page.read_text()
