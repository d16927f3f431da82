"""Smoothing kernels, each registered by name.

A kernel is one file of this package, discovered: a :class:`Kernel` record of three
``@njit`` scalar functions of ``(r, h, norm)``:

* ``w``   — the value W(r),
* ``f``   — the gradient factor F(r) = W'(r) / r, so that grad_i W_ij = F(r_ij) x_ij,
* ``lap`` — the Laplacian W'' + (d - 1) W' / r in d dimensions (``None`` where unused),

and ``norm(dim, h)``, the dimension-dependent normalisation constant passed as ``norm``.
``support`` is the support radius in units of h.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from sph.registry import Registry

KERNELS = Registry("kernel", __name__)


@dataclass(frozen=True)
class Kernel:
    name: str
    module: str
    support: float
    norm2d: Callable[[float], float]
    norm3d: Callable[[float], float]
    has_lap: bool = False

    def norm(self, dim: int, h: float) -> float:
        """Normalisation constant for smoothing length ``h`` in ``dim`` dimensions."""
        if dim == 2:
            return self.norm2d(h)
        if dim == 3:
            return self.norm3d(h)
        raise ValueError(f"dim must be 2 or 3, got {dim}")

    @property
    def impl(self):
        import importlib

        return importlib.import_module(self.module)


def get_kernel(name: str) -> Kernel:
    return KERNELS.get(name)


def lattice_sum(name: str, h: float, dx: float, dim: int) -> float:
    """dx^d sum_k W(|k dx|) over the square lattice of spacing dx: the summed density of a
    particle inside the lattice over rho dx^d (not exactly 1 for a finite support)."""
    import math

    import numpy as np

    k = get_kernel(name)
    n = int(math.ceil(k.support * h / dx))
    axis = np.arange(-n, n + 1) * dx
    grid = np.stack(np.meshgrid(*([axis] * dim), indexing="ij"), -1).reshape(-1, dim)
    norm = k.norm(dim, h)
    return float(dx**dim * sum(k.impl.w(float(q), h, norm, dim)
                               for q in np.sqrt((grid**2).sum(1))))

