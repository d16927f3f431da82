"""The loop options of a scheme against its default loops, on real set-ups (walls, a
periodic axis, dfsph's solver passes): symmetric pairs and a Verlet skin give the same
fields to round-off, float32 positions relative to the cells to float32's rounding; a
skin's record serves until a particle has moved half the skin, and no longer."""

import numpy as np
import pytest

from validation.case import get_case
from validation.runner import build_simulation

pytestmark = pytest.mark.unit

SKIN = 0.2
# (options, tolerance relative to a field's largest value, whether walls are compared):
# float32 may move a pair at the cut-off across it, where the kernel is 0, so a wall
# particle's extrapolated values (a ratio of kernel sums) are compared through the fluid
# sums they enter, not directly
FORMS = {"symmetric": ({"pair_evaluation": "symmetric"}, 1e-9, True),
         "float32": ({"position_precision": "float32"}, 1e-5, False),
         "skin": ({"neighbour_skin": SKIN}, 1e-9, True)}
SETUPS = [("dam_break", "wcsph", "symmetric"), ("poiseuille", "wcsph", "symmetric"),
          ("dam_break", "dfsph", "symmetric"), ("dam_break", "wcsph", "float32"),
          ("poiseuille", "wcsph", "float32"), ("dam_break", "wcsph", "skin"),
          ("poiseuille", "wcsph", "skin")]


def _evaluated(case, scheme, opts, moves):
    """The fields after one evaluation at random velocities, and after each of ``moves``
    (displacements of the fluid), with dfsph's solver passes run at each; the number of
    cell-list builds."""
    p = case.Params(dx=case.Params().dx * 2)
    sim, _ = build_simulation(case, scheme, p, scheme_overrides=opts)
    rng = np.random.default_rng(11)
    sim.state.v[: sim.nf] = rng.standard_normal((sim.nf, sim.domain.dim)) * 0.1
    out = []
    for move in [None, *moves]:
        if move is not None:
            x, dom = sim.state.x[: sim.nf], sim.domain
            x += move
            for d in range(dom.dim):
                if dom.periodic[d]:  # wrapped as the drift wraps them
                    x[:, d] = dom.lo[d] + np.mod(x[:, d] - dom.lo[d], dom.hi[d] - dom.lo[d])
        sim.evaluate(1e-5)
        for name, _ in sim.scheme.solver_passes:
            sim.solve(name)
        out.append({k: getattr(sim.state, k).copy() for k in sim.state._fields})
    return out, sim


def _same(got, want, rtol, rows):
    for k, ref in want.items():
        if ref.size and ref.dtype.kind == "f":
            ref = ref[rows] if len(ref) == len(want["x"]) else ref
            out = got[k][rows] if len(got[k]) == len(want["x"]) else got[k]
            scale = max(np.abs(ref).max(), 1e-300)
            np.testing.assert_allclose(out, ref, rtol=0, atol=rtol * scale, err_msg=k)


@pytest.mark.parametrize("case_name,scheme,form", SETUPS)
def test_loop_option_matches_the_default_loops(case_name, scheme, form):
    case = get_case(case_name)
    opts, rtol, walls = FORMS[form]
    probe, _ = build_simulation(case, scheme, case.Params(dx=case.Params().dx * 2))
    nf, dim = probe.nf, probe.domain.dim
    small = np.random.default_rng(5).uniform(-1, 1, (nf, dim)) * 0.2 * SKIN * probe.scheme.cutoff
    want, _ = _evaluated(case, scheme, {}, [small])
    got, sim = _evaluated(case, scheme, opts, [small])
    for g, w in zip(got, want, strict=True):
        _same(g, w, rtol, slice(None) if walls else slice(0, nf))
    if form == "skin":
        assert sim.builds == 1, "a move under half the skin must reuse the record"


def test_a_move_beyond_half_the_skin_rebuilds_the_record():
    case = get_case("dam_break")
    opts, rtol, _ = FORMS["skin"]
    probe, _ = build_simulation(case, "wcsph", case.Params(dx=case.Params().dx * 2))
    far = np.zeros((probe.nf, 2))
    far[probe.nf // 2, 0] = 0.6 * SKIN * probe.scheme.cutoff
    want, _ = _evaluated(case, "wcsph", {}, [far])
    got, sim = _evaluated(case, "wcsph", opts, [far])
    _same(got[-1], want[-1], rtol, slice(None))
    assert sim.builds == 2


def test_a_pass_that_sums_far_pairs_as_zeros_needs_kernels_within_the_cut_off():
    """With a skin, compact terms add the record's pairs beyond the cut-off as zeros; a
    kernel reaching past the cut-off would add real values there, so the pass refuses."""
    from sph.loops import CompiledPass, Pass
    from sph.schemes import make_scheme
    from sph.terms import TERMS

    term = TERMS.get("continuity")(make_scheme("wcsph", dim=2, dx=0.05).cfg)
    p = Pass(name="far", terms=(term,), skin=0.1)
    assert not p.distance_test
    consts = {"cutoff": 0.1, "h:wendland_c2": 0.05, "norm:wendland_c2": 1.0}
    CompiledPass(p, 2, consts)  # support 2 h = the cut-off: accepted
    with pytest.raises(ValueError, match="kernel wendland_c2 reaches 0.12, beyond the cut-off"):
        CompiledPass(p, 2, {**consts, "h:wendland_c2": 0.06})


def test_walls_read_their_record_after_a_move_as_a_scan_finds_them():
    """A wall pass records its fluid neighbours at a build and reads them until the next;
    after a move under half the skin, the walls' pressures, densities and extrapolated
    velocities equal those of a scan of the cells at the new positions."""
    case = get_case("dam_break")
    probe, _ = build_simulation(case, "wcsph", case.Params(dx=case.Params().dx * 2))
    nf = probe.nf
    reach = probe.scheme.cfg.neighbour_skin * probe.scheme.cutoff
    small = np.random.default_rng(3).uniform(-1, 1, (nf, 2)) * 0.2 * reach
    want, _ = _evaluated(case, "wcsph", {"neighbour_record": False}, [small])
    got, sim = _evaluated(case, "wcsph", {}, [small])
    assert sim.builds == 1 and sim.cells.walls_listed_for > 0, "the walls must read a record"
    _same(got[-1], want[-1], 1e-9, slice(nf, None))
    assert np.abs(want[-1]["p"][nf:]).max() > 0, "some wall must have fluid near it"


def test_walls_near_fluid_come_first_in_index_order():
    from sph.domain import Domain
    from sph.neighbours import CellList

    cells = CellList.for_domain(Domain(lo=[0, 0], hi=[1, 1]), 0.1, 0.1)
    cells.build(np.random.default_rng(0).random((12, 2)))
    cells.ensure_list()
    cells.near[[5, 9, 10]] = 1
    assert cells.walls_near_first(4, True) == 3
    assert cells.wl.tolist() == [5, 9, 10, 4, 6, 7, 8, 11]
    assert cells.walls_near_first(4, False) == 8
    assert cells.wl.tolist() == list(range(4, 12))


@pytest.mark.parametrize("evaluation", ["one_sided", "symmetric"])
def test_a_wall_fluid_reaches_between_builds_sums_it(evaluation):
    """A fluid particle beyond a wall particle's cut-off at a build moves within it before
    the next build (by less than half the skin, here a whole cut-off so that the lattice
    has such a pair): the wall's sums include it, with either pair evaluation, as a scan
    of the cells finds them."""
    case = get_case("dam_break")
    opts = {"pair_evaluation": evaluation, "neighbour_skin": 1.0}
    probe, _ = build_simulation(case, "wcsph", case.Params(dx=case.Params().dx * 2),
                                scheme_overrides=opts)
    x, nf, rc = probe.state.x, probe.nf, probe.scheme.cutoff
    half_skin = 0.5 * rc
    d = np.linalg.norm(x[:nf, None, :] - x[None, nf:, :], axis=2)
    f, w = np.argwhere((d > rc) & (d < rc + 0.8 * half_skin))[0]
    move = np.zeros((nf, 2))
    move[f] = (x[nf + w] - x[f]) / d[f, w] * 0.9 * half_skin  # towards the wall particle
    want, _ = _evaluated(case, "wcsph", {**opts, "neighbour_record": False}, [move])
    got, sim = _evaluated(case, "wcsph", opts, [move])
    assert sim.builds == 1
    _same(got[-1], want[-1], 1e-9, slice(nf, None))
