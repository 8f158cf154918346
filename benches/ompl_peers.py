"""OMPL's control planners as peers, on mtran's physics, in the same benchmark sweep.

    python benches/ompl_peers.py SWEEP.ron [--out DIR] [--jobs N]

For every planner of the sweep file marked ``external: true`` whose name is ``ompl_<Planner>``
(``ompl_RRT``, ``ompl_SST``), every scenario and every seed, plans with OMPL 1.7 (PyPI
``ompl==1.7.0``; 2.0 lacks SST and the discrete control space) over a compound state space
(X, Y in the scenario's bounds; heading; an index into the list of exact ``mtran.State``s
reached, weight 0), a discrete control space over the scenario's input set, and
``mtran.Simulator.rollout`` as the state propagator (one control = one input held ``dt``
seconds; an invalid rollout is an invalid state). The run stops at the sweep's rollout
budget or time limit; the path found is replayed in a fresh simulation to confirm it. Each
run's record is saved where the ``bench`` command keeps its runs, so that ``bench SWEEP.ron``
(run after this, or before and again after) writes OMPL's logs with OMPL's planners beside
mtran's, at the same rollout budget.

Each run happens in a child process that ends with ``os._exit(0)``: the interpreter can crash
at exit after importing OMPL.
"""

from __future__ import annotations

import argparse
import json
import math
import multiprocessing
import os
import sys
import time


def plan_one(spec: str, index: int, scenario_file: str, planner: str, seed: int, limits: dict) -> dict:
    """One OMPL run; returns its record (the fields of ``mtran::bench::RunRecord``)."""
    from ompl import base as ob
    from ompl import control as oc
    from ompl import util as ou

    import mtran

    ou.setLogLevel(ou.LOG_WARN)
    ou.RNG.setSeed(seed)
    scenario = mtran.Scenario.load(scenario_file)
    d = scenario.to_dict()
    settings = d["planner"]
    dt = float(settings["dt"])
    goal = d["goal"]
    (gx, gy, gh) = scenario.goal
    pos_tol, head_tol = float(goal["position_tolerance"]), float(goal["heading_tolerance_deg"])
    if d["inputs"] is None:
        inputs = list(mtran.InputSet.table1())
    else:
        inputs = [mtran.Params(p["alpha"], p["beta"], p["phi"], p["omega"]) for p in d["inputs"]]
    sim = scenario.simulator()
    (x0, y0, h0) = scenario.start
    start_state = sim.settle(x0, y0, h0)

    states: list = [start_state]
    counts = {"rollouts": 0, "propagation": 0.0}
    (lo, hi) = scenario.bounds

    space = ob.CompoundStateSpace()
    xy = ob.RealVectorStateSpace(2)
    b = ob.RealVectorBounds(2)
    for k in range(2):
        b.setLow(k, lo[k])
        b.setHigh(k, hi[k])
    xy.setBounds(b)
    idx = ob.RealVectorStateSpace(1)
    bi = ob.RealVectorBounds(1)
    bi.setLow(-1)
    bi.setHigh(1e9)
    idx.setBounds(bi)
    space.addSubspace(xy, 1.0)
    space.addSubspace(ob.SO2StateSpace(), 3.0 / 180.0 * math.pi)
    space.addSubspace(idx, 0.0)
    cspace = oc.DiscreteControlSpace(space, 0, len(inputs) - 1)
    ss = oc.SimpleSetup(cspace)

    def set_state(s, pose, index):
        s[0][0], s[0][1] = pose[0], pose[1]
        s[1].value = math.radians(pose[2])
        s[2][0] = index

    def propagate(start, control, duration, result):
        i = int(start[2][0])
        t0 = time.monotonic()
        counts["rollouts"] += 1
        if i < 0:
            set_state(result, (start[0][0], start[0][1], math.degrees(start[1].value)), -1)
            return
        r = sim.rollout(states[i], inputs[int(control.value)], dt)
        counts["propagation"] += time.monotonic() - t0
        if not r.valid:
            set_state(result, tuple(r.pose[-1]), -1)
            return
        states.append(r.end)
        set_state(result, tuple(r.pose[-1]), len(states) - 1)

    def valid(s):
        return ss.getSpaceInformation().satisfiesBounds(s) and s[2][0] >= 0

    ss.setStatePropagator(oc.StatePropagatorFn(propagate))
    ss.setStateValidityChecker(ob.StateValidityCheckerFn(valid))
    si = ss.getSpaceInformation()
    si.setPropagationStepSize(dt)
    si.setMinMaxControlDuration(1, 1)

    class Goal(ob.GoalRegion):
        def __init__(self, si):
            super().__init__(si)
            self.setThreshold(0.0)

        def distanceGoal(self, s):
            dp = math.hypot(s[0][0] - gx, s[0][1] - gy) - pos_tol
            dh = abs((math.degrees(s[1].value) - gh + 180.0) % 360.0 - 180.0) - head_tol
            return max(dp, dh * pos_tol / 30.0, 0.0) if dp > 0 or dh > 0 else 0.0

    start = ob.State(space)
    set_state(start(), sim.pose(start_state), 0)
    ss.setStartState(start)
    ss.setGoal(Goal(si))
    p = {"RRT": oc.RRT, "SST": oc.SST}[planner](si)
    if planner == "RRT":
        p.setGoalBias(float(settings.get("goal_bias", 0.05)))
    ss.setPlanner(p)
    budget, limit = limits["max_rollouts"], limits["time_limit"]
    t0 = time.monotonic()
    stop = ob.PlannerTerminationConditionFn(lambda: counts["rollouts"] >= budget or time.monotonic() - t0 >= limit)
    status = ss.solve(ob.PlannerTerminationCondition(stop))
    elapsed = time.monotonic() - t0
    exact = ss.haveExactSolutionPath()
    controls, poses = [], [sim.pose(start_state)]
    if ss.haveSolutionPath():
        path = ss.getSolutionPath()
        for k in range(path.getControlCount()):
            controls.append(int(path.getControl(k).value))
        for k in range(path.getStateCount()):
            s = path.getState(k)
            poses.append((s[0][0], s[0][1], math.degrees(s[1].value)))
        poses = poses[1:]
    # Replay: the path's inputs from the start, in a fresh simulation.
    state, confirmed, end = start_state, True, sim.pose(start_state)
    for c in controls:
        r = sim.rollout(state, inputs[c], dt)
        confirmed &= r.valid
        state = r.end
        end = sim.pose(state)
    ep = math.hypot(end[0] - gx, end[1] - gy)
    eh = abs((end[2] - gh + 180.0) % 360.0 - 180.0)
    confirmed = confirmed and ep <= pos_tol and eh <= head_tol
    data = ob.PlannerData(si)
    p.getPlannerData(data)
    length = sum(math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in zip(poses, poses[1:]))
    if counts["rollouts"] >= budget:
        why = "Rollouts"
    elif elapsed >= limit:
        why = "Time"
    else:
        why = "Solved" if exact else None
    return {
        "scenario": scenario.name,
        "planner": f"ompl_{planner}",
        "seed": seed,
        "solved": bool(exact and confirmed),
        "status": "exact" if exact else ("approximate" if controls else "timeout"),
        "stop": why,
        "goal_distance": 0.0 if exact and confirmed else ep,
        "time": elapsed,
        "wall_time": time.monotonic() - t0,
        "propagation_time": counts["propagation"],
        "iterations": counts["rollouts"],
        "rollouts": counts["rollouts"],
        "graph_states": data.numVertices(),
        "path_steps": len(controls),
        "solution_length": length,
        "replay_confirmed": bool(confirmed),
        "_ompl_status": str(status),
    }


def child(conn, *args) -> None:
    try:
        conn.send(("ok", plan_one(*args)))
    except BaseException as e:  # noqa: BLE001 (reported to the parent)
        conn.send(("error", f"{type(e).__name__}: {e}"))
    conn.close()
    os._exit(0)


def main() -> None:
    import mtran

    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("spec")
    ap.add_argument("--out", help="the sweep's output folder (default bench-out/<name>)")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="runs at once (default: one per core)")
    args = ap.parse_args()
    spec = os.path.abspath(args.spec)
    info = mtran.bench_spec(spec)
    out = args.out or os.path.join("bench-out", info["name"])
    runs = mtran.bench_runs(spec)  # (scenario, planner, seed, external)
    done = mtran.bench_finished(spec, out)
    # The sweep's limits (the scenario's own when the sweep gives none).
    budget, limit = info.get("max_rollouts"), info.get("time_limit")
    base = os.path.dirname(spec)
    ctx = multiprocessing.get_context("spawn")
    todo = []
    for index, (scenario, planner, seed, external) in enumerate(runs):
        if not (external and planner.startswith("ompl_")) or done[index] is not None:
            continue
        scenario_file = os.path.join(base, scenario)
        own = mtran.Scenario.load(scenario_file).to_dict()["planner"]
        limits = {
            "max_rollouts": int(budget) if budget is not None else int(own["termination"]["max_rollouts"]),
            "time_limit": float(limit) if limit is not None else float(own["termination"]["time_limit"]),
        }
        todo.append((index, scenario_file, planner, seed, limits))
    print(f"{len(todo)} OMPL runs to do, {args.jobs} at once", flush=True)
    # One child process per run (each ends with os._exit), `jobs` at a time.
    active = []
    while todo or active:
        while todo and len(active) < args.jobs:
            index, scenario_file, planner, seed, limits = todo.pop(0)
            parent, kid = ctx.Pipe()
            proc = ctx.Process(target=child, args=(kid, spec, index, scenario_file, planner[5:], seed, limits))
            proc.start()
            active.append((parent, proc, index, planner, seed))
        for entry in list(active):
            parent, proc, index, planner, seed = entry
            if not parent.poll(0.2):
                continue
            kind, value = parent.recv()
            proc.join()
            active.remove(entry)
            if kind != "ok":
                sys.exit(f"{planner} seed {seed}: {value}")
            value.pop("_ompl_status", None)
            mtran.bench_save(spec, index, json.dumps(value), out)
            print(f"{value['scenario']} {planner} seed {seed}: solved {value['solved']}, "
                  f"{value['rollouts']} rollouts, {value['time']:.1f} s", flush=True)


if __name__ == "__main__":
    main()
