"""Scenarios and planning from Python (mtran): results, outputs, errors, Ctrl-C, fork."""

import json
import xml.etree.ElementTree as ET
import multiprocessing
import os
import pathlib
import re
import signal
import threading
import time

import numpy as np
import pytest

import mtran
from conftest import SCENARIOS

NAMES = ["open_field", "fig11_obstacle_front", "fig12_under_obstacle"]


@pytest.mark.parametrize("name", NAMES)
def test_shipped_scenarios_load(name: str) -> None:
    s = mtran.Scenario.load(SCENARIOS / f"{name}.ron")
    assert s.name == name
    assert s.start == (0, 0, 0) and s.goal == (18, 0, 0)
    assert s.bounds == ([-6, -12], [24, 12])
    again = mtran.Scenario.from_dict(s.to_dict())
    assert again.to_dict() == s.to_dict()


def test_scenario_errors_say_where(tmp_path: pathlib.Path) -> None:
    text = (SCENARIOS / "fig11_obstacle_front.ron").read_text()
    bad = tmp_path / "bad.ron"
    bad.write_text(text.replace("start: (0, 0, 0),", "start: (0, 0, 0)", 1))
    with pytest.raises(mtran.ScenarioError) as e:
        mtran.Scenario.load(bad)
    assert e.value.file == str(bad) and e.value.line is not None and e.value.column is not None
    assert str(e.value).startswith(f"{bad}:{e.value.line}:{e.value.column}:")
    d = mtran.Scenario.load(SCENARIOS / "open_field.ron").to_dict()
    d["goal"]["pose"] = [40, 0, 0]
    with pytest.raises(mtran.ScenarioError, match="outside the bounds"):
        mtran.plan(mtran.Scenario.from_dict(d), max_iterations=1)
    d["bonus"] = 1
    with pytest.raises(mtran.ScenarioError, match="bonus"):
        mtran.Scenario.from_dict(d)
    start_in_wall = text.replace("start: (0, 0, 0)", "start: (9, 0, 0)", 1)
    with pytest.raises(mtran.ScenarioError, match="obstacle"):
        mtran.plan(mtran.Scenario.from_ron(start_in_wall), max_iterations=1)
    with pytest.raises(mtran.ScenarioError, match="max_iterations"):
        mtran.plan(mtran.Scenario.from_ron(text), max_iterations=0)


@pytest.fixture(scope="module")
def result() -> mtran.PlanResult:
    s = mtran.Scenario.load(SCENARIOS / "open_field.ron")
    return mtran.plan(s, seed=5, threads=2, max_iterations=3)


def test_plan_result(result: mtran.PlanResult) -> None:
    assert result.status in ("approximate", "timeout") and not result.solved
    assert result.seed == 5 and result.iterations == 3
    v, e = result.tree.vertices, result.tree.edges
    assert v.shape == (len(result.tree), 3) and e.shape == (len(result.tree) - 1, 3)
    assert v.dtype == np.float64 and e.dtype == np.int64
    n = len(mtran.InputSet.table1_evolved())  # the shipped scenarios' set
    assert (e[:, 0] < e[:, 1]).all() and ((0 <= e[:, 2]) & (e[:, 2] < n)).all()
    doc = json.loads(result.to_json())
    assert doc["status"] == result.status and doc["seed"] == 5
    # The settings written are those the run used: the scenario's with the overrides in place.
    # They are shown in their sections.
    t = doc["settings"]["termination"]
    assert (t["seed"], t["threads"], t["max_iterations"]) == (5, 2, 3)
    assert set(doc["settings"]) == {"kind", "dt", "termination", "rrt", "model"}
    assert [s["input_index"] for s in doc["path"]] == [s["input_index"] for s in result.path]
    replay = result.replay()
    assert replay.collisions == 0 and not replay.reached_goal
    assert doc["replay"] == replay.to_dict()
    last = result.path[-1]["pose"] if result.path else tuple(doc["start"])
    assert replay.final_pose == pytest.approx(last, abs=0)
    if result.path:
        assert replay.pose.shape == (len(replay.t), 3) and replay.joints.shape[1] == 18
        assert isinstance(result.path[0]["params"], mtran.Params)
        assert isinstance(result.path[0]["state"], mtran.State)


def test_write_outputs(result: mtran.PlanResult, tmp_path: pathlib.Path) -> None:
    out = tmp_path / "out"
    result.write(out)
    for f in ["plan.json", "tree.json", "trajectory.csv", "tree.svg", "snapshots.svg", "replay.glb"]:
        assert (out / f).is_file(), f
    assert json.loads((out / "plan.json").read_text())["status"] == result.status
    assert (out / "replay.glb").read_bytes()[:4] == b"glTF"
    # Both figures are XML with a title, axes and a legend, the same as the strings.
    for f, text in [("tree.svg", result.tree_svg()), ("snapshots.svg", result.snapshots_svg())]:
        assert (out / f).read_text() == text
        root = ET.fromstring(text)
        ids = {e.get("id") for e in root.iter()}
        assert {"title", "axes", "legend"} <= ids, f


def test_the_tree_does_not_depend_on_the_thread_count() -> None:
    s = mtran.Scenario.load(SCENARIOS / "fig11_obstacle_front.ron")
    # The RRT rolls its candidates out on `threads` workers (the model planner's search is
    # sequential): the tree is the same for any count.
    one = mtran.plan(s, kind="Rrt", candidates=6, seed=9, threads=1, max_iterations=2)
    two = mtran.plan(s, kind="Rrt", candidates=6, seed=9, threads=2, max_iterations=2)
    assert len(one.tree) > 1
    assert np.array_equal(one.tree.vertices, two.tree.vertices)
    assert np.array_equal(one.tree.edges, two.tree.edges)


@pytest.mark.usefixtures("default_sigint")
def test_ctrl_c_stops_planning() -> None:
    # The tunnel with a goal region smaller than any step can aim at, and the stuck rule off:
    # the planner is still at work when the interrupt comes, however fast it gets.
    d = mtran.Scenario.load(SCENARIOS / "tunnel.ron").to_dict()
    d["goal"]["position_tolerance"] = 0.01
    d["goal"]["heading_tolerance_deg"] = 0.1
    s = mtran.Scenario.from_dict(d)

    def fire() -> None:
        time.sleep(1.0)
        os.kill(os.getpid(), signal.SIGINT)

    threading.Thread(target=fire, daemon=True).start()
    t0 = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        mtran.plan(s, threads=2, max_iterations=10_000, time_limit=10, stuck_steps=1_000_000, stuck_seconds=600)
    assert time.monotonic() - t0 < 2.0


def _child_plan(q: "multiprocessing.Queue[str]") -> None:
    s = mtran.Scenario.load(SCENARIOS / "open_field.ron")
    q.put(mtran.plan(s, seed=2, threads=2, max_iterations=1).status)


def test_planning_works_in_a_forked_child(result: mtran.PlanResult) -> None:
    # The parent has planned (the fixture); a forked child must still be able to.
    ctx = multiprocessing.get_context("fork")
    q: "multiprocessing.Queue[str]" = ctx.Queue()
    p = ctx.Process(target=_child_plan, args=(q,))
    p.start()
    p.join(timeout=120)
    assert p.exitcode == 0, "the forked child hung or failed"
    assert q.get(timeout=1) in ("approximate", "timeout")


def test_the_model_planner_is_the_default_and_counts_its_work() -> None:
    s = mtran.Scenario.load(SCENARIOS / "fig11_obstacle_front.ron")
    r = mtran.plan(s, seed=3, max_iterations=2)
    c = r.counts
    # max_iterations bounds the physics steps of the model planner; each path step is one.
    assert c["rollouts"] <= 2 and len(r.path) <= c["rollouts"]
    assert c["searches"] >= 1 and c["model_edges"] > 0 and c["expansions"] > 0
    assert json.loads(r.to_json())["counts"] == c
    # The seed moves the start: another seed, another start.
    other = mtran.plan(s, seed=4, max_iterations=1)
    assert json.loads(other.to_json())["start"] != json.loads(r.to_json())["start"]


def test_a_second_walk_is_kept_where_it_is_shorter_and_its_work_is_counted() -> None:
    s = mtran.Scenario.load(SCENARIOS / "open_field.ron")
    one = mtran.plan(s, seed=3)
    two = mtran.plan(s, seed=3, improve_weight=4)
    assert one.status == two.status == "exact"
    assert "improved" not in one.counts
    # The first walk is the same; the run's executions are both walks'.
    assert two.counts["rollouts"] == one.counts["rollouts"] + two.counts["improve_rollouts"]
    # Here the second walk's path is kept: 5 steps against 7.
    assert two.counts["improved"] == 1
    assert len(two.path) < len(one.path)


def test_a_model_that_trusts_few_of_its_held_steps_searches_in_physics_unless_told_not_to() -> None:
    # caterpillar9's model trusts none of its held steps, so its walks run the physics search
    # (untrusted_physics_rollouts, 240) where they stall; 0 turns it off.
    s = mtran.Scenario.load(SCENARIOS / "structures" / "open_field_caterpillar9.ron")
    on = mtran.plan(s, seed=6)
    off = mtran.plan(s, seed=6, untrusted_physics_rollouts=0, max_iterations=30)
    assert on.status == "exact"
    assert on.counts["physics_searches"] >= 1 and on.counts["physics_rollouts"] > 0
    assert off.counts["physics_searches"] == 0 and off.counts["physics_rollouts"] == 0


SMALL_INPUTS = {
    "axes": [
        {"name": "alpha", "choices": {"Tied": {"params": ["alpha1", "alpha2", "alpha3", "alpha4"], "values": [[10]]}}},
        {"name": "alpha5,6", "choices": {"Tied": {"params": ["alpha5", "alpha6"], "values": [[0]]}}},
        {"name": "beta", "choices": {"Tied": {"params": ["beta1", "beta2", "beta3", "beta4"], "values": [[0, 0, 0, 0]]}}},
        {"name": "beta5,6", "choices": {"Tied": {"params": ["beta5", "beta6"], "values": [[-90, 90]]}}},
        {"name": "phi", "choices": {"Tied": {"params": ["phi1", "phi2", "phi3", "phi5"], "values": [[30], [-30]]}}},
        {"name": "phi4", "choices": {"Tied": {"params": ["phi4"], "values": [[0]]}}},
        {"name": "omega", "choices": {"Tied": {"params": ["omega"], "values": [[180]]}}},
    ]
}


def test_a_scenario_with_its_own_inputs_needs_its_model_built(tmp_path: pathlib.Path) -> None:
    d = mtran.Scenario.load(SCENARIOS / "open_field.ron").to_dict()
    d["inputs"] = {"InputSet": SMALL_INPUTS}
    d["goal"]["pose"] = [3, 0, 0]
    s = mtran.Scenario.from_dict(d)
    with pytest.raises(mtran.ScenarioError, match="no motion model"):
        mtran.plan(s, model_dir=tmp_path, max_iterations=1)
    info = mtran.build_model(s, out=tmp_path / "m.mtm")
    assert info["inputs"] == 2 and info["situations"] == ["start", "stance 0/0/0/0"]
    # Planning finds it under its key; a stale file under that name is refused.
    (tmp_path / "m.mtm").rename(tmp_path / f"{info['key']}.mtm")
    r = mtran.plan(s, model_dir=tmp_path, max_iterations=20)
    assert r.solved and len(r.path) >= 1
    d["physics"] = {"friction": 0.8}
    stale = tmp_path / f"{mtran.build_model(mtran.Scenario.from_dict(d), out=tmp_path / 'x.mtm')['key']}.mtm"
    (tmp_path / f"{info['key']}.mtm").rename(stale)
    with pytest.raises(mtran.ScenarioError, match="stale"):
        mtran.plan(mtran.Scenario.from_dict(d), model_dir=tmp_path, max_iterations=1)


def _outside(p: dict) -> object:
    """A value just outside a declared parameter's range, from its range text."""
    m = re.match(r"must be in ([\[(])?([-0-9.e]+)(?:\.\.=|, )([-0-9.e]+)", p["range"])
    assert m, p
    lo = float(m.group(2))
    if p["type"] == "int":
        return int(lo) - 1 if lo >= 1 else int(float(m.group(3))) + 1
    return lo if m.group(1) == "(" else lo - 0.5


def test_every_declared_planner_parameter_is_a_keyword_of_plan_checked_against_its_range() -> None:
    s = mtran.Scenario.load(SCENARIOS / "open_field.ron")
    params = mtran.planner_params()
    names = {p["name"] for p in params}
    assert {"kind", "seed", "time_limit", "weight", "candidates", "max_expansions"} <= names
    stub = (pathlib.Path(mtran.__file__).parent / "_mtran.pyi").read_text()
    signature = stub.split("def plan(")[1].split(") -> PlanResult")[0]
    refused = 0
    for p in params:
        assert f"    {p['name']}: Optional[" in signature, f"{p['name']} is a keyword of plan() in the stubs"
        assert p["section"] in ("common", "termination", "rrt", "model") and p["doc"]
        if not p["range"] or p["name"] == "seed":
            continue
        with pytest.raises(mtran.ScenarioError, match=re.escape(p["range"])):
            mtran.plan(s, **{p["name"]: _outside(p)})
        refused += 1
    assert refused >= 18
    with pytest.raises(TypeError, match="wieght"):
        mtran.plan(s, wieght=4.0)
    # The planner is chosen by keyword, no dict needed.
    r = mtran.plan(s, kind="Rrt", candidates=6, max_iterations=1)
    assert json.loads(r.to_json())["settings"]["kind"] == "Rrt"
