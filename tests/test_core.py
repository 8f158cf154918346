"""Robots, parameters and input sets (mtran-core)."""

import math
import pickle

import pytest

import mtran
from conftest import SCENARIOS


def test_nine_module_robot() -> None:
    r = mtran.Robot.nine_module()
    assert (r.name, r.module_count, r.actuator_count) == ("nine_module", 9, 18)
    assert len(r.actuator_names) == 18 and r.actuator_names[-2:] == ["M5", "M6"]
    loaded = mtran.Robot.load(SCENARIOS / "robots" / "nine_module.ron")
    assert loaded.actuator_names == r.actuator_names


def test_a_network_with_a_loop_is_a_network_error() -> None:
    text = (SCENARIOS / "robots" / "nine_module.ron").read_text()
    looped = text.replace(
        '(from: "M6", to: "M5", phi: "phi5"),',
        '(from: "M6", to: "M5", phi: "phi5"),\n        (from: "FL4", to: "FR4", phi: "phi1"),',
    )
    assert looped != text
    with pytest.raises(mtran.NetworkError, match="loop") as e:
        mtran.Robot.from_ron(looped, "looped.ron")
    assert isinstance(e.value, mtran.RobotError) and isinstance(e.value, mtran.MtranError)


def test_a_robot_syntax_error_says_where() -> None:
    with pytest.raises(mtran.RobotError) as e:
        mtran.Robot.from_ron("RobotDescription(\n  name: 3,\n)", "bad.ron")
    assert (e.value.file, e.value.line) == ("bad.ron", 2)
    assert e.value.column is not None and e.value.column > 1
    assert str(e.value).startswith("bad.ron:2:")


def test_params_presets_reverse_and_dict() -> None:
    p = mtran.Params.preset("fig6")
    assert p.alpha == [5, 5, 5, 5, 0, 0] and p.beta == [0, 10, 20, 40, -90, 90]
    assert p.phi == [90, -90, 90, 90, -90] and p.omega == 180
    assert p.reversed().phi == [-90, 90, -90, -90, 90]
    assert p.reversed().reversed() == p
    d = p.to_dict()
    assert mtran.Params(**d) == p
    assert pickle.loads(pickle.dumps(p)) == p
    assert p.with_value("phi4", 20).phi[3] == 20
    with pytest.raises(ValueError, match="unknown preset"):
        mtran.Params.preset("fig9")


def test_bad_params_are_param_errors() -> None:
    with pytest.raises(mtran.ParamError, match="alpha needs 6 values, got 5"):
        mtran.Params([1] * 5, [0] * 6, [0] * 5, 180)
    with pytest.raises(mtran.ParamError, match="beta3"):
        mtran.Params([0] * 6, [0, 0, math.nan, 0, 0, 0], [0] * 5, 180)
    with pytest.raises(mtran.ParamError, match="omega"):
        mtran.Params([0] * 6, [0] * 6, [0] * 5, math.inf)


def test_table1() -> None:
    s = mtran.InputSet.table1()
    assert len(s) == 2160
    members = {tuple(s[i].alpha + s[i].beta + s[i].phi + [s[i].omega]) for i in range(len(s))}
    assert len(members) == 2160
    for name in ["fig5", "fig6", "fig7", "fig8"]:
        for p in [mtran.Params.preset(name), mtran.Params.preset(name).reversed()]:
            assert tuple(p.alpha + p.beta + p.phi + [p.omega]) in members, name
    assert s[-1] == s[2159]
    with pytest.raises(IndexError):
        s[2160]
    a = s.sample(8, 42)
    assert a == s.sample(8, 42) and len(set(a)) == 8 and a != s.sample(8, 43)
    assert all(0 <= i < 2160 for i in a)
