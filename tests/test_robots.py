"""The library of coherent structures from Python: built-in robots with their own parameters
and learned sets, parameters and sets checked against a robot, and ``mtran.learn``."""

from pathlib import Path
from typing import Any

import pytest

import mtran

OTHERS = ["caterpillar9", "caterpillar5", "caterpillar3", "mini_walker", "folded5", "folded3"]


def test_the_built_in_robots_have_their_own_parameters_and_learned_sets() -> None:
    assert mtran.Robot.builtin_names() == ["nine_module"] + OTHERS
    assert mtran.Robot.nine_module().space == "alpha1..6, beta1..6, phi1..5, omega"
    assert mtran.Robot.nine_module().stance_groups == ["beta1", "beta2", "beta3", "beta4"]
    for name in OTHERS:
        robot = mtran.Robot.builtin(name)
        assert robot.name == name and robot.actuator_count == 2 * robot.module_count
        learned = mtran.InputSet.builtin(f"{name}_learned")
        assert len(learned) >= 4, name
        p = learned[0]
        # The set's inputs are the robot's own parameters.
        assert robot.space.startswith(f"alpha1..{len(p.alpha)}, beta1..{len(p.beta)}, phi1..{len(p.phi)}")
        assert len(robot.hold_params().beta) == len(p.beta)
    with pytest.raises(ValueError, match="unknown robot `walker`"):
        mtran.Robot.builtin("walker")


def test_parameters_and_sets_are_checked_against_a_robot(tmp_path: Path) -> None:
    cat = mtran.Robot.builtin("caterpillar5")
    p = mtran.Params([20, 10], [0, 0], [60, 30, 0, 30], 360, robot=cat)
    assert p.phi == [60, 30, 0, 30]
    with pytest.raises(mtran.ParamError, match="phi needs 4 values, got 5"):
        mtran.Params([20, 10], [0, 0], [60, 30, 0, 30, 0], 360, robot=cat)
    table = (Path(__file__).parent.parent / "scenarios" / "inputs" / "table1.ron").read_text()
    (tmp_path / "t.ron").write_text(table)
    with pytest.raises(mtran.InputSetError, match=r"t\.ron:\d+:\d+: the input set sets alpha3"):
        mtran.InputSet.load(tmp_path / "t.ron", robot=cat)
    assert len(mtran.InputSet.load(tmp_path / "t.ron", robot=mtran.Robot.nine_module())) == 2160


def test_a_small_learn_from_python(tmp_path: Path) -> None:
    robot = mtran.Robot.builtin("caterpillar3")
    report = mtran.learn(
        robot,
        tmp_path,
        stances=1,
        stance_values=[0],
        behaviours=["forward"],
        generations=2,
        starts=1,
        check_starts=1,
        candidates=3,
        tip_seconds=4.0,
    )
    assert report["robot"] == "caterpillar3" and [s["name"] for s in report["stances"]] == ["flat"]
    assert len(report["inputs"]) + len(report["left_out"]) == 1
    assert (tmp_path / "caterpillar3_learned.ron").exists() and (tmp_path / "learn.json").exists()
    if report["inputs"]:
        learned = mtran.InputSet.load(tmp_path / "caterpillar3_learned.ron", robot=robot)
        assert learned[0].alpha == report["inputs"][0]["params"]["alpha"]
    with pytest.raises(ValueError, match="unknown behaviour `hop`"):
        mtran.learn(robot, tmp_path, behaviours=["hop"])


def test_learn_on_ray_gives_the_local_result(tmp_path: Path, ray_cluster: object) -> None:
    robot = mtran.Robot.builtin("caterpillar3")
    small: dict[str, Any] = dict(
        stances=1,
        stance_values=[0],
        behaviours=["forward", "turn_left"],
        generations=2,
        starts=1,
        check_starts=1,
        candidates=2,
        tip_seconds=2.0,
        threads=1,
    )
    local = mtran.learn(robot, tmp_path / "local", **small)
    remote = mtran.learn(robot, tmp_path / "ray", executor="ray", **small)
    # The final run found every search done by the Ray tasks and only wrote the set and model.
    assert sorted(remote["resumed"]) == ["flat-forward", "flat-turn_left", "stances"]
    assert remote["inputs"] == local["inputs"] and remote["left_out"] == local["left_out"]
    assert remote["model_key"] == local["model_key"]
    assert (tmp_path / "ray" / "caterpillar3_learned.ron").read_text() == (
        tmp_path / "local" / "caterpillar3_learned.ron"
    ).read_text()
    with pytest.raises(ValueError, match="executor must be"):
        mtran.learn(robot, tmp_path / "x", executor="dask", **small)


def test_a_folded_robot_unfolds_to_pass_the_slot(tmp_path: Path) -> None:
    scenario = mtran.Scenario.load(Path(__file__).parent.parent / "scenarios" / "structures" / "reshape_slot.ron")
    plan = mtran.plan_changing_shape(scenario, seed=11, out=tmp_path / "out")
    assert plan["solved"] and plan["structures_along"] == ["folded3", "caterpillar3"]
    assert plan["counts"]["reconfigurations"] == 1
    assert plan["counts"]["bond_changes"] == 2 * plan["counts"]["motions"]
    change = next(leg for leg in plan["legs"] if leg["kind"] == "reconfiguration")
    assert sorted(change["modules"]) == ["C1", "C2", "C3"]
    assert "no way from the start" in plan["tried"][0]["error"]
    assert (tmp_path / "out" / "replay.glb").exists() and (tmp_path / "out" / "plan.json").exists()
    with pytest.raises(mtran.ScenarioError, match="plan it with mtran.plan_changing_shape"):
        mtran.plan(scenario)
