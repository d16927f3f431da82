"""A case of the suite in PySPH (Ramachandran et al. 2021), run with the python of
``.venv-peers`` by ``validation/solvers/pysph.py``; never imported by the project.

It reads ``scene.json`` and ``scene.npz`` from the working folder: the case's own fluid
and wall particles (positions, velocities, masses, densities, pressures), its box and
periodic axes, and the method's parameters (rho0, c0, nu, gravity, h / dx, the Tait
exponent, the artificial viscosity), and runs them with one of PySPH's own schemes:

* ``wcsph``: ``WCSPHScheme``: Tait EOS, continuity density with delta-SPH diffusion
  (Marrone et al. 2011, PySPH's form of the density diffusion this suite's ``wcsph``
  has), the Hughes-Graham wall correction, Monaghan's artificial viscosity and a
  laminar viscosity;
* ``edac``: ``EDACScheme`` (Ramachandran & Puri 2019), entropically damped artificial
  compressibility, with the free-surface form (background pressure 0).

Wendland C2 (PySPH's ``WendlandQuintic``) at the scene's h / dx. After every step that
reaches a sample time the fluid state goes down the pipe named by ``--pipe`` (a header
[t, dt, final, rows, columns] and the rows x, v, rho, p, m of the fluid particles, all
float64);
a velocity damping named by the scene is applied after each step before its end time.
``status.json`` says how the run ended.
"""

import argparse
import json
import math
import os
import time

import numpy as np


class Diverged(Exception):
    pass


def scheme_of(s, name):
    from pysph.sph.scheme import WCSPHScheme
    from pysph.sph.wc.edac import EDACScheme

    gx, gy = s["gravity"]
    h = s["hdx"] * s["dx"]
    if name == "wcsph":
        return WCSPHScheme(["fluid"], ["solid"], dim=2, rho0=s["rho0"], c0=s["c0"], h0=h,
                           hdx=s["hdx"], gamma=s["gamma"], gx=gx, gy=gy,
                           alpha=s["alpha"], beta=0.0, nu=s["nu"], hg_correction=True,
                           delta_sph=True, delta=s["delta"])
    return EDACScheme(["fluid"], ["solid"], dim=2, c0=s["c0"], nu=s["nu"], rho0=s["rho0"],
                      pb=0.0, gx=gx, gy=gy, h=h, alpha=s["alpha"], clamp_p=False)


def time_step(s, name):
    h = s["hdx"] * s["dx"]
    limits = [0.25 * h / (s["c0"] * (1 + 0.1)), 0.25 * math.sqrt(h / max(s["g"], 1e-12))]
    if s["nu"] > 0:
        limits.append(0.125 * h * h / s["nu"])
    return min(limits)


def app_class(s, arrays, name, pipe):
    from pysph.base.kernels import WendlandQuintic
    from pysph.base.nnps import DomainManager
    from pysph.base.utils import get_particle_array
    from pysph.solver.application import Application

    h = s["hdx"] * s["dx"]
    times = list(s["sample_times"])

    class Case(Application):
        def create_scheme(self):
            return scheme_of(s, name)

        def configure_scheme(self):
            self.scheme.configure_solver(kernel=WendlandQuintic(dim=2), tf=s["t_end"],
                                         dt=time_step(s, name), adaptive_timestep=False,
                                         pfreq=10**9)

        def create_domain(self):
            lo, hi = s["lo"], s["hi"]
            if not s["periodic"][0]:
                return None
            return DomainManager(xmin=lo[0], xmax=hi[0], periodic_in_x=True)

        def create_particles(self):
            f, w = arrays["fluid"], arrays["wall"]
            fluid = get_particle_array(name="fluid", x=f[:, 0], y=f[:, 1], u=f[:, 2],
                                       v=f[:, 3], rho=f[:, 4], p=f[:, 5], m=f[:, 6], h=h)
            solid = get_particle_array(name="solid", x=w[:, 0], y=w[:, 1], rho=w[:, 4],
                                       m=w[:, 6], h=h)
            self.scheme.setup_properties([fluid, solid])
            for prop in ("rho", "p"):
                if prop in fluid.properties:
                    getattr(fluid, prop)[:] = f[:, 4 if prop == "rho" else 5]
            if "rhoc" in solid.properties:
                solid.rhoc[:] = w[:, 4]
            return [fluid, solid]

        def post_step(self, solver):
            t, dt = solver.t + solver.dt, solver.dt  # called before the solver adds dt
            fluid = self.particles[0]
            damp = s.get("damping")
            if damp and t < damp[1]:
                factor = math.exp(-dt / damp[0])
                fluid.u[:] *= factor
                fluid.v[:] *= factor
            x, y = fluid.x, fluid.y
            if not (np.isfinite(x).all() and np.isfinite(y).all()):
                raise Diverged("non-finite particle positions")
            box = np.array(s["hi"]) - np.array(s["lo"])
            far = (x < s["lo"][0] - box[0]) | (x > s["hi"][0] + box[0]) | \
                  (y < s["lo"][1] - box[1]) | (y > s["hi"][1] + box[1])
            if far.any():
                raise Diverged(f"{int(far.sum())} fluid particles left the tank")
            if times and t >= times[0] * (1 - 1e-12) - 1e-12:
                while times and t >= times[0] * (1 - 1e-12) - 1e-12:
                    times.pop(0)  # every sample time this step passed: one state
                send(pipe, fluid, t, dt, False)

    return Case


def send(pipe, fluid, t, dt, final):
    state = np.column_stack([fluid.x, fluid.y, fluid.u, fluid.v, fluid.rho, fluid.p,
                             fluid.m])
    head = np.array([t, dt, 1.0 if final else 0.0, *state.shape], dtype=np.float64)
    pipe.write(head.tobytes() + np.ascontiguousarray(state, dtype=np.float64).tobytes())
    pipe.flush()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--scheme", required=True)
    ap.add_argument("--pipe", type=int, required=True)
    a = ap.parse_args()
    s = json.load(open("scene.json"))
    arrays = dict(np.load("scene.npz"))
    pipe = os.fdopen(a.pipe, "wb")
    app = app_class(s, arrays, a.scheme, pipe)(fname="case")
    start, status, reason = time.perf_counter(), "ok", ""
    try:
        app.run(["-d", "pysph_output", "-q", "--no-openmp", "--disable-output"])
    except Diverged as exc:
        status, reason = "diverged", str(exc)
    solver = app.solver
    send(pipe, app.particles[0], solver.t, solver.dt, True)
    pipe.close()
    with open("status.json", "w") as fh:
        json.dump({"status": status, "reason": reason, "t": solver.t, "steps": solver.count,
                   "wall_s": time.perf_counter() - start,
                   "version": __import__("pysph").__version__}, fh)


if __name__ == "__main__":
    main()
