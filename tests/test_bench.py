"""The benchmark's own pieces: the ceiling loops compute what the step's passes compute,
the pair count is right, and ``run_bench`` writes bench.json and its page, going on
without PySPH when PySPH cannot be installed. No time is asserted anywhere."""

import json
import subprocess

import numpy as np
import pytest
from scipy.spatial import cKDTree

from validation.bench import ceiling, scene
from validation.bench.interactive import crossing
from validation.bench.suite import Size, run_bench
from validation.report.blocks import interactive_block, interactive_summary


def _evaluated(dx=0.06):
    sim = scene.simulation(dx)
    sim.health.max_steps = 30
    sim.run(scene.T_END)
    sim.evaluate(0.0)  # rates and forces at the current state; dt = 0 keeps rho
    return sim


@pytest.mark.unit
def test_ceiling_loops_match_the_step_passes():
    sim = _evaluated()
    s, c, nf, n = sim.state, sim.cells, sim.nf, len(sim.state.x)
    h = sim.scheme.h_eff
    norm = 7.0 / (4.0 * np.pi * h * h)
    args = (c.start, c.order, c.cc, c.nc)
    drho, acc, sums = np.empty(n), np.empty_like(s.x), np.empty((n, 6))
    ceiling.continuity(s.x, s.v, s.m, *args, nf, h, norm, drho)
    vw = ceiling.viscous_velocity(s, nf)
    ceiling.forces(s.x, vw, s.m, s.rho, s.p, *args, nf, h, norm, sim.scheme.cfg.alpha,
                   sim.scheme.cfg.c0, acc)
    ceiling.wall_sums(s.x, s.v, s.rho, s.p, *args, nf, n, h, norm, sums)
    np.testing.assert_allclose(drho[:nf], s.drho[:nf], rtol=1e-9, atol=1e-9 * abs(s.drho).max())
    g = np.array(sim.scheme.cfg.gravity)
    np.testing.assert_allclose(acc[:nf] + g, s.acc[:nf], rtol=1e-9, atol=1e-9 * 9.81)
    width = int(ceiling.count_max(s.x, *args, nf, sim.scheme.cutoff**2))
    nbr, cnt = np.zeros((n, width), dtype=np.int32), np.zeros(n, dtype=np.int32)
    drho2, acc2 = np.empty(n), np.empty_like(s.x)
    ceiling.continuity_record(s.x, s.v, s.m, *args, nf, h, norm, drho2, nbr, cnt)
    ceiling.forces_listed(s.x, vw, s.m, s.rho, s.p, nbr, cnt, nf, h, norm,
                          sim.scheme.cfg.alpha, sim.scheme.cfg.c0, acc2)
    np.testing.assert_allclose(drho2[:nf], drho[:nf], rtol=1e-9,
                               atol=1e-9 * abs(drho[:nf]).max())
    np.testing.assert_allclose(acc2[:nf], acc[:nf], rtol=1e-9, atol=1e-9 * 9.81)
    seen = sums[nf:, 0] > 0
    p_wall = (sums[nf:, 1] + g[1] * sums[nf:, 3]) / np.where(seen, sums[nf:, 0], 1.0)
    np.testing.assert_allclose(p_wall[seen], s.p[nf:][seen], rtol=1e-9,
                               atol=1e-9 * abs(s.p).max())


@pytest.mark.unit
def test_3d_pair_count_matches_brute_force():
    """Fluid-all and wall-fluid pairs of a 3D set, by the tree against every pair."""
    rng = np.random.default_rng(3)
    x, nf, rc = rng.random((300, 3)), 200, 0.2
    d = np.sqrt(((x[:, None, :] - x[None, :, :]) ** 2).sum(-1))
    near = (d < rc) & ~np.eye(len(x), dtype=bool)
    fluid = int(near[:nf].sum())
    wall = int(near[nf:, :nf].sum())
    assert ceiling.tree_pair_counts(x, nf, rc) == (fluid, wall)


@pytest.mark.unit
def test_pair_count_matches_kdtree():
    sim = _evaluated()
    x, nf = sim.state.x, sim.nf
    rc = sim.scheme.cutoff
    tree = cKDTree(x)
    pairs = tree.query_pairs(rc * (1 - 1e-12), output_type="ndarray")
    fluid_all = np.sum(pairs[:, 0] < nf) + np.sum(pairs[:, 1] < nf)
    wall_fluid = np.sum((pairs[:, 0] < nf) != (pairs[:, 1] < nf))
    assert ceiling.pairs_per_step(sim) == 2 * fluid_all + wall_fluid


def _no_pysph(monkeypatch, tmp_path):
    real = subprocess.run

    def fake(cmd, *a, **k):
        if "pip" in cmd:
            raise subprocess.CalledProcessError(1, cmd)
        return real(cmd, *a, **k)

    from validation.solvers import peer

    monkeypatch.delenv(peer.PEERS_ENV, raising=False)
    monkeypatch.delenv(peer.INSTALL_ENV, raising=False)
    monkeypatch.setattr(peer, "PEERS", tmp_path / "peers")
    monkeypatch.setattr(peer.subprocess, "run", fake)
    peer._installed.cache_clear()


@pytest.mark.smoke
def test_bench_pipeline_without_pysph(monkeypatch, tmp_path, capsys):
    _no_pysph(monkeypatch, tmp_path)
    tiny = Size(pysph_dx=(0.1, 0.08), threads=(1, 2), repeats=1,
                scaling=((2, 2e3), (2, 8e3), (3, 1e3), (3, 3e3)), roofline_3d=(1e3, 0.002),
                roofline_segments=2,
                scaling_steps=2, startup_repeats=1, ceiling_t_end=0.01,
                specialisation_steps=5, scene_dx=0.1, startup_schemes=("muller",),
                fused_coarsen=3.0, cell_order=(2, 2e3), scaling_rounds=2,
                tile_size=(3, 3e3), blocking_sizes=((2, 2e3), (2, 8e3)),
                trials=("pair_evaluation",),  # each option's own test: test_loop_options
                interactive_sizes=(2e3,), interactive_schemes=("wcsph",), interactive_rounds=1)
    data = run_bench(out=tmp_path, size=tiny)
    assert "could not be installed" in capsys.readouterr().out
    on_disk = json.loads((tmp_path / "bench.json").read_text())
    assert on_disk["pysph_note"].startswith("PySPH could not be installed")
    for key in ("machine", "versions", "pysph", "ceiling", "roofline", "scaling", "startup",
                "specialisation", "loop_options"):
        assert key in on_disk, key
    roof = on_disk["roofline"]
    assert set(roof["step_multiple"]) == {"1", "2"} and all(
        m > 1 for m in roof["step_multiple"].values())  # no step beats its machine's bound
    assert set(roof["phases"]["2"]) >= {"density", "forces", "walls", "neighbours"}
    for t in ("1", "2"):  # each pair loop has the rate of its own kernel, finite and > 0
        assert set(roof["pair_loop_flops_per_s"][t]) >= {"density", "forces"}
        assert all(np.isfinite(f) and f > 0 for f in roof["pair_loop_flops_per_s"][t].values())
        assert roof["phases"][t]["forces"]["flops_per_s"] == \
            roof["pair_loop_flops_per_s"][t]["forces"]
        assert roof["step_multiple_peak"][t] > 0
    [fine] = on_disk["roofline_finer"]  # the same bound at the scene's finer spacing
    assert fine["dx"] == 0.08 and fine["fluid_particles"] > roof["fluid_particles"]
    assert set(fine["step_multiple"]) == {"1", "2"}
    worst = data["verdicts"]["roofline_multiple"]
    assert worst["value"] == max(*roof["step_multiple"].values(),
                                 *fine["step_multiple"].values())
    roof3 = on_disk["roofline_3d"]  # the extruded scene, counted with 3D vectors and pairs
    assert roof3["dim"] == 3 and 0 < roof3["fluid_particles"] < roof3["particles"]
    assert roof3["counts"]["forces"]["bytes_per_particle"] > roof["counts"]["forces"][
        "bytes_per_particle"]
    assert all(m > 1 for m in roof3["step_multiple"].values())
    assert all(roof3["phases"][t]["density"]["flops"] > 0 for t in ("1", "2"))
    assert "roofline_multiple_3d" in data["verdicts"]
    three = data["verdicts"]["scaling_exponent_3d"]  # over the 3D sizes of fluid particles
    assert three["fluid_from"] < three["fluid_to"] and np.isfinite(three["value"])
    row = on_disk["pysph"][0]
    assert row["pysph_s"] is None and row["speedup"] is None and row["ours_s"] > 0
    assert np.isfinite(row["ours_front_err"])
    assert set(on_disk["ceiling"]["phases"]) >= {"neighbours", "density", "forces", "walls"}
    assert len(on_disk["scaling"]["runs"]) == 4 and on_disk["scaling"]["exponent"] is not None
    assert on_disk["scaling"]["exponent_fluid"] is not None
    for r in on_disk["scaling"]["runs"]:  # the sizes took turns, a window each per round
        assert len(r["runs_s_per_step"]) == 2 and 0 < r["fluid_particles"] < r["particles"], r
        assert r["peak_rss_bytes"] > r["base_rss_bytes"] > 0, r
    assert [d["dim"] for d in on_disk["scaling"]["per_decade"]] == [2, 3]
    fluid = [r["fluid_particles"] for r in on_disk["scaling"]["runs"] if r["dim"] == 3]
    assert [abs(n / want - 1) < 0.3
            for n, want in zip(fluid, (1e3, 3e3), strict=True)] == [True, True]
    assert np.isfinite(on_disk["scaling"]["per_decade"][0]["exponent_fluid"])
    order = on_disk["scaling"]["cell_order"]
    assert order["unordered_s_per_step"] > 0 and order["ordered_s_per_step"] > 0, order
    assert order["rows_s_per_step"] > 0 and order["tiles_over_rows"] > 0, order
    assert order["tiles"]["dim"] == 3 and order["tiles"]["speedup"] > 0, order
    blocked = on_disk["record_blocking"]
    assert [r["particles"] < 1e4 for r in blocked["sizes"]] == [True, True]
    assert set(blocked["cost_ratio"]) == {"density", "forces"}
    assert np.isfinite(blocked["bound_share_of_step"]), blocked
    tried = on_disk["loop_trials"]
    assert set(tried) == {"pair_evaluation"}
    for name, t in tried.items():
        assert [r["threads"] for r in t["speed"]] == [1, 2], name
        assert all(r["option"]["s_per_step"] > 0 for r in t["speed"]), name
        for case, row in t["accuracy"].items():
            assert row["option"]["status"] == row["base"]["status"] == "ok", (name, case)
    # the symmetric pairs change the sums' order only
    assert tried["pair_evaluation"]["largest_relative_difference"] < 1e-6, tried
    inter = on_disk["interactive"]["schemes"]["wcsph"]
    for dim in ("2", "3"):  # one size: every count is below or above it, none made up
        row = inter[dim]["ladder"][0]
        assert 0 < row["particles"] < row["all_particles"], row
        assert set(row["s_per_step"]) == {"1", "2"} and min(row["s_per_step"].values()) > 0
        assert {e["how"] for t in inter[dim]["budget"].values() for e in t.values()} <= \
            {"below", "above"}
    assert "| wcsph 3D |" in interactive_block(on_disk)
    assert "| wcsph |" in interactive_summary(on_disk)
    assert list(on_disk["startup"]) == ["muller"] and on_disk["startup"]["muller"]["cold_s"] > 0
    spec = on_disk["specialisation"]
    assert "term:surface_tension_csf" in spec["all_terms_parts"]
    assert "term:surface_tension_csf" not in spec["scene_terms_parts"]
    assert not data["verdicts"]["pysph_speedup dx=0.1"]["met"]
    splish = on_disk["splishsplash"]
    assert splish["note"] and [r["threads"] for r in splish["rows"]] == [1, 2]
    assert all(r["ours"]["run_s"] > 0 and r["speedup"] is None for r in splish["rows"])
    assert all(r["ours"]["mean_iterations"] >= 0 for r in splish["rows"])
    assert not data["verdicts"]["splishsplash_speedup"]["met"]
    costs = on_disk["variants"]
    assert set(costs) == {"shifting"}
    assert [r["threads"] for r in costs["shifting"]["speed"]] == [1, 2]
    assert all(r["cost_ratio"] > 0 and r["option"]["s_per_step"] > 0
               for r in costs["shifting"]["speed"])
    fusion = on_disk["fused_pass"]
    assert [r["threads"] for r in fusion["speed"]] == [1, 2]
    assert all(r["fused"]["s_per_step"] > 0 and r["speedup"] > 0 for r in fusion["speed"])
    for name, row in fusion["accuracy"].items():  # the O(dt^2) prediction keeps them close
        assert row["fused"]["status"] == row["two_passes"]["status"] == "ok", name
        assert all(d < 0.05 for d in row["relative_difference"].values()), (name, row)
    html = (tmp_path / "bench.html").read_text()
    for section in ("Side by side with PySPH", "roofline", "hand-written loops", "Scaling",
                    "Start-up", "costs nothing", "One fused pass", "interFoam",
                    "Loop options tried", "Cell order", "Record blocking, bounded (2D)",
                    "The cost of the scheme's variants"):
        assert section in html
    for img in ("bench_front.png", "bench_scaling.png", "bench_phases.png",
                "bench_roofline.png"):
        assert (tmp_path / img).stat().st_size > 1000


@pytest.mark.unit
def test_speed_verdicts_take_the_worst_thread_count_and_spacing():
    from validation.bench.suite import _roofline_verdict, _splishsplash_verdict

    coarse = {"dx": 0.03, "step_multiple": {"1": 1.9, "2": 2.1}}
    fine = {"dx": 0.015, "step_multiple": {"1": 2.3, "2": 1.8}}
    v = _roofline_verdict([coarse, fine], "roofline_multiple")
    assert (v["value"], v["threads"], v["dx"], v["met"]) == (2.3, 1, 0.015, False)
    v = _roofline_verdict([coarse], "roofline_multiple_3d", most=True)
    assert (v["value"], v["threads"], v["met"]) == (2.1, 2, True)

    def row(t, speedup, ours, theirs):
        return {"threads": t, "speedup": speedup, "ours": {"front_err": ours},
                "theirs": {"front_err": theirs}}

    v = _splishsplash_verdict([row(1, 1.2, 0.14, 0.15), row(2, 0.95, 0.14, 0.15)])
    assert (v["value"], v["threads"], v["met"]) == (0.95, 2, False)
    v = _splishsplash_verdict([row(1, 1.2, 0.14, 0.15), row(2, 1.1, 0.16, 0.15)])
    assert not v["met"] and not v["front_no_worse"]
    assert _splishsplash_verdict([row(1, 1.2, 0.14, 0.15), row(2, 1.1, 0.14, 0.15)])["met"]


def test_roofline_counts_and_bounds():
    """Each phase's work is its counts times its pairs and particles, and its bound the
    larger of its memory and its compute time; the triad computes a = b + s c."""
    from validation.bench import roofline

    work = roofline.phase_work(fluid_pairs=100, wall_pairs=10, nf=20, nw=5)
    bp, bi, fp, fi, _, _ = roofline.COUNTS["forces"]
    assert work["forces"] == {"bytes": bp * 100 + bi * 20, "flops": fp * 100 + fi * 20}
    bp, bi, fp, fi, _, _ = roofline.COUNTS["walls"]
    assert work["walls"] == {"bytes": bp * 10 + bi * 5, "flops": fp * 10 + fi * 5}
    assert work["neighbours"]["bytes"] == roofline.COUNTS["neighbours"][1] * 25
    out = roofline.bounds({"a": {"bytes": 100.0, "flops": 10.0}, "b": {"bytes": 1.0,
                                                                     "flops": 100.0}},
                          {"a": 2.0}, bw=10.0, rate=10.0)
    assert out["a"]["bound_s"] == 10.0 and out["a"]["limited_by"] == "memory"
    assert out["a"]["multiple"] == 0.2
    assert out["b"]["bound_s"] == 10.0 and out["b"]["limited_by"] == "compute"
    assert out["b"]["time_s"] == 0.0
    a, b, c = np.empty(8), np.arange(8.0), np.ones(8)
    roofline.triad(a, b, c, 2.0)
    np.testing.assert_array_equal(a, b + 2.0)


@pytest.mark.unit
def test_shaped_kernel_matches_numpy():
    """The pair-loop-shaped kernel sums, per target row, what a NumPy loop over the same
    record computes: x_ij, r^2, the other gathered columns, then the multiply-add
    chains; and its flop count is the phase's, to within one multiply-add per lane."""
    from validation.bench import roofline, shaped

    sim = _evaluated()
    c, nf = sim.cells, sim.nf
    values, chain = shaped.VALUES["forces"], 3
    P = shaped.packed(sim.state, values)
    rows = shaped.rows_of(sim, "forces")
    out = np.empty(len(rows))
    shaped.make_kernel(values, chain)(P, c.nbr, c.cnt, rows, out)
    want = np.zeros(len(rows))
    for ii, i in enumerate(rows):
        j = c.nbr[i, : c.cnt[i]]
        d = P[i, :2] - P[j, :2]
        r2 = (d * d).sum(1)
        g = P[j, 2:values].sum(1)
        lanes = [r2, d[:, 0], d[:, 1], g]
        for _ in range(chain):
            lanes = [lanes[0] * 0.999 + g, lanes[1] * 0.999 + r2, lanes[2] * 0.999 + d[:, 0],
                     lanes[3] * 0.999 + d[:, 1]]
        want[ii] = sum(lane.sum() for lane in lanes)
    np.testing.assert_allclose(out, want, rtol=1e-9, atol=1e-9 * np.abs(want).max())
    assert len(rows) == nf and np.all(np.diff(rows) == 1)
    for dim in (2, 3):
        for phase, v in shaped.gathered(dim).items():
            fp = roofline.counts(dim)[phase][2]
            k = shaped.kernel_flops(v, shaped.chain_length(v, fp, dim), dim)
            assert abs(k - fp) <= 2 * shaped.LANES, (dim, phase, k, fp)
    walls = shaped.rows_of(sim, "walls")
    assert walls is None or np.all(walls >= nf)


@pytest.mark.unit
def test_interactive_count_is_the_power_law_crossing_of_the_measured_sizes():
    points = [(1000, 0.01), (10000, 0.1)]
    n, how = crossing(points, 30)  # time per step ~ N: 1/30 s at 3,333 particles
    assert how == "interpolated" and abs(n - 3333) <= 1
    assert crossing(points, 200) == (1000, "below")  # the smallest size is too slow
    assert crossing(points, 5) == (10000, "above")  # the largest that ran is fast enough


@pytest.mark.unit
def test_interactive_budget_gives_a_measured_count_that_meets_the_rate(monkeypatch):
    from validation.bench import interactive

    measured = []

    def fake(scheme, dim, n, threads, rounds):  # a machine whose step costs N^1.2
        measured.append(int(n))
        return {"particles": int(n), "s_per_step": {threads[0]: 1e-5 * (n / 1e3) ** 1.2}}

    monkeypatch.setattr(interactive, "time_size", fake)
    rows = [{"particles": n, "s_per_step": {1: 1e-5 * (n / 1e3) ** 1.2}} for n in (1e4, 1e6)]
    rows.append({"particles": 1e7, "error": "stopped"})
    e = interactive.budget_entry("wcsph", 2, rows, 1, 30)
    assert measured and e["how"] == "measured" and e["particles"] in measured
    assert e["steps_per_s"] >= 30 and e["next_failing"] > e["particles"]
    assert abs(e["particles"] / (1e3 * (1 / 30 / 1e-5) ** (1 / 1.2)) - 1) < 0.01
    assert interactive.budget_entry("wcsph", 2, rows, 1, 1e6)["how"] == "below"


@pytest.mark.smoke
def test_one_part_reruns_into_the_last_bench_json(tmp_path, monkeypatch):
    from validation.bench import page
    from validation.bench.suite import rerun_part
    from validation.params import InputError
    from validation.provenance import cpu_model

    tiny = Size(pysph_dx=(0.1,), threads=(1,), repeats=1, scaling=(), scaling_steps=1,
                startup_repeats=1, ceiling_t_end=0.01, interactive_sizes=(2e3,),
                interactive_schemes=("muller",), interactive_rounds=1)
    with pytest.raises(InputError, match="no .*bench.json to replace it in"):
        rerun_part("interactive", out=tmp_path, size=tiny)
    (tmp_path / "bench.json").write_text(json.dumps({"machine": {"cpu": "another"}}))
    with pytest.raises(InputError, match="was measured on another"):
        rerun_part("interactive", out=tmp_path, size=tiny)
    kept = {"machine": {"cpu": cpu_model()}, "scaling": {"exponent": 1.0}}
    (tmp_path / "bench.json").write_text(json.dumps(kept))
    pages = []
    monkeypatch.setattr(page, "write_page", lambda data, out: pages.append(data))
    rerun_part("interactive", out=tmp_path, size=tiny)
    data = json.loads((tmp_path / "bench.json").read_text())
    assert pages == [data]  # the page is written again from what was stored
    assert data["scaling"] == {"exponent": 1.0} and data["interactive"]["rerun_alone"]
    assert data["interactive"]["schemes"]["muller"]["2"]["ladder"][0]["particles"] > 0


@pytest.mark.unit
def test_interactive_budget_stops_at_a_scene_it_has_measured(monkeypatch):
    from validation.bench import interactive

    def fake(scheme, dim, n, threads, rounds):  # the scenes come in steps of 1e4 particles
        m = int(round(n / 1e4) * 1e4)
        return {"particles": m, "s_per_step": {threads[0]: 1e-3 * m / 1e4}}

    monkeypatch.setattr(interactive, "time_size", fake)
    rows = [{"particles": n, "s_per_step": {1: 1e-3 * n / 1e4}} for n in (1e4, 1e6)]
    e = interactive.budget_entry("wcsph", 2, rows, 1, 30)
    assert e["how"] == "measured" and e["steps_per_s"] >= 30
    assert e["particles"] == 330000 and e["next_failing"] == 1e6  # no scene lies between
