"""PySPH's 2D dam break, run inside ``.venv-peers`` by ``make bench``; never imported by
the project.

``--stock`` runs PySPH's own example ``pysph.examples.dam_break_2d`` as it ships (its
module constants set h and the particle mass for dx = 0.03, so only that dx is valid).
Without ``--stock`` the same scene is built through PySPH's scheme API at any dx, with
h and m from that dx. What it matches in the stock example:

* geometry: a 1 x 2 column (``get_2d_block``, shifted by dx) in a 4 x 4 tank of four
  outside layers (``get_2d_tank``), rho0 = 1000, g = 9.81;
* ``WCSPHScheme``: c0 = 10 sqrt(2 g 2), gamma = 7, alpha = 0.1, beta = 0,
  hdx = 1.3, Hughes-Graham boundary correction, Ferrari smoothing-length update;
* solver: Wendland C2 ("WendlandQuintic"), PEC integrator, adaptive dt with CFL 0.3,
  n_damp = 50, dt0 = 0.125 h / c0, output every 100 steps.

It prints one JSON line: the run time PySPH reports (``Run took``, compiling excluded),
the particle counts, the steps, and the front and back-height series measured as in the
project's dam-break case (front: the largest x of fluid within two spacings of the
floor; wall and floor faces half a spacing inside the first wall layer).
"""

import argparse
import glob
import json
import os
import sys

import numpy as np

RHO0, G, HDX = 1000.0, 9.81, 1.3
C0 = 10.0 * np.sqrt(2 * G * 2.0)


def scene_app():
    from pysph.base.kernels import WendlandQuintic
    from pysph.base.utils import get_particle_array
    from pysph.solver.application import Application
    from pysph.sph.integrator import PECIntegrator
    from pysph.sph.scheme import WCSPHScheme
    from pysph.tools.geometry import get_2d_block, get_2d_tank

    class DamBreakScene(Application):
        def add_user_options(self, group):
            group.add_argument("--dx", type=float, default=0.03, dest="dx")

        def consume_user_options(self):
            self.dx = self.options.dx
            self.h = HDX * self.dx

        def create_scheme(self):
            return WCSPHScheme(["fluid"], ["boundary"], dim=2, rho0=RHO0, c0=C0, h0=0.039,
                               hdx=HDX, gy=-G, alpha=0.1, beta=0.0, gamma=7.0,
                               hg_correction=True, update_h=True)

        def configure_scheme(self):
            self.scheme.configure(h0=self.h, hdx=HDX)
            self.scheme.configure_solver(
                kernel=WendlandQuintic(dim=2), integrator_cls=PECIntegrator, tf=2.5,
                adaptive_timestep=True, n_damp=50, fixed_h=False, dt=0.125 * self.h / C0)

        def create_particles(self):
            dx = self.dx
            xt, yt = get_2d_tank(dx=dx, length=4.0, height=4.0, base_center=[2, 0],
                                 num_layers=4)
            xf, yf = get_2d_block(dx=dx, length=1.0, height=2.0, center=[0.5, 1])
            m = dx * dx * RHO0
            fluid = get_particle_array(name="fluid", x=xf + dx, y=yf + dx, h=self.h, m=m,
                                       rho=RHO0)
            wall = get_particle_array(name="boundary", x=xt, y=yt, h=self.h, m=m, rho=RHO0)
            self.scheme.setup_properties([fluid, wall])
            return [fluid, wall]

    return DamBreakScene


def series(out_dir, dx):
    from pysph.solver.utils import load

    t, front, height = [], [], []
    for name in sorted(glob.glob(os.path.join(out_dir, "*_[0-9]*.npz"))):
        data = load(name)
        fluid = data["arrays"]["fluid"]
        x, y = fluid.get("x"), fluid.get("y")
        low, back = y < 2.5 * dx, x < 2.5 * dx
        t.append(float(data["solver_data"]["t"]))
        front.append(float(x[low].max()) if low.any() else float("nan"))
        height.append(float(y[back].max()) if back.any() else 0.0)
    order = np.argsort(t)
    return [list(np.asarray(v)[order]) for v in (t, front, height)]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dx", type=float, default=0.03)
    ap.add_argument("--tf", type=float, default=0.5)
    ap.add_argument("--out", required=True)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--stock", action="store_true")
    args = ap.parse_args()
    argv = ["--tf", str(args.tf), "-d", args.out, "-q"]
    argv += ["--openmp"] if args.threads > 1 else ["--no-openmp"]
    if args.stock:
        if abs(args.dx - 0.03) > 1e-12:
            sys.exit("the stock example is valid only at its own dx = 0.03")
        from pysph.examples.dam_break_2d import DamBreak2D

        app = DamBreak2D()
    else:
        app = scene_app()()
        argv += ["--dx", str(args.dx)]
    app.run(argv)
    info = json.load(open(app.info_filename))
    t, front, height = series(args.out, args.dx)
    arrays = {pa.name: pa.get_number_of_particles() for pa in app.particles}
    print(json.dumps({
        "run_s": info["cpu_time"], "completed": info["completed"], "steps": app.solver.count,
        "t": app.solver.t, "fluid": arrays["fluid"], "particles": sum(arrays.values()),
        "series": {"t": t, "front": front, "height": height},
        "version": __import__("pysph").__version__,
    }))


if __name__ == "__main__":
    main()
