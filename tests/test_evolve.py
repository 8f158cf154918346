"""`mtran.evolve`: CMA-ES over the oscillator parameters writes an input set the library reads,
seeded and the same for any number of worker processes; bad settings are refused."""

import pathlib

import pytest

import mtran
from mtran import evolve as ev

TINY = dict(
    stances=("flat",),
    behaviours=("forward", "turn_left"),
    starts=1,
    steps=1,
    generations=2,
    omega=360.0,
    popsize=4,
    survey=3,
    candidates=2,
    tip_seconds=2.0,
    fine_dt=1.0 / 300.0,
)


def _strip(report: dict) -> dict:
    out = {k: v for k, v in report.items() if k not in ("seconds", "survey_seconds")}
    out["settings"] = {k: v for k, v in report["settings"].items() if k != "workers"}
    out["results"] = [{k: v for k, v in r.items() if k != "seconds"} for r in report["results"]]
    return out


def test_a_tiny_evolution_writes_a_readable_input_set_and_is_reproducible(tmp_path: pathlib.Path) -> None:
    pytest.importorskip("cma")
    one = ev.evolve(ev.Settings(workers=1, **TINY), log=lambda m: None)
    two = ev.evolve(ev.Settings(workers=2, **TINY), log=lambda m: None)
    assert _strip(one) == _strip(two)
    assert [r["behaviour"] for r in one["results"]] == ["forward", "turn_left"]
    for r in one["results"]:
        # Never worse than the Table I input it started from, which competes.
        assert r["fitness"] >= -1000 and r["evaluations"] == 8
        if r["passed"]:
            assert r["fine_main_per_step"] >= 0.75 * r["main_per_step"] > 0
    path = tmp_path / "set.ron"
    path.write_text(one["input_set"])
    s = mtran.InputSet.load(path)
    assert len(s) == len(one["inputs"]) >= 1
    for i in range(len(s)):
        assert s[i].beta[:4] == [0.0, 0.0, 0.0, 0.0]
    # The command writes the same set.
    args = [f"--{k.replace('_', '-')}={','.join(v) if isinstance(v, tuple) else v}" for k, v in TINY.items()]
    assert ev.main(args + ["--workers=1", f"--out={tmp_path / 'cli.ron'}"]) == 0
    assert (tmp_path / "cli.ron").read_text() == one["input_set"]


def test_genes_round_trip_and_motions_are_in_the_start_frame() -> None:
    p = mtran.Params.preset("fig8")
    assert ev.params_from_genes(ev.genes_from_params(p), "legged") == p
    # Out-of-range genes are clipped into the searched ranges.
    q = ev.params_from_genes([999.0] * len(ev.GENES), "flat")
    assert q.alpha == [30.0] * 4 + [20.0] * 2 and q.omega == 270.0 and q.beta[4:] == [-60.0, 90.0] and q.phi == [180.0] * 5
    m = ev.motion_of((1.0, 1.0, 90.0), (1.0, 3.0, 100.0), 1.2, True)
    assert m.dx == pytest.approx(2.0) and m.dy == pytest.approx(0.0) and m.turn == pytest.approx(10.0)
    assert ev.score("forward", m, 1.65) == pytest.approx(2.0 - 0.2)
    assert ev.score("low", ev.Motion(1.0, 0.0, 0.0, 1.75, True), 1.65) == pytest.approx(1.0 - 2.0)
    assert ev.score("turn_left", ev.Motion(0.0, 0.0, 5.0, 1.0, False), 1.65) == ev.INVALID_SCORE


@pytest.mark.parametrize(
    "bad",
    [["--stances=sitting"], ["--behaviours=moonwalk"], ["--generations=0"], ["--sigma=0"], ["--fine-share=2"]],
)
def test_bad_settings_are_refused(bad: list, capsys: pytest.CaptureFixture) -> None:
    assert ev.main(bad + ["--workers=1"]) == 2
    assert "error:" in capsys.readouterr().err


def test_the_shipped_evolved_set_plans_by_name() -> None:
    s = mtran.InputSet.evolved()
    stances = {(0.0, 0.0, 0.0, 0.0), (0.0, -5.0, -5.0, -5.0), (0.0, 10.0, 20.0, 40.0)}
    assert len(s) >= 4 and all(tuple(s[i].beta[:4]) in stances for i in range(len(s)))
    d = mtran.Scenario.load(pathlib.Path(__file__).parent.parent / "scenarios" / "open_field.ron").to_dict()
    d["inputs"] = {"Builtin": "evolved"}
    d["goal"]["pose"] = [4, 0, 0]
    # Its motion model is built in: no model folder, no build.
    r = mtran.plan(mtran.Scenario.from_dict(d), max_iterations=30)
    assert r.solved and all(step["params"] is None or step["params"] in [s[i] for i in range(len(s))] for step in r.path)
    d["inputs"] = {"Builtin": "tabel1"}
    with pytest.raises(mtran.ScenarioError, match="unknown input set `tabel1`"):
        mtran.plan(mtran.Scenario.from_dict(d), max_iterations=1)


def test_the_shipped_scenarios_plan_with_table1_then_the_evolved_set() -> None:
    t, e, u = mtran.InputSet.table1(), mtran.InputSet.evolved(), mtran.InputSet.table1_evolved()
    assert len(u) == len(t) + len(e)
    assert [u[i] for i in (0, len(t) - 1)] == [t[0], t[len(t) - 1]]
    assert [u[len(t) + j] for j in range(len(e))] == [e[j] for j in range(len(e))]
    sc = mtran.Scenario.load(pathlib.Path(__file__).parent.parent / "scenarios" / "open_field.ron")
    assert sc.to_dict()["inputs"] == {"Builtin": "table1_evolved"}
    d = sc.to_dict()
    d["goal"]["pose"] = [6, 0, 0]
    # The union's model is built in too: no model folder, no build.
    r = mtran.plan(mtran.Scenario.from_dict(d), max_iterations=30)
    assert r.solved
    assert all(step["params"] is None or step["params"] in [u[i] for i in range(len(u))] for step in r.path)
