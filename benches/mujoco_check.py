"""The paper's gaits in two engines, and their speed: mtran's Rapier model against MuJoCo
running the same robot exported as MJCF (`mtran.Robot.to_mjcf`), both driven by the same
oscillator network (`mtran.Oscillators`).

    python benches/mujoco_check.py gaits [--seconds 20] [--integrator NAME] [--hz N] [--cone NAME]
    python benches/mujoco_check.py speed [--seconds 20] [--repeats 3] [--integrator NAME] [--hz N] [--cone NAME]

`gaits` prints, per gait of Figs. 5-8 and reversed, forward, lateral (u) and turn (deg) in
both engines, and how closely MuJoCo's servos follow their targets (median and 95th
percentile of |q - q*| over the gait, and the share of steps at the torque limit); a servo
that does not follow its target makes that engine's gait meaningless. `speed` prints
simulated seconds per wall second of fig6 walking in both engines, one core each, and their
ratios: mtran's model, mtran's previous model (1/300 s), and MuJoCo running the exported model
as it is and with the integrator and steps its servos need (or the one `--integrator`,
`--hz`, `--cone` give).

MuJoCo runs the exported model as it is: its default solver and integrator (Euler), mtran's
time step (1/150 s), masses, geometry, motor gains and friction. `--integrator` (`euler`,
`implicitfast`, `implicit`, `rk4`), `--hz` and `--cone` (`pyramidal`, `elliptic`) change only
MuJoCo's side, to show what its servos need and where the engines differ (BENCHMARKS.md says
which and why).

Both engines do the same thing: the robot in its assembled pose at the origin, held for 1 s
by the robot's hold input (mtran's `settle`), then the gait for `--seconds`, the phases
carrying on. Before each physics step the motors get the oscillators' targets; MuJoCo's
actuator `i` takes `q*_i + (d / k) dq*_i/dt` (the model's `mtran_ctrl_rate_gain`). Module 1's
planar pose is read by mtran's own rule (`Simulator.pose_from_bodies`) in both. Needs the
`mtran` wheel and `mujoco` from PyPI; set OMP_NUM_THREADS=1 for one core.
"""

from __future__ import annotations

import argparse
import math
import time

import mujoco
import numpy as np

import mtran

SETTLE_SECONDS = 1.0
GAITS = [("fig5", False), ("fig5", True), ("fig6", False), ("fig6", True),
         ("fig7", False), ("fig7", True), ("fig8", False), ("fig8", True)]
CONES = {"pyramidal": mujoco.mjtCone.mjCONE_PYRAMIDAL, "elliptic": mujoco.mjtCone.mjCONE_ELLIPTIC}
INTEGRATORS = {"euler": mujoco.mjtIntegrator.mjINT_EULER, "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST,
               "implicit": mujoco.mjtIntegrator.mjINT_IMPLICIT, "rk4": mujoco.mjtIntegrator.mjINT_RK4}


def displacement(a, b):
    """Forward and lateral (u, along and across `a`'s heading) and turn (deg) from `a` to `b`."""
    h = math.radians(a[2])
    dx, dy = b[0] - a[0], b[1] - a[1]
    turn = (b[2] - a[2] + 540.0) % 360.0 - 180.0
    return dx * math.cos(h) + dy * math.sin(h), -dx * math.sin(h) + dy * math.cos(h), turn


def gait(name: str, reversed_: bool) -> mtran.Params:
    p = mtran.Params.preset(name)
    return p.reversed() if reversed_ else p


class MujocoRobot:
    """The exported model in MuJoCo, read with mtran's pose rule."""

    def __init__(self, sim: mtran.Simulator, integrator: str | None = None, hz: float | None = None,
                 cone: str | None = None):
        self.sim = sim
        self.model = mujoco.MjModel.from_xml_string(sim.to_mjcf())
        self.mtran_dt = float(self.model.opt.timestep)
        if integrator is not None:
            self.model.opt.integrator = INTEGRATORS[integrator]
        if hz is not None:
            self.model.opt.timestep = 1.0 / hz
        if cone is not None:
            self.model.opt.cone = CONES[cone]
        self.data = mujoco.MjData(self.model)
        self.dt = float(self.model.opt.timestep)
        self.rate_gain = float(self.model.numeric("mtran_ctrl_rate_gain").data[0])
        names = sim.robot.actuator_names
        self.act = np.array([self.model.actuator(n).id for n in names])
        self.qadr = np.array([self.model.jnt_qposadr[self.model.joint(n).id] for n in names])
        self.bodies = np.array([self.model.body(n).id for n in sim.robot.body_names])
        self.max_torque = float(self.model.actuator_forcerange[0, 1])

    def pose(self):
        d = self.data
        xyzw = np.concatenate([d.xpos[self.bodies], d.xquat[self.bodies][:, [1, 2, 3, 0]]], axis=1)
        return self.sim.pose_from_bodies(xyzw.astype(np.float32).tolist())

    def drive(self, osc: mtran.Oscillators, steps: int, track: bool = False):
        """`steps` physics steps following `osc`. With `track`, returns |q - q*| after each
        step (rad, against the target the next step starts from) and whether each actuator
        was at its torque limit."""
        targets = osc.run(steps, self.dt)
        ctrl = targets["q"] + self.rate_gain * targets["dq"]
        m, d = self.model, self.data
        err, sat = [], []
        for k in range(steps):
            d.ctrl[self.act] = ctrl[k]
            mujoco.mj_step(m, d)
            if track and k + 1 < steps:
                err.append(np.abs(d.qpos[self.qadr] - targets["q"][k + 1]))
                sat.append(np.abs(d.actuator_force[self.act]) >= 0.999 * self.max_torque)
        return (np.array(err), np.array(sat)) if track else None


def run_mujoco(sim, params, seconds, integrator, hz, cone=None):
    mj = MujocoRobot(sim, integrator, hz, cone)
    osc = mtran.Oscillators(sim.robot, sim.initial_state().params)
    mj.drive(osc, round(SETTLE_SECONDS / mj.dt))
    a = mj.pose()
    osc.set_params(params)
    err, sat = mj.drive(osc, round(seconds / mj.dt), track=True)
    b = mj.pose()
    resets = int(mj.data.warning[mujoco.mjtWarning.mjWARN_BADQACC].number)
    return displacement(a, b), np.degrees(err), sat, resets


def run_mtran(sim, params, seconds):
    r = sim.rollout(sim.settle(seconds=SETTLE_SECONDS), params, seconds)
    return displacement(tuple(r.pose[0]), tuple(r.pose[-1])), r.invalid


def gaits(args) -> None:
    sim = mtran.Simulator()
    mj = MujocoRobot(sim, args.integrator, args.hz, args.cone)
    integ = str(mujoco.mjtIntegrator(mj.model.opt.integrator)).split(".")[-1]
    cone = str(mujoco.mjtCone(mj.model.opt.cone)).split(".")[-1]
    # mtran's fixed accuracy reference too (SimConfig::reference: the previous model at 1/1200 s).
    fine = mtran.Simulator(config=REFERENCE)
    print(f"mujoco {mujoco.__version__}, mtran {mtran.__version__}; {args.seconds:g} s from settled; "
          f"MuJoCo: {integ}, {cone}, step 1/{1 / mj.dt:.0f} s; mtran: step 1/{1 / mj.mtran_dt:.0f} s")
    head = "| gait | mtran forward / lateral / turn |"
    head += " mtran's reference (1/1200 s) |"
    head += " MuJoCo forward / lateral / turn | MuJoCo servo error median / 95% (deg), steps at the torque limit |"
    print(head)
    print("|---" * (head.count("|") - 1) + "|")
    for name, rev in GAITS:
        p = gait(name, rev)
        row = f"| {name}{' reversed' if rev else ''} |"
        for s in [sim, fine]:
            (f, l, t), invalid = run_mtran(s, p, args.seconds)
            row += f" {f:+.2f} / {l:+.2f} / {t:+.1f}{f' ({invalid})' if invalid else ''} |"
        (mf, ml, mt), err, sat, resets = run_mujoco(sim, p, args.seconds, args.integrator, args.hz, args.cone)
        unstable = f" (unstable: {resets} resets)" if resets else ""
        row += (f" {mf:+.2f} / {ml:+.2f} / {mt:+.1f}{unstable} | {np.median(err):.2f} / {np.percentile(err, 95):.1f}, "
                f"{100 * sat.mean():.0f}% |")
        print(row, flush=True)


# mtran's fixed accuracy reference (`SimConfig::reference()`), and the previous model (the
# same at 1/300 s, BENCHMARKS.md) for the speed-up in the same run.
REFERENCE = mtran.reference_config()
PREVIOUS_MODEL = {**REFERENCE, "dt": 1 / 300}


def rapier_speed(config, params, seconds: float, repeats: int) -> float:
    """Simulated seconds per wall second of `params` in mtran, walking from settled (best of
    `repeats`)."""
    sim = mtran.Simulator(config=config)
    walking = sim.rollout(sim.settle(seconds=SETTLE_SECONDS), params, 2.0).end
    best = math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        sim.rollout(walking, params, seconds)
        best = min(best, time.perf_counter() - t0)
    return seconds / best


def mujoco_speed(sim, params, seconds: float, repeats: int, integrator=None, hz=None, cone=None):
    """Simulated seconds per wall second of `params` in MuJoCo (the controls computed ahead,
    so only `mj_step` and setting `ctrl` are timed; best of `repeats`)."""
    mj = MujocoRobot(sim, integrator, hz, cone)
    osc = mtran.Oscillators(sim.robot, sim.initial_state().params)
    mj.drive(osc, round(SETTLE_SECONDS / mj.dt))
    osc.set_params(params)
    mj.drive(osc, round(2.0 / mj.dt))
    steps = round(seconds / mj.dt)
    targets = osc.run(steps, mj.dt)
    ctrl = targets["q"] + mj.rate_gain * targets["dq"]
    m, d = mj.model, mj.data
    start = mujoco.MjData(m)
    mujoco.mj_copyData(start, m, d)
    best, resets = math.inf, 0
    for _ in range(repeats):
        mujoco.mj_copyData(d, m, start)
        d.warning[mujoco.mjtWarning.mjWARN_BADQACC].number = 0
        t0 = time.perf_counter()
        for k in range(steps):
            d.ctrl[mj.act] = ctrl[k]
            mujoco.mj_step(m, d)
        best = min(best, time.perf_counter() - t0)
        resets += int(d.warning[mujoco.mjtWarning.mjWARN_BADQACC].number)
    integ = str(mujoco.mjtIntegrator(m.opt.integrator)).split(".")[-1].removeprefix("mjINT_").lower()
    note = f"; unstable: MuJoCo reset the state {resets} times in {repeats} runs" if resets else ""
    return seconds / best, f"{integ}, step 1/{1 / mj.dt:.0f} s{note}"


def speed(args) -> None:
    p = gait("fig6", False)
    sim = mtran.Simulator()
    dt = 1.0 / mujoco.MjModel.from_xml_string(sim.to_mjcf()).opt.timestep
    print(f"fig6 walking, {args.seconds:g} simulated s per run, best of {args.repeats}, one core each "
          f"(mujoco {mujoco.__version__}, mtran {mtran.__version__})")
    rapier = rapier_speed(None, p, args.seconds, args.repeats)
    before = rapier_speed(PREVIOUS_MODEL, p, args.seconds, args.repeats)
    print(f"| engine, settings | simulated s per wall s | ratio to mtran |")
    print(f"|---|---|---|")
    print(f"| mtran (Rapier), the model: step 1/{dt:.0f} s | {rapier:.1f} | 1.0 |")
    print(f"| mtran (Rapier), the previous model: step 1/300 s, 1 stabilisation sweep | {before:.1f} | {before / rapier:.2f} |")
    configs = [(args.integrator, args.hz, args.cone)]
    if args.integrator is None and args.hz is None and args.cone is None:
        configs += [("implicitfast", None, None), ("implicitfast", 600.0, None), ("implicitfast", 1200.0, None)]
    for integrator, hz, cone in configs:
        mjs, label = mujoco_speed(sim, p, args.seconds, args.repeats, integrator, hz, cone)
        default = " (the exported model as it is)" if (integrator, hz, cone) == (None, None, None) else ""
        print(f"| MuJoCo, {label}{', ' + cone + ' cone' if cone else ''}{default} | {mjs:.1f} | {mjs / rapier:.2f} |",
              flush=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("what", choices=["gaits", "speed"])
    ap.add_argument("--seconds", type=float, default=20.0)
    ap.add_argument("--repeats", type=int, default=3, help="speed: runs per setting (the best counts)")
    ap.add_argument("--integrator", choices=sorted(INTEGRATORS), default=None,
                    help="MuJoCo's integrator (default: the model's, MuJoCo's default Euler)")
    ap.add_argument("--hz", type=float, default=None, help="MuJoCo's steps per second (default: mtran's)")
    ap.add_argument("--cone", choices=sorted(CONES), default=None,
                    help="MuJoCo's friction cone (default: the model's, MuJoCo's default pyramidal)")
    args = ap.parse_args()
    {"gaits": gaits, "speed": speed}[args.what](args)


if __name__ == "__main__":
    main()
