"""The generated cell-list loops find exactly the pairs a k-d tree finds."""

import numpy as np
import pytest
from scipy.spatial import cKDTree

from sph.domain import Domain
from sph.loops import CompiledPass
from sph.neighbours import CellList
from sph.particles import Particles, lattice
from sph.state import make_state
from sph.terms.neighbour_stats import neighbour_pass

pytestmark = pytest.mark.unit


def _tree_stats(x, radius, domain):
    box = None
    if any(domain.periodic):
        box = np.where(domain.periodic, domain.length, 1e9)
        x = x - np.array(domain.lo)
        x = np.where(domain.periodic, np.mod(x, box), x + 1e8)
    tree = cKDTree(x, boxsize=box)
    n = len(x)
    count, s1, s2 = np.zeros(n), np.zeros(n), np.zeros(n)
    for i, js in enumerate(tree.query_ball_point(x, radius * (1 - 1e-12))):
        js = np.array([j for j in js if j != i], dtype=float)
        count[i], s1[i], s2[i] = len(js), js.sum(), (js**2).sum()
    return count, s1, s2


def _loop_stats(x, radius, domain):
    p = Particles(x=x, v=0.0, mass=1.0, rho=1.0)
    state = make_state(p, {"drho"})
    cells = CellList.for_domain(domain, radius, pad=radius).build(state.x)
    CompiledPass(neighbour_pass(), domain.dim, {"cutoff": radius})(state, cells, p.n)
    return state.p, state.rho, state.drho


SETS = []
for dim in (2, 3):
    for periodic in (False, True):
        for layout in ("random", "lattice"):
            SETS.append((dim, periodic, layout))


@pytest.mark.parametrize("dim,periodic,layout", SETS)
def test_cell_list_matches_kdtree(dim, periodic, layout, rng):
    lo, hi = np.zeros(dim), np.array([1.0, 0.8, 0.6][:dim])
    radius = 0.13
    if layout == "random":
        x = lo + rng.random((600 if dim == 2 else 1500, dim)) * (hi - lo)
    else:
        x = lattice(lo, hi, 0.05) + 1e-9 * rng.standard_normal((1, dim))
    per = (periodic,) + (False,) * (dim - 2) + (periodic,) if periodic else ()
    domain = Domain(lo=tuple(lo), hi=tuple(hi), periodic=per)
    got = _loop_stats(x, radius, domain)
    want = _tree_stats(x, radius, domain)
    for g, w in zip(got, want, strict=True):
        np.testing.assert_array_equal(g, w)
    assert want[0].mean() > 5


def test_periodic_axis_needs_three_cells():
    with pytest.raises(ValueError, match="at least 3 kernel supports"):
        CellList.for_domain(Domain(lo=(0, 0), hi=(1, 0.2), periodic=(False, True)), 0.1, 0.1)


def test_particles_outside_the_grid_are_clamped_not_lost(rng):
    domain = Domain(lo=(0, 0), hi=(1, 1))
    x = rng.random((300, 2)) * 3 - 1  # many points far outside the padded grid
    got = _loop_stats(x, 0.1, domain)
    want = _tree_stats(x, 0.1, domain)
    np.testing.assert_array_equal(got[0], want[0])


def _tile_key(cc, nc, tile):
    """The order of tiles of ``tile`` cells a side, row-major over the tiles and over the
    cells within each; plain rows of cells with ``tile = 0``."""
    if tile == 0:
        return np.ravel_multi_index(tuple(cc.T[::-1]), tuple(nc[::-1]))
    tiles = np.ravel_multi_index(tuple((cc // tile).T[::-1]), tuple(-(-nc // tile))[::-1])
    local = np.ravel_multi_index(tuple((cc % tile).T[::-1]), (tile,) * cc.shape[1])
    return tiles * tile ** cc.shape[1] + local


@pytest.mark.parametrize("tile", [0, 16, 3])
def test_reorder_keeps_each_particle_whole_and_changes_no_force(tile):
    """Cell-order permutation, by rows of cells or by tiles: every per-particle array
    moves with its particle (``ids`` says where each came from), fluid stays first and in
    the order of the tiles, and the forces evaluated after it are the forces before it,
    permuted, to round-off."""
    from cases import dam_break
    from validation.runner import build_simulation

    p = dam_break.Params(dx=dam_break.Params().dx * 2)
    sim, _ = build_simulation(dam_break, "wcsph", p)
    sim.reorder_tile = tile
    sim.state.v[:] = np.random.default_rng(3).standard_normal(sim.state.v.shape)
    sim.evaluate()
    before = {k: getattr(sim.state, k).copy() for k in sim.state._fields}
    sim.reorder()
    perm = sim.ids
    assert sorted(perm) == list(range(len(perm))) and np.any(perm != np.arange(len(perm)))
    for k, old in before.items():
        if len(old) == len(perm):
            np.testing.assert_array_equal(getattr(sim.state, k), old[perm], err_msg=k)
    assert np.all(sim.state.kind[: sim.nf] == 0) and np.all(sim.state.kind[sim.nf:] == 1)
    c = sim.cells.build(sim.state.x)
    key = _tile_key(c.cc, c.nc, tile)
    assert np.all(np.diff(key[: sim.nf]) >= 0) and np.all(np.diff(key[sim.nf:]) >= 0)
    sim.evaluate()
    scale = np.abs(before["acc"]).max()
    np.testing.assert_allclose(sim.state.acc, before["acc"][perm], rtol=0, atol=1e-10 * scale)


@pytest.mark.parametrize("case_name,scheme", [("dam_break", "wcsph"), ("dam_break", "muller"),
                                              ("poiseuille", "wcsph"),
                                              ("droplet_oscillation", "wcsph"),
                                              ("droplet_oscillation", "muller")])
def test_recorded_neighbours_and_fast_math_match_plain_scans(case_name, scheme):
    """One evaluation with the defaults (the fluid passes read the neighbours the first
    one recorded, fast-math loops) against every pass scanning the cells in IEEE
    arithmetic: the same fields to round-off. Covers walls, a periodic axis, passes that
    include the particle itself and the curvature finisher."""
    from validation.case import get_case
    from validation.runner import build_simulation

    case = get_case(case_name)
    p = case.Params(dx=case.Params().dx * 2)
    out = []
    for opts in ({"neighbour_record": False, "fastmath": False}, {}):
        sim, _ = build_simulation(case, scheme, p, scheme_overrides=opts)
        sim.state.v[: sim.nf] = np.random.default_rng(7).standard_normal((sim.nf, 2)) * 0.1
        sim.evaluate(1e-5)
        out.append({k: getattr(sim.state, k).copy() for k in sim.state._fields})
    for k, plain in out[0].items():
        if plain.size and plain.dtype.kind == "f":
            scale = max(np.abs(plain).max(), 1e-300)
            np.testing.assert_allclose(out[1][k], plain, rtol=0, atol=1e-9 * scale, err_msg=k)
