"""Stability maps: grids of short runs of one scheme on a coarse case, over two scheme
options, each run classed as stable and accurate, stable but inaccurate, unstable or too
slow (``validation.report.analysis.classify``).

A case declares its maps in ``cases/<case>/stability.py`` as ``MAPS``, a tuple of
:class:`StabilityMap`; :func:`stability_maps` finds them. An axis may be plotted in
units of the scene, ``units = {"stiffness": ("k / (g H)", lambda p: p.g * p.H)}``: the
option is then the axis value times that factor of the case's parameters.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from validation.case import case_names, get_case, optional_part


def geom(lo: float, hi: float, n: int) -> tuple:
    """``n`` values from ``lo`` to ``hi`` in geometric progression."""
    return tuple(float(v) for v in (lo * (hi / lo) ** (i / (n - 1)) for i in range(n)))


def thinned(values: tuple) -> tuple:
    """About every other value, both ends kept: a quick suite's axis."""
    n = len(values)
    keep = sorted({round(i) for i in np.linspace(0, n - 1, min(n, max(2, math.ceil(n / 2))))})
    return tuple(values[i] for i in keep)


@dataclass(frozen=True)
class StabilityMap:
    """A grid of short runs of ``scheme`` on ``case`` at ``dx_factor`` times its dx."""

    name: str
    case: str
    scheme: str
    x: tuple  # (option, values)
    y: tuple
    dx_factor: float
    max_steps: int
    accuracy: tuple  # (metric, limit, why): "accurate" means metric <= limit
    title: str = ""
    t_end: float | None = None  # None: the case's own
    units: dict = field(default_factory=dict)  # option -> (axis label, factor of params)

    def params(self):
        from validation.params import build_params

        case = get_case(self.case)
        over = {"dx": case.Params().dx * self.dx_factor}
        if self.t_end is not None:
            over["t_end"] = self.t_end
        return build_params(case.Params, over)

    def axes(self, quick: bool = False) -> tuple:
        """(x values, y values) as plotted; a quick suite thins both."""
        return (thinned(self.x[1]), thinned(self.y[1])) if quick else (self.x[1], self.y[1])

    def label(self, option: str) -> str:
        return self.units[option][0] if option in self.units else option

    def factor(self, option: str) -> float:
        """The scheme option's value per unit of its axis."""
        return float(self.units[option][1](self.params())) if option in self.units else 1.0

    def options(self, xv: float, yv: float) -> dict:
        """The scheme options of the run at axis values (xv, yv)."""
        return {self.x[0]: xv * self.factor(self.x[0]), self.y[0]: yv * self.factor(self.y[0])}

    def support(self) -> float:
        """The scheme's kernel support radius h at the map's dx."""
        from sph.schemes import make_scheme

        p = self.params()
        opts = get_case(self.case).setup(p, self.scheme).scheme_options
        return make_scheme(self.scheme, dim=2, dx=p.dx, **opts).cutoff

    def limit_curve(self):
        """(x, y, label) of the theoretical limit over the map, in axis units; None when
        the two options have none (h / dx against k)."""
        if self.x[0] == "cfl" and self.y[0] == "c0_factor":
            y = self.y[1]
            return ([1.0, 1.0], [y[0] / 2, y[-1] * 2], "acoustic CFL: dt = h / c0")
        if self.x[0] != "dt" or self.y[0] != "stiffness":
            return None
        h = self.support()
        dts = np.geomspace(self.x[1][0] / 2, self.x[1][-1] * 2, 50)
        return (dts, (h / dts) ** 2 / self.factor("stiffness"), "dt = h / sqrt(k)")

    def jobs(self, quick: bool = False) -> list:
        from validation.job import Job

        p = self.params()
        out = []
        xs, ys = self.axes(quick)
        for xv in xs:
            for yv in ys:
                opts = self.options(xv, yv)
                tag = "-".join(f"{k}{v:.4g}" for k, v in opts.items())
                folder = Path("runs") / "stability" / self.name / tag
                out.append(Job(self.case, "sph", self.scheme, str(folder),
                               overrides={"dx": p.dx, "t_end": p.t_end}, size=p.dx,
                               scheme_overrides=opts, group=f"stability:{self.name}",
                               max_steps=self.max_steps))
        return out


def stability_maps() -> tuple:
    """Every case's maps, in case order."""
    return tuple(m for name in case_names()
                 for m in getattr(optional_part(get_case(name), "stability"), "MAPS", ()))


def stability_jobs(quick: bool = False, cases=None) -> list:
    return [j for m in stability_maps() if cases is None or m.case in cases
            for j in m.jobs(quick)]
