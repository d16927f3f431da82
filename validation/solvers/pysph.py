"""PySPH (Ramachandran et al. 2021, ``pip install pysph``) as a second opinion on this
suite's weakly-compressible SPH: its ``WCSPHScheme`` (Tait EOS, continuity density
with delta-SPH diffusion, artificial and laminar viscosity, dummy wall particles with
the Hughes-Graham correction) is the peer of ``wcsph``; its ``EDACScheme``
(Ramachandran & Puri 2019) is another weakly-compressible method, scored by the same
gates. Each runs the case's own
particles, walls and parameters as set up for ``wcsph`` (``peers/pysph_case.py``).

It expresses the 2D cases whose probes it can feed. A case with surface tension runs
with ``csf`` instead: PySPH's equations of Morris (2000) (``get_surface_tension_equations``:
summation density, Tait EOS over a background pressure, the colour gradient and its
divergence as curvature, CSF force), which are written for two phases; the case sets
its fluid in a surrounding fluid of the same density (``surrounded`` in its module:
PySPH's equations take one reference density) and is scored against its reference for
that outer density. ``csf`` is this suite's ``wcsph`` with CSF surface tension in
method, but not in its free surface, so its gates say nothing of ``wcsph``'s there.
"""

from __future__ import annotations

import math

from sph.particles import FLUID, OUTER, WALL
from validation.solvers.peer import PeerSolver
from validation.solvers.replay import replayable


class PySPH(PeerSolver):
    name, label = "pysph", "PySPH"
    packages = ("numpy", "cython", "mako", "pysph")
    module = "pysph.solver.application"
    script = "pysph_case.py"
    colour = "tab:cyan"
    describes = "PySPH's own WCSPH and EDAC schemes on the case's particles"
    schemes_of = {"wcsph": ("wcsph", True), "edac": ("wcsph", False),
                  "csf": ("wcsph", True)}
    TENSION = ("csf",)  # its schemes with surface tension
    # (kernel, h / dx, support / h) of those: PySPH's oscillating-rod example's quintic
    # spline, whose wider support its colour-gradient curvature needs
    TENSION_KERNEL = ("quintic", 1.5, 3.0)

    def expresses(self, case) -> bool:
        setup = case.setup(case.Params(), "wcsph")
        return setup.domain.dim == 2 and replayable(setup.probes) and \
            (not self.tension(case) or hasattr(case, "surrounded"))

    def schemes(self, case) -> dict:
        tension = self.tension(case)
        return {s: {} for s in self.schemes_of if (s in self.TENSION) == tension}

    def estimate(self, case, params, job) -> dict:
        """As a peer's, with the particles of the surrounded set-up for a scheme with
        surface tension, each ``TENSION_RATE`` times as dear as a plain peer's."""
        est = super().estimate(case, params, job)
        if job.scheme not in self.TENSION:
            return est
        from validation.preflight import START_S

        n = case.surrounded(params, self.counterpart(job.scheme), 1.0).particles.n
        scale = n / est["particles"] * TENSION_RATE
        return dict(est, particles=n, wall_s=START_S + (est["wall_s"] - START_S) * scale,
                    source=f"{est['source']}, times {scale:.3g} for its surrounded set-up")

    def differs(self, case, scheme: str) -> str:
        if scheme not in self.TENSION:
            return ""
        return ("it runs the fluid in a surrounding fluid of its density (PySPH's "
                "surface-tension equations are two-phase)")

    def scene(self, case, params, scheme: str) -> tuple:
        own = self.counterpart(scheme)
        walls = {"walls": "adami"}  # PySPH's walls are dummy particles
        setup = case.setup(params, own, walls)
        if scheme in self.TENSION:  # the same density outside
            setup = case.surrounded(params, own, setup.scheme_options["rho0"], walls)
        cfg, columns = self.prepared(setup, own, params.dx)
        kind = setup.particles.kind
        kernel, hdx, support = self.TENSION_KERNEL if scheme in self.TENSION else \
            ("wendland", cfg.hdx, 2.0)
        settings = {"dx": params.dx, "kernel": kernel, "hdx": hdx, "rho0": cfg.rho0,
                    "nu": cfg.nu,
                    "c0": cfg.c0_factor * cfg.U, "gamma": cfg.gamma,
                    # the same method: artificial viscosity only where this suite's has it
                    "alpha": cfg.alpha if cfg.viscosity == "artificial" else 0.0,
                    "delta": cfg.delta, "sigma": cfg.sigma,
                    "gravity": list(cfg.gravity), "g": math.hypot(*cfg.gravity),
                    "t_end": params.t_end, "lo": list(setup.domain.lo),
                    "hi": list(setup.domain.hi), "periodic": list(setup.domain.periodic),
                    "cutoff": support * hdx * params.dx}
        return settings, {"fluid": columns[kind == FLUID], "wall": columns[kind == WALL],
                          "outer": columns[kind == OUTER]}, setup


# a surface-tension step per particle against a plain peer step per particle: measured,
# the drop at R / 20 (10,751 particles, 3,010 steps) took 316 s, 4.0 times what the
# plain peer rate gives for as many particles over this suite's steps
TENSION_RATE = 4.0


SOLVER = PySPH()
