"""Simulation from Python (mtran-sim): rollouts, arrays, pickled states, validity, Ctrl-C."""

import os
import pickle
import signal
import threading
import time

import numpy as np
import pytest

import mtran

# The legged stance's fastest forward input of Table I (BENCHMARKS.md: +2.6 u in 4 s).
FORWARD = 2105


def test_rollout_arrays(sim: mtran.Simulator, settled: mtran.State) -> None:
    r = sim.rollout(settled, mtran.Params.preset("fig6"), 2.0)
    n = r.t.shape[0]
    assert n == 41  # 20 Hz and the start
    assert r.pose.shape == (n, 3) and r.joints.shape == (n, 18)
    assert r.t.dtype == np.float64 and r.pose.dtype == np.float64
    assert r.t[0] == 0.0 and abs(r.t[-1] - 2.0) < 1e-9
    assert r.valid and r.invalid is None
    assert r.end.time == pytest.approx(2.0)
    assert tuple(r.pose[-1]) == r.final_pose
    # A state stores joint coordinates (f32); rebuilding the bodies from them lands within
    # micrometres of where the integrator left them.
    assert sim.pose(r.end) == pytest.approx(r.final_pose, abs=1e-4)


def test_a_pickled_state_continues_bit_identically(sim: mtran.Simulator, settled: mtran.State) -> None:
    p = mtran.InputSet.table1()[FORWARD]
    mid = sim.rollout(settled, p, 1.0).end
    again = pickle.loads(pickle.dumps(mid))
    assert again == mid
    a = sim.rollout(mid, p, 1.0)
    b = sim.rollout(again, p, 1.0)
    assert np.array_equal(a.pose, b.pose) and np.array_equal(a.joints, b.joints)
    assert mtran.State(mid.to_json()) == mid


def test_the_forward_input_walks(sim: mtran.Simulator, settled: mtran.State) -> None:
    r = sim.run(mtran.InputSet.table1()[FORWARD], 4.0, state=settled)
    x, y, _ = r.final_pose
    assert r.valid
    assert x > 1.5, f"moved only {x:.2f} u"
    # run() without a state settles first: the same motion.
    r2 = sim.run(mtran.InputSet.table1()[FORWARD], 4.0)
    assert np.array_equal(r.pose, r2.pose)


def test_obstacles_and_bounds_make_a_rollout_invalid() -> None:
    p = mtran.InputSet.table1()[FORWARD]
    wall = mtran.Simulator(obstacles=[mtran.Obstacle((5.5, 0, 1.5), (1, 10, 3))])
    r = wall.rollout(wall.settle(), p, 4.0)
    assert r.invalid == "collision" and not r.valid and r.obstacle == 0
    assert r.t[-1] < 4.0  # it stops at the contact
    # The obstacle touched is named by its index: the wall behind a box far to the side.
    two = mtran.Simulator(obstacles=[mtran.Obstacle((0, 30, 1.5), (1, 1, 3)), mtran.Obstacle((5.5, 0, 1.5), (1, 10, 3))])
    r = two.rollout(two.settle(), p, 4.0)
    assert r.invalid == "collision" and r.obstacle == 1
    assert wall.rollout(wall.settle(), p, 0.5).obstacle is None
    as_dict = mtran.Simulator(obstacles=[{"center": [5.5, 0, 1.5], "size": [1, 10, 3]}])
    assert as_dict.rollout(as_dict.settle(), p, 4.0).invalid == "collision"
    fenced = mtran.Simulator(bounds=((-3, -3), (0.5, 3)))
    assert fenced.rollout(fenced.settle(), p, 4.0).invalid == "out_of_bounds"


def test_bad_simulation_input_is_a_sim_error(sim: mtran.Simulator, settled: mtran.State) -> None:
    with pytest.raises(mtran.SimError, match="duration"):
        sim.rollout(settled, mtran.Params.preset("fig5"), 0.0)
    with pytest.raises(mtran.SimError, match="obstacle 0"):
        mtran.Simulator(obstacles=[mtran.Obstacle((5, 0, 1), (1, -1, 1))])
    with pytest.raises(mtran.SimError, match="dt"):
        mtran.Simulator(config={"dt": -1.0})
    with pytest.raises(mtran.SimError, match="unknown field"):
        mtran.Simulator(config={"time_step": 0.01})
    with pytest.raises(mtran.SimError, match="not a state"):
        mtran.State("{}")


def _interrupt_after(seconds: float) -> None:
    def fire() -> None:
        time.sleep(seconds)
        os.kill(os.getpid(), signal.SIGINT)

    threading.Thread(target=fire, daemon=True).start()


@pytest.mark.usefixtures("default_sigint")
def test_ctrl_c_stops_a_long_run(sim: mtran.Simulator, settled: mtran.State) -> None:
    t0 = time.monotonic()
    _interrupt_after(0.5)
    with pytest.raises(KeyboardInterrupt):
        sim.rollout(settled, mtran.Params.preset("fig5"), 600.0)  # about a minute of work
    assert time.monotonic() - t0 < 1.5
    # The simulator is still usable.
    assert sim.rollout(settled, mtran.Params.preset("fig5"), 0.5).valid


CHAIN4 = os.path.join(os.path.dirname(__file__), "..", "crates", "mtran-sim", "examples", "chain4.ron")
RING = ("P4.B.End", "P1.A.End")
MIDDLE = ("P2.B.End", "P3.A.End")


def test_a_curled_chain_docks_its_ends_in_a_rollout() -> None:
    robot = mtran.Robot.load(CHAIN4)
    sim = mtran.Simulator(robot)
    start = sim.settle(seconds=0.5)
    assert start.bonds is None
    assert sim.alignment(start, *RING)["distance"] > 5.0
    curl = mtran.Params([0.0], [-45.0, 45.0], [0.0], 180.0, robot=robot)
    dock = {"make": [RING], "release": [MIDDLE]}
    r = sim.rollout(start, curl, 2.0, docks=[dock])
    assert r.valid
    [event] = r.bond_changes
    assert 0.0 < event["time"] < 2.0 and event["distance"] < 1.0 / 6.0
    assert event["make"] == [RING] and event["release"] == [MIDDLE]
    bonds = r.end.bonds
    assert bonds is not None and RING in bonds and MIDDLE not in bonds
    # The end state carries its structure through pickling, and rolls on in it.
    again = pickle.loads(pickle.dumps(r.end))
    assert again == r.end and again.bonds == bonds
    flat = mtran.Params([0.0], [0.0, 0.0], [0.0], 180.0, robot=robot)
    a, b = sim.rollout(r.end, flat, 1.0), sim.rollout(again, flat, 1.0)
    assert np.array_equal(a.pose, b.pose) and a.bond_changes == []
    assert sim.alignment(a.end, *MIDDLE)["distance"] > 3.0
    assert len(sim.joint_coords(a.end)) == 8


def test_a_ring_opened_as_chain4_runs_by_chain4s_network() -> None:
    robot = mtran.Robot.load(CHAIN4)
    sim = mtran.Simulator(robot)
    start = sim.settle(seconds=0.5)
    curl = mtran.Params([0.0], [-45.0, 45.0], [0.0], 180.0, robot=robot)
    r = sim.rollout(start, curl, 2.0, docks=[{"make": [RING], "release": [MIDDLE], "becomes": robot}])
    [event] = r.bond_changes
    assert event["becomes"] == "chain4" and r.end.structure == "chain4"
    # chain4's hold straightens the chain P3-P4-P1-P2, its curl closes the new ends again.
    flat = mtran.Params([0.0], [0.0, 0.0], [0.0], 180.0, robot=robot)
    straight = sim.rollout(r.end, flat, 4.0)
    assert sim.alignment(straight.end, *MIDDLE)["distance"] > 6.0
    curled = sim.rollout(straight.end, curl, 4.0)
    assert sim.alignment(curled.end, *MIDDLE)["distance"] < 1.0 / 6.0
    with pytest.raises(mtran.SimError, match="caterpillar3"):
        sim.rebond(r.end, becomes=mtran.Robot.builtin("caterpillar3"))


def test_a_change_of_bonds_that_cannot_be_made_says_why() -> None:
    sim = mtran.Simulator(mtran.Robot.load(CHAIN4))
    start = sim.settle(seconds=0.5)
    with pytest.raises(mtran.SimError, match="not aligned"):
        sim.rebond(start, make=[RING], release=[MIDDLE])
    with pytest.raises(mtran.SimError, match="no bond"):
        sim.rebond(start, release=[RING])
    with pytest.raises(mtran.SimError, match="module.block.face"):
        sim.rebond(start, make=[("P4.B", "P1.A.End")])
    with pytest.raises(mtran.SimError, match="`make`, `release` and `becomes`"):
        sim.rollout(start, mtran.Params([0.0], [0.0, 0.0], [0.0], 180.0, robot=sim.robot), 0.1, docks=[{"made": []}])


RAIL3 = os.path.join(os.path.dirname(__file__), "..", "crates", "mtran", "examples", "rail3.ron")


def test_a_module_lies_down_onto_the_rail_in_a_reconfiguration_motion() -> None:
    sim = mtran.Simulator(mtran.Robot.load(RAIL3))
    start = sim.settle()
    m = sim.plan_motion(start, "L1", ("L1.B.SideMinus", "R1.B.SidePlus"))
    assert m["planner"] == "joint-grid A*" and m["module"] == "L1"
    assert m["make"] == [("L1.B.SideMinus", "R1.B.SidePlus")]
    assert m["release"] == [("L1.A.SideMinus", "R1.A.SidePlus")]
    r = m["rollout"]
    assert r.valid and len(r.bond_changes) == 1
    bonds = r.end.bonds
    assert bonds is not None and ("L1.B.SideMinus", "R1.B.SidePlus") in bonds
    assert abs(m["waypoints"][-1][0]) == 90.0
    with pytest.raises(mtran.SimError, match="bonded already"):
        sim.plan_motion(start, "L1", ("L1.B.End", "R1.A.SidePlus"))
    # The same path by hand: the module's joints are the last two actuators.
    a = sim.joint_angles(start)
    down = list(a)
    down[4], down[5] = m["waypoints"][-1]
    by_hand = sim.follow(start, [0.0, 2.0], [a, down], hold=1.0,
                         docks=[{"make": m["make"], "release": m["release"]}])
    assert by_hand.valid and len(by_hand.bond_changes) == 1
    # The connectors switched on at the site, and L1's standing block as the one that tips.
    on_arrival = sim.follow(start, [0.0, 2.0], [a, down], hold=1.0, dock_after=2.0, tip_block="L1.A",
                            docks=[{"make": m["make"], "release": m["release"]}])
    assert on_arrival.valid and len(on_arrival.bond_changes) == 1
    with pytest.raises(mtran.SimError, match="tip_block"):
        sim.follow(start, [0.0, 2.0], [a, down], tip_block="L1.C")


FLOOR4 = os.path.join(os.path.dirname(__file__), "..", "crates", "mtran", "examples", "floor4.ron")


def test_a_reconfiguration_sequence_from_python_is_the_breadth_first_optimum() -> None:
    sim = mtran.Simulator(mtran.Robot.load(FLOOR4))
    start = sim.settle()
    target = [("F1.B.End", "F2.A.End"), ("F2.B.End", "F3.A.End"), ("W.A.SideMinus", "F3.A.SidePlus")]
    found = sim.plan_reconfiguration(start, target)
    bfs = sim.plan_reconfiguration(start, target, heuristic=False, confirm=False)
    assert len(found["moves"]) == len(bfs["moves"]) == 2
    assert bfs["motions"] == [] and found["expanded"] <= bfs["expanded"]
    end = found["motions"][-1]["rollout"].end
    assert sorted(tuple(sorted(b)) for b in end.bonds) == sorted(tuple(sorted(b)) for b in target)
    with pytest.raises(mtran.SimError, match="no reconfiguration"):
        sim.plan_reconfiguration(start, target, heuristic=False, max_expansions=1)
    # Weighted, a sequence at most the weight times as long.
    weighted = sim.plan_reconfiguration(start, target, weight=3, confirm=False)
    assert 0 < len(weighted["moves"]) <= 3 * len(found["moves"])


def test_a_structure_as_the_target_of_a_reconfiguration() -> None:
    floor = mtran.Simulator(mtran.Robot.load(FLOOR4))
    start = floor.settle()
    # The robot is its own structure already: nothing to do.
    assert floor.plan_reconfiguration(start, floor.robot, confirm=False)["moves"] == []
    with pytest.raises(mtran.SimError, match="has 3 modules, the robot 4"):
        floor.plan_reconfiguration(start, mtran.Robot.builtin("caterpillar3"))
    # The settled walker has no motion of a module alone: the search is exhausted at once.
    walker = mtran.Simulator(mtran.Robot.nine_module())
    with pytest.raises(mtran.SimError, match="every reachable one"):
        walker.plan_reconfiguration(walker.settle(), mtran.Robot.builtin("caterpillar9"), max_carried=0)


def test_a_module_carries_the_module_beyond_it_and_hands_it_over() -> None:
    sim = mtran.Simulator(mtran.Robot.builtin("caterpillar3"))
    start = sim.settle()
    target = [("C1.B.End", "C2.A.End"), ("C3.A.SidePlus", "C1.B.SidePlus")]
    found = sim.plan_reconfiguration(start, target)
    assert found["moves"] == [("C2", ("C3.A.SidePlus", "C1.B.SidePlus"))]
    assert found["carried"] == [["C3"]] and found["released"] == [("C2.B.End", "C3.A.End")]
    m = found["motions"][0]
    assert m["carried"] == ["C3"] and m["rollout"].valid
    with pytest.raises(mtran.SimError, match="no reconfiguration"):
        sim.plan_reconfiguration(start, target, max_carried=0, max_expansions=50)
