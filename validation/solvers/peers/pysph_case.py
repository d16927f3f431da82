"""A case of the suite in PySPH (Ramachandran et al. 2021), run with the python of
``.venv-peers`` by ``validation/solvers/pysph.py``; never imported by the project.

It reads ``scene.json`` and ``scene.npz`` from the working folder: the case's own fluid
and wall particles (positions, velocities, masses, densities, pressures; a wall
particle's velocity is its wall's prescribed one, which PySPH's no-slip wall equations
read from the solid's u and v), its box and
periodic axes, and the method's parameters (rho0, c0, nu, gravity, h / dx, the Tait
exponent, the artificial viscosity), and runs them with one of PySPH's own schemes:

* ``wcsph``: ``WCSPHScheme``: Tait EOS, continuity density with delta-SPH diffusion
  (Marrone et al. 2011, PySPH's form of the density diffusion this suite's ``wcsph``
  has), the Hughes-Graham wall correction, Monaghan's artificial viscosity and a
  laminar viscosity;
* ``edac``: ``EDACScheme`` (Ramachandran & Puri 2019), entropically damped artificial
  compressibility, with the free-surface form (background pressure 0);
* ``csf``: PySPH's two-phase surface-tension equations of Morris (2000) (its
  ``get_surface_tension_equations``, the form its oscillating-rod example runs):
  summation density, Tait EOS over the background pressure rho0 c0^2, the colour
  function (1 in the case's fluid, 0 in the surrounding phase) smoothed, its gradient
  and curvature, Morris's pressure and viscous forces and the CSF force, advanced by
  its predictor-corrector with the transport-velocity step. The state it sends holds
  the case's fluid, then the surrounding phase.

The scene names the kernel and h / dx: Wendland C2 (PySPH's ``WendlandQuintic``) at
this suite's h / dx, or for ``csf`` the quintic spline at h = 1.5 dx of PySPH's
example. After every step that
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


TENSION_PROPS = ["V", "color", "scolor", "cx", "cy", "cz", "cx2", "cy2", "cz2", "nx", "ny",
                 "nz", "ddelta", "uhat", "vhat", "what", "auhat", "avhat", "awhat", "ax",
                 "ay", "az", "wij", "vmag2", "N", "wij_sum", "rho0", "u0", "v0", "w0", "x0",
                 "y0", "z0", "kappa", "arho", "nu", "wg", "ug", "vg", "pi00", "pi01",
                 "pi02", "pi10", "pi11", "pi12", "pi20", "pi21", "pi22", "alpha"]


def time_step(s, name):
    """The smallest of the acoustic, gravity, viscous and capillary (Brackbill et al.
    1992) limits, each with PySPH's usual factor."""
    h = smoothing(s)
    limits = [0.25 * h / (s["c0"] * (1 + 0.1)), 0.25 * math.sqrt(h / max(s["g"], 1e-12))]
    if s["nu"] > 0:
        limits.append(0.125 * h * h / s["nu"])
    if s.get("sigma"):
        limits.append(0.25 * math.sqrt(s["rho0"] * h ** 3 / (2 * math.pi * s["sigma"])))
    return min(limits)


def kernel_of(s):
    """The scene's kernel: ``quintic`` (the quintic spline) or ``wendland`` (C2)."""
    from pysph.base.kernels import QuinticSpline, WendlandQuintic

    return QuinticSpline(dim=2) if s["kernel"] == "quintic" else WendlandQuintic(dim=2)


def smoothing(s):
    return s["hdx"] * s["dx"]


def tension_equations(s):
    from pysph.sph.surface_tension import get_surface_tension_equations

    h = smoothing(s)
    return get_surface_tension_equations(
        ["fluid"], ["solid"], "morris", s["rho0"], s["rho0"] * s["c0"] ** 2, s["c0"], 0,
        1.0, 1.0, s["nu"], s["sigma"], 2, 0.01 / h, s["gamma"], real=True)


def tension_arrays(s, arrays, h):
    """The case's fluid (colour 1) and its surrounding phase (colour 0) as one PySPH
    fluid, and the walls, with the properties its surface-tension equations use."""
    from pysph.base.utils import get_particle_array

    f = np.vstack([arrays["fluid"], arrays["outer"]])
    w = arrays["wall"]
    fluid = get_particle_array(name="fluid", x=f[:, 0], y=f[:, 1], u=f[:, 2], v=f[:, 3],
                               rho=f[:, 4], m=f[:, 6], h=h, cs=s["c0"],
                               additional_props=TENSION_PROPS,
                               constants={"max_ddelta": np.zeros(1)})
    fluid.color[: len(arrays["fluid"])] = 1.0
    fluid.alpha[:] = s["sigma"]
    fluid.nu[:] = s["nu"]
    solid = get_particle_array(name="solid", x=w[:, 0], y=w[:, 1], rho=w[:, 4], m=w[:, 6],
                               h=h, cs=s["c0"], additional_props=TENSION_PROPS)
    at_rest(s, [fluid, solid], np.concatenate([f[:, 4], w[:, 4]]))
    return [fluid, solid]


def at_rest(s, arrays, rho):
    """Masses m_i = rho_i / sum_j W_ij, with which PySPH's summation density starts at
    each particle's own density on the rings (their areas as its kernel sums them)."""
    from pysph.sph.equation import Group
    from pysph.sph.surface_tension import SummationDensitySourceMass
    from pysph.tools.sph_evaluator import SPHEvaluator

    names = [a.name for a in arrays]
    for a in arrays:
        a.m[:] = 1.0
    SPHEvaluator(arrays, [Group([SummationDensitySourceMass(dest=n, sources=names)
                                 for n in names])], dim=2,
                 kernel=kernel_of(s)).evaluate()
    start = 0
    for a in arrays:
        target = rho[start:start + a.get_number_of_particles()]
        a.m[:] = target / a.rho
        a.rho[:] = target
        start += len(target)


def app_class(s, arrays, name, pipe):
    from pysph.base.nnps import DomainManager
    from pysph.base.utils import get_particle_array
    from pysph.solver.application import Application

    h = smoothing(s)
    times = list(s["sample_times"])

    class Case(Application):
        def create_scheme(self):
            return None if name == "csf" else scheme_of(s, name)

        def configure_scheme(self):
            if name != "csf":
                self.scheme.configure_solver(kernel=kernel_of(s), tf=s["t_end"],
                                             dt=time_step(s, name),
                                             adaptive_timestep=False, pfreq=10**9)

        def create_solver(self):
            if name != "csf":
                return super().create_solver()
            from pysph.solver.solver import Solver
            from pysph.sph.integrator import PECIntegrator
            from pysph.sph.integrator_step import TransportVelocityStep

            return Solver(kernel=kernel_of(s), dim=2,
                          integrator=PECIntegrator(fluid=TransportVelocityStep()),
                          dt=time_step(s, name), tf=s["t_end"], adaptive_timestep=False,
                          pfreq=10**9)

        def create_equations(self):
            return tension_equations(s) if name == "csf" else super().create_equations()

        def create_domain(self):
            lo, hi, periodic = s["lo"], s["hi"], s["periodic"]
            if not any(periodic):
                return None
            bounds = {}
            for axis, name in enumerate("xy"):
                if periodic[axis]:
                    bounds.update({f"{name}min": lo[axis], f"{name}max": hi[axis],
                                   f"periodic_in_{name}": True})
            return DomainManager(**bounds)

        def create_particles(self):
            if name == "csf":
                return tension_arrays(s, arrays, h)
            f, w = arrays["fluid"], arrays["wall"]
            fluid = get_particle_array(name="fluid", x=f[:, 0], y=f[:, 1], u=f[:, 2],
                                       v=f[:, 3], rho=f[:, 4], p=f[:, 5], m=f[:, 6], h=h)
            solid = get_particle_array(name="solid", x=w[:, 0], y=w[:, 1], u=w[:, 2],
                                       v=w[:, 3], rho=w[:, 4], m=w[:, 6], h=h)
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
