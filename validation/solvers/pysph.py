"""PySPH (Ramachandran et al. 2021, ``pip install pysph``) as a second opinion on this
suite's weakly-compressible SPH: its ``WCSPHScheme`` (Tait EOS, continuity density
with delta-SPH diffusion, artificial and laminar viscosity, dummy wall particles with
the Hughes-Graham correction) is the peer of ``wcsph``; its ``EDACScheme``
(Ramachandran & Puri 2019) is another weakly-compressible method, scored by the same
gates. Each runs the case's own
particles, walls and parameters as set up for ``wcsph`` (``peers/pysph_case.py``).

It expresses the 2D cases whose probes it can feed and whose physics its schemes hold:
no surface tension (the drop needs one; PySPH has surface-tension equations but no
scheme that combines them with a free surface).
"""

from __future__ import annotations

import math

import numpy as np

from validation.geometry import chosen_options
from validation.solvers.peer import PeerSolver
from validation.solvers.replay import replayable


class PySPH(PeerSolver):
    name, label = "pysph", "PySPH"
    packages = ("numpy", "cython", "mako", "pysph")
    module = "pysph.solver.application"
    script = "pysph_case.py"
    colour = "tab:cyan"
    describes = "PySPH's own WCSPH and EDAC schemes on the case's particles"
    schemes_of = {"wcsph": ("wcsph", True), "edac": ("wcsph", False)}

    def expresses(self, case) -> bool:
        setup = case.setup(case.Params(), "wcsph")
        opts = setup.scheme_options
        return setup.domain.dim == 2 and replayable(setup.probes) and \
            not opts.get("sigma", 0.0)

    def scene(self, case, params, scheme: str) -> tuple:
        from sph.eos import start_at_pressure
        from sph.schemes import make_scheme

        own = self.counterpart(scheme)
        with chosen_options({"walls": "adami"}):
            setup = case.setup(params, own)
        built = make_scheme(own, dim=setup.domain.dim, dx=params.dx, **setup.scheme_options)
        if setup.start_at_pressure:
            start_at_pressure(setup.particles, built.consts)
        cfg = built.cfg
        parts = setup.particles
        columns = np.column_stack([parts.x, parts.v, parts.rho, parts.p, parts.mass])
        fluid = parts.kind == 0
        g = math.hypot(*cfg.gravity)
        settings = {"dx": params.dx, "hdx": cfg.hdx, "rho0": cfg.rho0, "nu": cfg.nu,
                    "c0": cfg.c0_factor * cfg.U, "gamma": cfg.gamma, "alpha": cfg.alpha,
                    "delta": cfg.delta,
                    "gravity": list(cfg.gravity), "g": g,
                    "t_end": params.t_end, "lo": list(setup.domain.lo),
                    "hi": list(setup.domain.hi), "periodic": list(setup.domain.periodic),
                    "cutoff": 2.0 * cfg.hdx * params.dx}
        return settings, {"fluid": columns[fluid], "wall": columns[~fluid]}, setup


SOLVER = PySPH()
