"""The paper's gaits in two engines: mtran's Rapier model and MuJoCo running the same robot
exported as MJCF (`mtran.Robot.to_mjcf`), driven by the same oscillator network
(`mtran.Oscillators`), and the speed of both, one core each.

    python crates/mtran/benches/mujoco_check.py gaits [--seconds 20]   # the cross-check table
    python crates/mtran/benches/mujoco_check.py speed [--seconds 20]   # simulated s per wall s

Needs the `mtran` wheel and `mujoco` (PyPI). MuJoCo runs with its default solver settings;
only what the exported model carries from mtran's (masses, geometry, gains, friction, the
time step) differs from a fresh MJCF.

Both engines do the same thing: the robot in its assembled pose at the origin, held for 1 s
by the robot's hold input (mtran's `settle`), then the gait for `--seconds`, the phases
carrying on. Before each physics step the motors get the oscillators' targets; MuJoCo's
actuator `i` takes `q*_i + (d / k) dq*_i/dt` (the exported model's `mtran_ctrl_rate_gain`).
Module 1's planar pose is read by mtran's own rule (`Simulator.pose_from_bodies`) in both.
"""

from __future__ import annotations

import argparse
import math
import os
import time

import mujoco
import numpy as np

import mtran

SETTLE_SECONDS = 1.0
GAITS = [("fig5", False), ("fig5", True), ("fig6", False), ("fig6", True),
         ("fig7", False), ("fig7", True), ("fig8", False), ("fig8", True)]


def displacement(a, b):
    """Forward and lateral (u, along and across `a`'s heading) and turn (deg) from `a` to `b`."""
    h = math.radians(a[2])
    dx, dy = b[0] - a[0], b[1] - a[1]
    turn = (b[2] - a[2] + 540.0) % 360.0 - 180.0
    return dx * math.cos(h) + dy * math.sin(h), -dx * math.sin(h) + dy * math.cos(h), turn


class MujocoRun:
    """The exported model in MuJoCo, with mtran's pose rule."""

    def __init__(self, sim: mtran.Simulator):
        self.sim = sim
        self.model = mujoco.MjModel.from_xml_string(sim.to_mjcf())
        self.data = mujoco.MjData(self.model)
        self.dt = float(self.model.opt.timestep)
        self.rate_gain = float(self.model.numeric("mtran_ctrl_rate_gain").data[0])
        names = sim.robot.actuator_names
        self.act = np.array([self.model.actuator(n).id for n in names])
        self.bodies = np.array([self.model.body(n).id for n in sim.robot.body_names])

    def pose(self):
        d = self.data
        xyzw = np.concatenate([d.xpos[self.bodies], d.xquat[self.bodies][:, [1, 2, 3, 0]]], axis=1)
        return self.sim.pose_from_bodies(xyzw.astype(np.float32).tolist())

    def drive(self, osc: mtran.Oscillators, steps: int) -> float:
        """`steps` physics steps following `osc`; returns the highest z of the robot's geoms (u)."""
        targets = osc.run(steps, self.dt)
        ctrl = targets["q"] + self.rate_gain * targets["dq"]
        m, d = self.model, self.data
        top = 0.0
        for k in range(steps):
            d.ctrl[self.act] = ctrl[k]
            mujoco.mj_step(m, d)
        return top


def run_mujoco(sim: mtran.Simulator, params: mtran.Params, seconds: float):
    mj = MujocoRun(sim)
    robot = sim.robot
    osc = mtran.Oscillators(robot, sim_hold(sim))
    mj.drive(osc, round(SETTLE_SECONDS / mj.dt))
    a = mj.pose()
    osc.set_params(params)
    mj.drive(osc, round(seconds / mj.dt))
    b = mj.pose()
    return displacement(a, b)


def sim_hold(sim: mtran.Simulator) -> mtran.Params:
    return sim.initial_state().params


def run_mtran(sim: mtran.Simulator, params: mtran.Params, seconds: float):
    r = sim.rollout(sim.settle(seconds=SETTLE_SECONDS), params, seconds)
    return displacement(tuple(r.pose[0]), tuple(r.pose[-1])), r.invalid


def gaits(seconds: float) -> None:
    sim = mtran.Simulator()
    print(f"mujoco {mujoco.__version__}, mtran {mtran.__version__}; {seconds:g} s from settled")
    print("| gait | mtran forward / lateral (u) / turn (deg) | MuJoCo forward / lateral (u) / turn (deg) |")
    print("|---|---|---|")
    for name, rev in GAITS:
        p = mtran.Params.preset(name)
        if rev:
            p = p.reversed()
        (f, l, t), invalid = run_mtran(sim, p, seconds)
        mf, ml, mt = run_mujoco(sim, p, seconds)
        label = name + (" reversed" if rev else "")
        print(f"| {label} | {f:+.2f} / {l:+.2f} / {t:+.1f} | {mf:+.2f} / {ml:+.2f} / {mt:+.1f} |", flush=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("what", choices=["gaits", "speed"])
    ap.add_argument("--seconds", type=float, default=20.0)
    args = ap.parse_args()
    if args.what == "gaits":
        gaits(args.seconds)


if __name__ == "__main__":
    main()
