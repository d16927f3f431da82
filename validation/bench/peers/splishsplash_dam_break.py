"""The bench scene in SPlisHSPlasH's DFSPH (run by ``splishsplash_side.py`` with the
python of ``.venv-peers``, never imported by the project).

The column 1 x 2 in a 4 x 4 tank (UnitBox.obj scaled to it, the inside kept), particle
radius dx / 2, gravity 9.81, rho0 = 1000, no viscosity, no vorticity, Akinci et al.
(2012) boundary particles, DFSPH with a mean density error of 0.01% and a divergence
error of 0.1%, at most 100 iterations each, CFL factor 1 (dt = 0.4 dx / v_max) with
steps of at most 5 ms, to the end time. At every probe interval the fluid front (the
largest x within 2 dx of the floor, plus dx / 2) and the height at the back wall are
sampled, as the project's probes do. The clock starts at the end of the first step and
excludes the sampling; the figures are written to ``result.json`` from the last step's
callback, since the process may not end cleanly after the run.
"""

import argparse
import json
import os
import sys
import time

import numpy as np
import pysplishsplash as sph


def scene(dx: float, t_end: float, tolerance: float) -> dict:
    r = 0.5 * dx
    box = os.path.join(os.path.dirname(sys.executable), "data", "models", "UnitBox.obj")
    return {
        "Configuration": {
            "pause": False, "sim2D": True, "particleRadius": r, "simulationMethod": 4,
            "gravitation": [0, -9.81, 0], "cflMethod": 1, "cflFactor": 1.0,
            "cflMaxTimeStepSize": 0.005, "boundaryHandlingMethod": 0, "stopAt": t_end,
            "DFSPH": {"minIterations": 2, "maxIterations": 100, "maxError": 100 * tolerance,
                      "maxIterationsV": 100, "maxErrorV": 0.1,
                      "enableDivergenceSolver": True}},
        "Materials": [{"id": "Fluid", "density0": 1000, "viscosityMethod": 0,
                       "vorticityMethod": 0}],
        "RigidBodies": [{"geometryFile": box, "translation": [2.0, 2.0, 0],
                         "rotationAxis": [1, 0, 0], "rotationAngle": 0, "scale": [4, 4, 1],
                         "isDynamic": False, "isWall": True, "mapInvert": True,
                         "mapThickness": 0.0, "mapResolution": [30, 30, 20]}],
        "FluidBlocks": [{"denseMode": 0, "start": [0.0, 0.0, -1], "end": [1.0, 2.0, 1],
                         "translation": [r, r, 0.0], "scale": [1, 1, 1]}],
    }


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dx", type=float, required=True)
    ap.add_argument("--tf", type=float, required=True)
    ap.add_argument("--every", type=float, required=True)
    ap.add_argument("--tolerance", type=float, default=1e-4)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    path = os.path.join(a.out, "scene.json")
    with open(path, "w") as fh:
        json.dump(scene(a.dx, a.tf, a.tolerance), fh)
    base = sph.Exec.SimulatorBase()
    base.init(useGui=False, outputDir=a.out, sceneFile=path)
    base.setValueFloat(base.STOP_AT, a.tf)
    state = {"start": None, "spent": 0.0, "next": 0.0, "iterations": [], "iterations_v": []}
    series = {"t": [], "front": [], "height": []}

    def sample(sim, t):
        fm = sim.getFluidModel(0)
        x = np.array([fm.getPosition(i)[:2] for i in range(fm.numActiveParticles())])
        low, back = x[:, 1] < 2 * a.dx, x[:, 0] < 2 * a.dx
        series["t"].append(t)
        series["front"].append(float(x[low, 0].max() + 0.5 * a.dx) if low.any() else None)
        series["height"].append(float(x[back, 1].max() + 0.5 * a.dx) if back.any() else 0.0)
        return fm.numActiveParticles()

    def step():
        now = time.perf_counter()
        sim, t = sph.Simulation.getCurrent(), sph.TimeManager.getCurrent().getTime()
        ts = sim.getTimeStep()
        state["iterations"].append(ts.getValueInt(ts.SOLVER_ITERATIONS))
        state["iterations_v"].append(ts.getValueInt(ts.SOLVER_ITERATIONS_V))
        if t >= state["next"]:
            state["fluid"] = sample(sim, t)
            state["next"] += a.every
        if state["start"] is None:
            state["start"] = time.perf_counter()
        else:
            state["spent"] += time.perf_counter() - now
        if t >= a.tf * (1 - 1e-9):
            steps = len(state["iterations"])
            run_s = (time.perf_counter() - state["start"] - state["spent"]) * steps / (steps - 1)
            with open(os.path.join(a.out, "result.json"), "w") as fh:
                json.dump({"run_s": run_s, "steps": steps, "fluid": state["fluid"],
                           "mean_iterations": float(np.mean(state["iterations"])),
                           "mean_iterations_v": float(np.mean(state["iterations_v"])),
                           "series": series}, fh)

    base.setTimeStepCB(step)
    base.run()


if __name__ == "__main__":
    main()
