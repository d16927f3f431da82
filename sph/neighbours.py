"""Cell linked list: particles counting-sorted by cell, cells of edge support / SPLIT.

Building is O(N + cells): cell coordinates in parallel, then a counting sort (histogram,
prefix sum, scatter). A query visits the (2 SPLIT + 1)^dim cells around a particle; on a
periodic axis the neighbour cell index wraps and the image shift is applied to the pair
vector. The query
loops themselves are generated, per pass, in :mod:`sph.loops`, the one package that owns
the neighbour loops.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numba import njit, prange

from sph.domain import Domain

# Cells per kernel support along each axis. With 2, the (2 SPLIT + 1)^dim stencil covers
# (5/2)^2 = 6.25 supports^2 in 2D instead of 9 with 1: 30% fewer candidate pairs.
SPLIT = 2


@dataclass
class CellList:
    """Grid geometry plus the sorted arrays of the last build."""

    lo: np.ndarray  # grid origin (n_dim,)
    cell: np.ndarray  # cell edge per axis (n_dim,)
    nc: np.ndarray  # cells per axis (n_dim,), int64
    periodic: np.ndarray  # (n_dim,) int64, 1 on periodic axes
    box: np.ndarray  # period per axis (0 where not periodic)
    cc: np.ndarray = None  # (n, dim) int64 cell coordinates of each particle
    start: np.ndarray = None  # (n_cells + 1,) first sorted slot of each cell (a view of buf)
    buf: np.ndarray = None  # (n_cells + 2,) int32 counting-sort storage (N < 2^31)
    order: np.ndarray = None  # (n,) particle indices sorted by cell
    lin: np.ndarray = None  # (n,) linear cell index of each particle (scratch)
    nbr: np.ndarray = None  # (n, width) int32 neighbour record of the last build
    cnt: np.ndarray = None  # (n,) int32 neighbours found per particle (may exceed width)
    near: np.ndarray = None  # (n,) uint8: 1 where a fluid particle recorded it
    wl: np.ndarray = None  # (n - n_fluid,) the walls, those marked in ``near`` first
    listed_for: float = 0.0  # the cut-off the record holds; 0 when there is none
    walls_listed_for: float = 0.0  # the same for the walls' rows of the record
    walls_near: int = 0  # how many walls lead ``wl`` for the walls' rows of the record
    near_for: float = 0.0  # the reach for which ``near`` marks the walls near fluid; 0: none
    skin: float = 0.0  # Verlet skin (a length): a build serves while no particle moved skin/2
    x_built: np.ndarray = None  # positions at the last build, kept when skin > 0
    builds: int = 0  # builds so far
    relative: bool = False  # keep float32 positions relative to the cells (xr, code)
    xr: np.ndarray = None  # (n, dim) float32 offset of each particle from its cell's corner
    code: np.ndarray = None  # (n, width) int8 cell offset of each recorded neighbour
    offs: np.ndarray = None  # (codes, dim) the cell offset o e of each code

    @classmethod
    def for_domain(cls, domain: Domain, support: float, pad: float, skin: float = 0.0,
                   relative: bool = False) -> CellList:
        """A grid of cells of edge support / SPLIT over the domain, widened by ``pad`` on
        non-periodic axes (walls, splashes); ``skin`` and ``relative`` as the fields say.

        On a periodic axis the cells tile the period exactly; the period must be at least
        three supports, so that the (2 SPLIT + 1)-cell stencil never meets a cell twice.
        """
        if support <= 0:
            raise ValueError(f"support must be positive, got {support}")
        dim = domain.dim
        lo = np.empty(dim)
        cell = np.empty(dim)
        nc = np.empty(dim, dtype=np.int64)
        box = np.zeros(dim)
        edge = support / SPLIT
        for d in range(dim):
            if domain.periodic[d]:
                length = domain.hi[d] - domain.lo[d]
                if length < 3 * support * (1 - 1e-12):
                    raise ValueError(
                        f"periodic axis {d}: length {length:g} must be at least 3 kernel "
                        f"supports ({3 * support:g})"
                    )
                n = int(np.floor(length / edge * (1 + 1e-12)))
                lo[d], cell[d], nc[d], box[d] = domain.lo[d], length / n, n, length
            else:
                lo[d] = domain.lo[d] - pad
                length = domain.hi[d] + pad - lo[d]
                nc[d] = max(1, int(np.ceil(length / edge)))
                cell[d] = edge
        per = np.array([1 if p else 0 for p in domain.periodic], dtype=np.int64)
        width = 2 * SPLIT + 1
        codes = np.arange(width**dim)
        offs = np.stack([(codes // width**d % width - SPLIT) * cell[d] for d in range(dim)], 1)
        return cls(lo=lo, cell=cell, nc=nc, periodic=per, box=box, offs=offs, skin=skin,
                   relative=relative, xr=np.zeros((1, dim), np.float32),
                   code=np.zeros((1, 1), np.int8), wl=np.zeros(0, np.int64))

    @cached_property
    def periodic_axes(self) -> tuple:
        """Which axes are periodic, as a read pass's source fixes them (set once, with
        the grid)."""
        return tuple(bool(a) for a in self.periodic)

    @property
    def n_cells(self) -> int:
        return int(np.prod(self.nc))

    def build(self, x: np.ndarray) -> CellList:
        n = len(x)
        if self.cc is None or len(self.cc) != n:
            self.cc = np.empty((n, len(self.nc)), dtype=np.int64)
            self.buf = np.empty(self.n_cells + 2, dtype=np.int32)
            self.start = self.buf[:-1]
            self.order = np.empty(n, dtype=np.int64)
            self.lin = np.empty(n, dtype=np.int64)
        build_cells(
            x, self.lo, self.cell, self.nc, self.periodic, self.cc, self.lin, self.buf, self.order
        )
        self.listed_for = self.near_for = self.walls_listed_for = 0.0
        self.builds += 1
        if self.skin > 0:
            if self.x_built is None or self.x_built.shape != x.shape:
                self.x_built = np.empty_like(x)
            self.x_built[:] = x
        self.refresh(x)
        return self

    def stale(self, x: np.ndarray) -> bool:
        """Whether positions ``x`` need a new build: always without a skin, else once a
        particle has moved more than half the skin since the last one."""
        if self.skin == 0 or self.x_built is None or self.x_built.shape != x.shape:
            return True
        return bool(moved_beyond(x, self.x_built, len(x), 0.5 * self.skin))

    def refresh(self, x: np.ndarray) -> None:
        """New positions ``x`` on the cells of the last build. Without a record, ``near``
        holds a symmetric pass's marks, made at the old positions, so they lapse. With
        ``relative``: each particle's float32 offset from the corner of its cell."""
        if self.listed_for == 0.0:
            self.near_for = 0.0
        if self.relative:
            if self.xr.shape != x.shape:
                self.xr = np.empty(x.shape, dtype=np.float32)
            relative_positions(x, self.lo, self.cell, self.cc, self.xr)

    def walls_near_first(self, nf: int, use_near: bool) -> int:
        """Fill ``wl`` with the wall particles, in index order, those marked in ``near``
        first when ``use_near`` (the marks are current); return how many come first (all
        of them without marks). A wall pass splits ``wl[:count]`` evenly among threads."""
        nw = len(self.order) - nf
        if len(self.wl) != nw:
            self.wl = np.empty(nw, dtype=np.int64)
        return int(_near_first(self.near, nf, self.wl, use_near))

    def tiled_order(self, tile: int) -> np.ndarray:
        """The particles of the last build sorted by tiles of ``tile``^dim cells (tile by
        tile, row-major; within a tile cell by cell; within a cell by index): a block of
        consecutive particles then lies in a compact patch of the domain, whose
        neighbours' data is a compact block of memory (with rows of cells it is a band
        five cells high across the whole domain)."""
        n, dim = self.cc.shape
        keys = np.empty(n, dtype=np.int64)
        _tile_keys(self.cc, self.nc, tile, keys)
        tiles = int(np.prod((self.nc + tile - 1) // tile))
        buf = np.empty(tiles * tile**dim + 2, dtype=np.int32)
        order = np.empty(n, dtype=np.int64)
        _counting_sort(keys, buf, order)
        return order

    def ensure_list(self, width: int = 0) -> None:
        """Room for ``width`` neighbours per particle in the record (kept if larger)."""
        n = len(self.order)
        if self.nbr is not None and len(self.nbr) == n and self.nbr.shape[1] < width:
            # wider, keeping what is recorded (the fluid's rows when the walls' overflow)
            old = self.nbr.shape[1]
            self.nbr = np.concatenate([self.nbr, np.zeros((n, width - old), np.int32)], 1)
            if self.relative:
                self.code = np.concatenate([self.code, np.zeros((n, width - old), np.int8)],
                                           1)
        elif self.nbr is None or len(self.nbr) != n:
            self.nbr = np.zeros((n, width), dtype=np.int32)
            if self.relative:
                self.code = np.zeros(self.nbr.shape, dtype=np.int8)
            self.cnt = np.zeros(n, dtype=np.int32)
            self.near = np.zeros(n, dtype=np.uint8)


@njit(cache=True)
def _tile_keys(cc, nc, tile, keys):
    """keys_i: the tile of particle i's cell, row-major over the tiles of ``tile``^dim
    cells, then its cell within the tile, row-major (axis 0 fastest)."""
    dim = cc.shape[1]
    for i in range(cc.shape[0]):
        t = 0
        c = 0
        stride = 1
        for d in range(dim):
            t += (cc[i, d] // tile) * stride
            stride *= (nc[d] + tile - 1) // tile
        local = 1
        for d in range(dim):
            c += (cc[i, d] % tile) * local
            local *= tile
        keys[i] = t * local + c


@njit(cache=True)
def _near_first(near, nf, wl, use_near):
    """The walls (indices nf..) marked in ``near`` into ``wl`` first, then the others,
    each in index order; the number marked (every wall counts as marked without
    ``use_near``)."""
    count = 0
    for i in range(nf, len(near)):
        count += near[i] != 0 or not use_near
    a, b = 0, count
    for i in range(nf, len(near)):
        if near[i] != 0 or not use_near:
            wl[a] = i
            a += 1
        else:
            wl[b] = i
            b += 1
    return count


@njit(cache=True, parallel=True)
def _cell_coords(x, lo, cell, nc, periodic, cc, lin):
    n, dim = x.shape
    for i in prange(n):
        key = 0
        stride = 1
        for d in range(dim):
            c = int(np.floor((x[i, d] - lo[d]) / cell[d]))
            if periodic[d]:
                c = c % nc[d]
            elif c < 0:
                c = 0
            elif c >= nc[d]:
                c = nc[d] - 1
            cc[i, d] = c
            key += c * stride
            stride *= nc[d]
        lin[i] = key


@njit(cache=True)
def _counting_sort(lin, buf, order):
    """Stable counting sort of particles by cell into ``order``. ``buf`` has n_cells + 2
    slots; on return ``buf[c]`` is the first sorted slot of cell c and ``buf[c + 1]`` its
    end, so ``buf[:-1]`` is the cells' start array. Counting into ``buf[c + 2]`` and
    scattering through ``buf[c + 1]`` needs no second array of the cells."""
    buf[:] = 0
    for i in range(lin.shape[0]):
        buf[lin[i] + 2] += 1
    for c in range(3, buf.shape[0]):
        buf[c] += buf[c - 1]
    for i in range(lin.shape[0]):
        c = lin[i] + 1
        order[buf[c]] = i
        buf[c] += 1


@njit(cache=True, parallel=True)
def relative_positions(x, lo, cell, cc, xr):
    """xr_i = x_i - (lo + c_i e) in float32: within a cell edge e of 0, so its rounding
    error is at most 2^-24 e, whatever the domain's size."""
    for i in prange(x.shape[0]):
        for d in range(x.shape[1]):
            xr[i, d] = x[i, d] - (lo[d] + cc[i, d] * cell[d])


@njit(cache=True, parallel=True)
def moved_beyond(x, x_ref, n, limit):
    """1 if any of the first ``n`` particles lies more than ``limit`` from its position
    ``x_ref`` at the last build, else 0: the Verlet-list test (a record of radius
    r_c + s holds every pair within r_c while no particle has moved s / 2)."""
    lim2 = limit * limit
    far = 0
    for i in prange(n):
        d2 = 0.0
        for d in range(x.shape[1]):
            d2 += (x[i, d] - x_ref[i, d]) ** 2
        if d2 > lim2:
            far += 1
    return 1 if far > 0 else 0


@njit(cache=True)
def build_cells(x, lo, cell, nc, periodic, cc, lin, buf, order):
    """Bin particles into cells and counting-sort them; fills ``cc``, ``order`` and the
    start array ``buf[:-1]``."""
    _cell_coords(x, lo, cell, nc, periodic, cc, lin)
    _counting_sort(lin, buf, order)
