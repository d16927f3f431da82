"""The Poiseuille channel's page: velocity profiles of every method at the probe times
against the transient series solution (Morris et al. 1997)."""

from __future__ import annotations

from cases.poiseuille.analytic import poiseuille_umax, poiseuille_velocity
from validation.report import plots as P


def plots(runs: list, folder) -> list:
    from cases.poiseuille import TIMES, Params

    p = Params()
    umax = poiseuille_umax(p.F, p.nu, p.L)
    times = [t for t in TIMES if t < p.t_end] + [p.t_end]
    names = [f"u_t{t:g}" for t in times]

    def exact(name, t, y):
        return poiseuille_velocity(y * p.L, t, p.F, p.nu, p.L) / umax

    return [P.profile_plot(runs, names, exact, "y / L", "u / u_max (t = "
                           + ", ".join(n[3:] for n in names) + " s)",
                           folder / "poiseuille_profiles.png", vlim=(-0.05, 1.3))]
