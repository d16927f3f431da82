"""The compiled state: one namedtuple of arrays that every pass and update reads.

Its fields are the core ones below and those the pair terms declare in their ``FIELDS``
(``sph.terms``), in sorted order so that the type, and so each compiled pass, is the same
in every process. An optional field a scheme does not use is allocated with zero rows,
so that an unused term costs neither time nor memory. All float fields are float64;
``kind`` is int64.
"""

from __future__ import annotations

from collections import namedtuple

import numpy as np

from sph.terms import FIELDS

CORE = (
    "x",  # (n, dim) positions
    "v",  # (n, dim) velocities
    "vt",  # (n, dim) wall velocity seen by viscous terms (extrapolated on dummy walls)
    "m",  # (n,) masses
    "rho",  # (n,) densities
    "p",  # (n,) pressures
    "kind",  # (n,) 0 fluid, 1 wall
    "acc",  # (n, dim) accelerations
)
SHAPES = ("scalar", "vector", "tensor")
_bad = {k: v for k, v in FIELDS.items() if v not in SHAPES or k in CORE}
if _bad:
    raise ValueError(f"term FIELDS must be new names with a shape in {SHAPES}; got {_bad}")
OPTIONAL = {name: FIELDS[name] for name in sorted(FIELDS)}
State = namedtuple("State", CORE + tuple(OPTIONAL))

VECTOR_FIELDS = ("x", "v", "vt", "acc") + tuple(k for k, v in OPTIONAL.items()
                                                if v == "vector")
SCALAR_FIELDS = ("m", "rho", "p") + tuple(k for k, v in OPTIONAL.items() if v == "scalar")


def _shape(kind: str, n: int, dim: int) -> tuple:
    return {"scalar": (n,), "vector": (n, dim), "tensor": (n, dim, dim)}[kind]


def make_state(particles, fields_used: set[str]) -> State:
    """A State holding copies of ``particles``' arrays; optional fields not in
    ``fields_used`` get zero rows."""
    n, dim = particles.n, particles.dim
    arrays = {
        "x": particles.x.copy(),
        "v": particles.v.copy(),
        "vt": particles.v.copy(),
        "m": particles.mass.copy(),
        "rho": particles.rho.copy(),
        "p": particles.p.copy(),
        "kind": particles.kind.copy(),
        "acc": np.zeros((n, dim)),
    }
    for name, kind in OPTIONAL.items():
        shape = _shape(kind, n if name in fields_used else 0, dim)
        arrays[name] = np.zeros(shape)
    return State(**arrays)
