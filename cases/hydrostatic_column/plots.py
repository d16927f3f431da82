"""The hydrostatic column's page: the pressure profile at the end of every method
against p = rho0 g (H - y)."""

from __future__ import annotations

from validation.report import plots as P


def plots(runs: list, folder) -> list:
    return [P.profile_plot(runs, ["pressure"], lambda name, t, y: 1.0 - y,
                           "p / (rho0 g H)", "y / H", folder / "hydrostatic_pressure.png",
                           transpose=True)]
