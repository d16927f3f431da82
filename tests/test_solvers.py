"""The solver protocol: every solver is one module of ``validation/solvers/``, found by
the registry; no module outside that folder compares a solver's name; the imports of
``validation/`` form no circle; and a peer code's states, sent down a pipe, reach the
case's own probes as this suite's simulation would feed them."""

import ast
import io
from pathlib import Path

import numpy as np
import pytest

from validation.case import case_names, get_case
from validation.params import InputError, build_params
from validation.probes import AtTimes, Damping, Series
from validation.solvers import registry
from validation.solvers.replay import PeerScheme, replay, sample_times

ROOT = Path(__file__).resolve().parents[1]
pytestmark = pytest.mark.unit


def _modules():
    """{module name: path} of every module of ``validation/``."""
    out = {}
    for path in (ROOT / "validation").rglob("*.py"):
        parts = path.relative_to(ROOT).with_suffix("").parts
        name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
        out[name] = path
    return out


def _imports(path: Path, known: dict) -> set:
    """The modules of ``known`` that ``path`` imports, at the top or inside a function."""
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names if a.name in known}
        elif isinstance(node, ast.ImportFrom) and node.module:
            for a in node.names:
                full = f"{node.module}.{a.name}"
                found.add(full if full in known else node.module)
    return {m for m in found if m in known}


def test_the_imports_of_validation_form_no_circle():
    known = _modules()
    graph = {name: _imports(path, known) - {name} for name, path in known.items()}
    state: dict = {}

    def visit(node, trail):
        state[node] = "open"
        for nxt in sorted(graph[node]):
            if state.get(nxt) == "open":
                pytest.fail("import circle: " + " -> ".join(trail[trail.index(nxt):] + [nxt]))
            if nxt not in state:
                visit(nxt, trail + [nxt])
        state[node] = "done"

    for name in sorted(graph):
        if name not in state:
            visit(name, [name])


def _compared_names(tree, names) -> list:
    """(line, name) of every comparison of a string constant in ``names`` (== / != / in /
    not in, against a constant or a tuple, list or set of them)."""
    def constants(node):
        if isinstance(node, ast.Constant) and isinstance(node.value, str):
            return [node.value]
        if isinstance(node, ast.Tuple | ast.List | ast.Set):
            return [c for e in node.elts for c in constants(e)]
        return []

    hits = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Compare):
            for side in [node.left, *node.comparators]:
                hits += [(node.lineno, c) for c in constants(side) if c in names]
    return hits


def test_no_solver_name_is_compared_outside_its_module():
    names = set(registry.names())
    assert {"sph", "interfoam", "gerris", "pysph", "splishsplash"} <= names
    found = []
    for folder in ("validation", "cases", "sph"):
        for path in (ROOT / folder).rglob("*.py"):
            if (ROOT / "validation" / "solvers") in path.parents:
                continue
            found += [f"{path.relative_to(ROOT)}:{line} compares {name!r}"
                      for line, name in _compared_names(ast.parse(path.read_text()), names)]
    assert not found, "\n".join(found)


def test_the_name_check_catches_a_comparison():
    tree = ast.parse('if r["solver"] == "gerris" or s in ("sph", "x"):\n    pass\n')
    assert sorted(c for _, c in _compared_names(tree, {"gerris", "sph"})) == ["gerris", "sph"]


def test_the_registry_orders_and_describes_every_solver():
    solvers = registry.all_solvers()
    assert solvers[0].own and solvers[0] is registry.own()
    assert [s.name for s in registry.grid_solvers()][:2] == ["interfoam", "gerris"]
    assert {s.name for s in registry.peers()} == {"pysph", "splishsplash"}
    assert not any(s.judged for s in registry.peers())
    for s in solvers:
        assert s.label and s.family in ("particles", "grid") and s.scheme_names()
        assert s.expected_order[1], s.name  # each says what order it should reach
    with pytest.raises(InputError, match="unknown solver 'lbm'.*allowed: sph, interfoam"):
        registry.solver("lbm")


@pytest.mark.parametrize("name", case_names())
def test_every_solver_plans_and_estimates_each_case_it_expresses(name):
    case = get_case(name)
    for s in registry.all_solvers():
        if not s.expresses(case):
            assert s.jobs(name, True) == []
            continue
        jobs = s.jobs(name, quick=True)
        assert jobs and any(j.gated for j in jobs), s.name
        job = jobs[0]
        est = s.estimate(case, build_params(case.Params, job.overrides), job)
        assert est["solver"] == s.name and est["wall_s"] > 0 and est["memory_bytes"] > 0
        assert s.check_scheme(case, None) in s.scheme_names() or s.family == "grid"


def test_the_peers_express_the_cases_they_can():
    pysph, splish = registry.solver("pysph"), registry.solver("splishsplash")
    express = {n: (pysph.expresses(get_case(n)), splish.expresses(get_case(n)))
               for n in case_names()}
    assert express["hydrostatic_column"] == (True, True)
    assert express["dam_break"] == (True, True)
    assert express["poiseuille"] == (True, False)  # SPlisHSPlasH has no periodic axis
    assert express["droplet_oscillation"] == (True, True)  # with their surface tension
    assert express["lid_driven_cavity"] == (True, False)  # SPlisHSPlasH's walls cannot move


def test_an_unknown_peer_scheme_is_one_line():
    with pytest.raises(InputError, match="unknown scheme 'isph' for --solver pysph.*"
                                         "allowed: wcsph, edac"):
        registry.solver("pysph").check_scheme(get_case("dam_break"), "isph")


def test_sample_times_cover_every_probe():
    probes = [Series("s", lambda s: 0.0, 0.25), AtTimes("a", lambda s: 0.0, [0.1, 5.0]),
              Damping(0.1, 0.5)]
    assert sample_times(probes, 1.0) == [0.0, 0.1, 0.25, 0.5, 0.75, 1.0]


def _pipe(samples) -> io.BytesIO:
    out = io.BytesIO()
    for t, state, final in samples:
        head = np.array([t, 0.01, float(final), *state.shape])
        out.write(head.tobytes() + state.astype(np.float64).tobytes())
    out.seek(0)
    return out


def test_replayed_states_feed_the_probes_as_a_simulation_would():
    series = Series("mean_x", lambda s: float(s.state.x[: s.nf, 0].mean()), 0.5)
    held = AtTimes("end", lambda s: s.state.p.copy(), [1.0])
    rows = np.array([[0.0, 0.0, 1.0, 0.0, 1000.0, 5.0, 0.1]] * 3)
    moved = rows.copy()
    moved[:, 0] += 1.0
    sim = replay(_pipe([(0.0, rows, False), (0.5, moved, False), (1.0, moved, False),
                        (1.0, moved, True)]), 2, [series, held, Damping(1, 1)],
                 PeerScheme("wcsph", 0.1))
    t, y = series.as_arrays()
    assert t.tolist() == [0.0, 0.5, 1.0] and y.tolist() == [0.0, 1.0, 1.0]
    assert held.samples[1.0][0] == 1.0 and held.samples[1.0][1].tolist() == [5.0] * 3
    assert sim.t == 1.0 and sim.nf == 3 and sim.scheme.cutoff == 0.1
    assert sim.state.v[:, 0].tolist() == [1.0] * 3 and sim.state.m.tolist() == [0.1] * 3


def test_a_pipe_cut_short_ends_the_replay_at_the_last_whole_sample():
    rows = np.ones((4, 7))
    data = _pipe([(0.0, rows, False), (0.5, rows * 2, False)]).getvalue()
    sim = replay(io.BytesIO(data[:-8]), 2, [], PeerScheme("dfsph", 0.1))
    assert sim.t == 0.0 and sim.state.rho.tolist() == [1.0] * 4
