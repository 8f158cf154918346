"""The robot in MuJoCo: the exported MJCF loads as it is, puts every body where mtran does,
its actuators follow mtran's motor law, and the oscillators drive it as they drive mtran."""

import math

import mujoco
import numpy as np
import pytest

import mtran

FIG12_BAR = mtran.Obstacle(center=(9.0, 0.0, 2.24), size=(2.0, 16.0, 1.0))


def load(xml: str) -> tuple[mujoco.MjModel, mujoco.MjData]:
    m = mujoco.MjModel.from_xml_string(xml)
    return m, mujoco.MjData(m)


def set_state(sim: mtran.Simulator, m: mujoco.MjModel, d: mujoco.MjData, state: mtran.State) -> None:
    """mtran's state into MuJoCo's qpos: the free root, then each hinge by name."""
    rp = state.root_pose
    d.qpos[:7] = [rp[0], rp[1], rp[2], rp[6], rp[3], rp[4], rp[5]]
    for name, q in zip(sim.robot.actuator_names, sim.joint_coords(state)):
        d.joint(name).qpos[0] = q


def test_the_model_loads_with_every_body_joint_actuator_and_obstacle(sim: mtran.Simulator) -> None:
    robot = sim.robot
    m, _ = load(robot.to_mjcf(obstacles=[FIG12_BAR, {"center": [0, 5, 1], "size": [1, 1, 2], "yaw_deg": 30}]))
    assert m.nbody == 1 + len(robot.body_names)
    assert m.njnt == 1 + robot.actuator_count  # the free root and one hinge per actuator
    assert m.nu == robot.actuator_count
    assert [m.actuator(i).name for i in range(m.nu)] == robot.actuator_names
    assert math.isclose(m.body_mass.sum(), 18 * 0.18 + 9 * 0.04, rel_tol=1e-6)
    assert m.opt.timestep == pytest.approx(1 / 150)  # SimConfig's default step
    bar = m.geom("obstacle1")
    assert np.allclose(bar.size, [0.06, 0.48, 0.03]) and np.allclose(bar.pos, [0.54, 0.0, 0.1344])
    # Settings from the caller's config reach the file.
    m2, _ = load(robot.to_mjcf(config={"dt": 0.002, "motor": {"stiffness": 50.0}}))
    assert m2.opt.timestep == pytest.approx(0.002)
    assert m2.actuator_gainprm[0, 0] == pytest.approx(50.0)


def test_every_body_is_where_mtran_puts_it(sim: mtran.Simulator, settled: mtran.State) -> None:
    m, d = load(sim.to_mjcf())
    state = sim.rollout(settled, mtran.Params.preset("fig7"), 1.3).end
    assert max(abs(q) for q in sim.joint_coords(state)) > math.radians(5)
    set_state(sim, m, d, state)
    mujoco.mj_kinematics(m, d)
    poses = sim.body_poses(state)
    for i, name in enumerate(sim.robot.body_names):
        b = d.body(name)
        assert np.linalg.norm(b.xpos - poses[i][:3]) < 1e-6, name
        wxyz = np.array([poses[i][6], *poses[i][3:6]])
        assert abs(np.dot(b.xquat, wxyz)) > 1 - 1e-6, name
    xyzw = np.concatenate([d.xpos[1:], d.xquat[1:][:, [1, 2, 3, 0]]], axis=1)
    order = [m.body(n).id - 1 for n in sim.robot.body_names]
    assert sim.pose_from_bodies(xyzw[order].tolist()) == pytest.approx(sim.pose(state), abs=1e-5)


def test_the_actuators_follow_mtrans_motor_law(sim: mtran.Simulator) -> None:
    m, d = load(sim.to_mjcf())
    motor = mtran.default_config()["motor"]
    k, damping, stall = motor["stiffness"], motor["damping"], motor["max_torque"]
    rate_gain = m.numeric("mtran_ctrl_rate_gain").data[0]
    assert rate_gain == pytest.approx(damping / k)
    rng = np.random.default_rng(3)
    names = sim.robot.actuator_names
    qadr = [m.jnt_qposadr[m.joint(n).id] for n in names]
    vadr = [m.jnt_dofadr[m.joint(n).id] for n in names]
    for _ in range(5):
        q, qd = rng.uniform(-0.3, 0.3, len(names)), rng.uniform(-2, 2, len(names))
        target, rate = rng.uniform(-0.3, 0.3, len(names)), rng.uniform(-2, 2, len(names))
        d.qpos[qadr], d.qvel[vadr] = q, qd
        d.ctrl[:] = target + rate_gain * rate
        mujoco.mj_forward(m, d)
        expected = np.clip(k * (target - q) + damping * (rate - qd), -stall, stall)
        assert np.allclose(d.actuator_force, expected, atol=1e-9)


def test_the_hold_input_targets_the_assembled_pose_and_a_gait_moves_the_joints(sim: mtran.Simulator) -> None:
    robot = sim.robot
    hold = mtran.Oscillators(robot, sim.initial_state().params)
    q, dq = hold.joint_targets()
    assert np.allclose(q, 0, atol=1e-12) and np.allclose(dq, 0, atol=1e-12)
    osc = mtran.Oscillators(robot, mtran.Params.preset("fig5"))
    rows = osc.run(1200, 1 / 300)
    assert rows["q"].shape == (1200, robot.actuator_count) and rows["t"][1] == pytest.approx(1 / 300)
    # Once the network has synchronised, over a period (2 s at omega 180 deg/s) every leg
    # joint swings by 2 alpha (fig5: 10 deg) and Module 1's two joints hold still.
    swing = np.ptp(rows["q"][600:], axis=0)
    assert np.allclose(swing[:16], math.radians(20), rtol=0.01) and np.allclose(swing[16:], 0, atol=1e-9)
    # `run` is the step-by-step loop: the same rows, and the phases end where the steps do.
    again = mtran.Oscillators(robot, mtran.Params.preset("fig5"))
    for k in range(3):
        assert again.joint_targets()[0] == pytest.approx(rows["q"][k].tolist(), abs=1e-12)
        again.step(1 / 300)
    assert len(osc.phases) == robot.actuator_count and osc.time == pytest.approx(4.0)


def test_bad_input_is_a_typed_error(sim: mtran.Simulator) -> None:
    robot = sim.robot
    with pytest.raises(mtran.ParamError, match="phases"):
        mtran.Oscillators(robot, mtran.Params.preset("fig5"), phases=[0.0])
    with pytest.raises(mtran.ParamError, match="dt"):
        mtran.Oscillators(robot, mtran.Params.preset("fig5")).run(10, float("nan"))
    with pytest.raises(mtran.ParamError, match="gain"):
        mtran.Oscillators(robot, mtran.Params.preset("fig5"), gain=-1.0)
    with pytest.raises(mtran.SimError, match="body poses"):
        sim.pose_from_bodies([[0.0] * 7])
    poses = sim.body_poses(sim.initial_state()).tolist()
    poses[3][1] = float("nan")
    with pytest.raises(mtran.SimError, match="body pose 3 .* not finite"):
        sim.pose_from_bodies(poses)
    poses[3] = [0.0] * 7
    with pytest.raises(mtran.SimError, match="body pose 3 .* quaternion is zero"):
        sim.pose_from_bodies(poses)
    with pytest.raises(mtran.ParamError, match=r"phases\[2\] is NaN"):
        mtran.Oscillators(robot, mtran.Params.preset("fig5"), phases=[0.0, 0.0, float("nan")] + [0.0] * 15)
    with pytest.raises(mtran.ParamError, match="steps must be at most"):
        mtran.Oscillators(robot, mtran.Params.preset("fig5")).run(10**9, 0.01)
    with pytest.raises(mtran.SimError, match="obstacle"):
        robot.to_mjcf(obstacles=[mtran.Obstacle(center=(1, 0, 0), size=(-1, 1, 1))])
    with pytest.raises(mtran.SimError, match="dt"):
        robot.to_mjcf(config={"dt": 0.0})


@pytest.mark.parametrize("name", ["fig5", "fig6"])
def test_the_straight_gaits_go_the_same_way_in_mujoco(sim: mtran.Simulator, name: str) -> None:
    """The cross-check in small (the full table is `benches/mujoco_check.py`): 8 s of each
    straight gait and its reverse in MuJoCo, with the integrator its servos need at mtran's
    accuracy reference step (BENCHMARKS.md), goes forward and back."""
    m, d = load(sim.to_mjcf())
    m.opt.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    m.opt.timestep = 1 / 1200
    rate_gain = m.numeric("mtran_ctrl_rate_gain").data[0]
    act = [m.actuator(n).id for n in sim.robot.actuator_names]
    bodies = [m.body(n).id for n in sim.robot.body_names]

    def pose() -> tuple[float, float, float]:
        xyzw = np.concatenate([d.xpos[bodies], d.xquat[bodies][:, [1, 2, 3, 0]]], axis=1)
        return sim.pose_from_bodies(xyzw.tolist())

    def drive(osc: mtran.Oscillators, seconds: float) -> None:
        rows = osc.run(round(seconds / m.opt.timestep), m.opt.timestep)
        for c in rows["q"] + rate_gain * rows["dq"]:
            d.ctrl[act] = c
            mujoco.mj_step(m, d)

    moved = []
    for params in [mtran.Params.preset(name), mtran.Params.preset(name).reversed()]:
        mujoco.mj_resetData(m, d)
        osc = mtran.Oscillators(sim.robot, sim.initial_state().params)
        drive(osc, 1.0)
        start = pose()
        osc.set_params(params)
        drive(osc, 8.0)
        moved.append(pose()[0] - start[0])
    assert moved[0] > 0.25 and moved[1] < -0.25, moved
