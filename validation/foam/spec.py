"""What an interFoam run of a case is: a rectangle of cells, its patches, two phases and
the run controls. Each case builds one from its own ``Params`` (``foam_spec``), so the
OpenFOAM dictionaries never hold a second copy of the case's numbers.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

ROLES = ("wall", "slip", "atmosphere", "cyclic")
SIDES = ("left", "right", "bottom", "top")


@dataclass(frozen=True)
class Phase:
    rho: float
    nu: float


AIR = Phase(rho=1.0, nu=1.48e-5)
WATER_NU = 1e-6  # kinematic viscosity of water at 20 C, m^2/s


@dataclass
class FoamSpec:
    """A 2D interFoam case on a uniform mesh of ``cells`` = (nx, ny) over [lo, hi]; a
    case with its own block mesh (a 3D tank, a block cut out) gives the cells along each
    axis and, in ``cell_count``, how many there are.

    ``patches`` maps each side of the rectangle (or each patch of a case's own 3D mesh) to
    a role: ``wall`` (no slip),
    ``atmosphere`` (open, total pressure 0) or ``cyclic`` (periodic with the opposite side).
    ``init`` says how alpha.water is set: ``uniform`` (``alpha0`` everywhere),
    ``setFields`` (the case's ``setFieldsDict`` template) or ``script`` (the case's
    ``init_alpha.py`` template, run on the cell centres).
    """

    case: str
    lo: tuple
    hi: tuple
    cells: tuple
    patches: dict
    water: Phase
    air: Phase
    sigma: float
    g: tuple
    t_end: float
    write_interval: float
    max_co: float = 0.5
    max_dt: float = 1.0
    init: str = "uniform"
    alpha0: float = 0.0
    momentum_predictor: bool = False
    templates: tuple = ()
    context: dict = field(default_factory=dict)
    foam_api: str = ""
    cell_count: int = 0  # the mesh's cells where they are not the product of ``cells``

    def __post_init__(self):
        for side, role in self.patches.items():  # a 3D mesh of a case's own names its own
            if (self.dim == 2 and side not in SIDES) or role not in ROLES:
                raise ValueError(f"patch {side}: {role}; sides {SIDES}, roles {ROLES}")

    @property
    def dim(self) -> int:
        return len(self.cells)

    @property
    def spacing(self) -> float:
        return (self.hi[0] - self.lo[0]) / self.cells[0]

    @property
    def thickness(self) -> float:
        return self.spacing

    @property
    def n_cells(self) -> int:
        return self.cell_count or int(math.prod(self.cells))

    @property
    def dt0(self) -> float:
        return min(self.max_dt, 0.1 * self.write_interval)

    @property
    def ref_point(self) -> tuple:
        """A point inside the first cell, where p_rgh is pinned in a closed box."""
        h = self.spacing
        return (self.lo[0] + 0.5 * h, self.lo[1] + 0.5 * h)

    def cyclic_partner(self, side: str) -> str:
        return {"left": "right", "right": "left", "bottom": "top", "top": "bottom"}[side]


def capillary_dt(rho_sum: float, sigma: float, h: float) -> float:
    """Brackbill, Kothe & Zemach (1992) capillary limit dt < sqrt(rho_sum h^3 / (2 pi sigma))."""
    return math.sqrt(rho_sum * h**3 / (2 * math.pi * sigma)) if sigma > 0 else math.inf
