"""`mtran.bench`: the tiny sweep on local processes and on a local Ray instance with two
workers gives the same rows (every column but the timings)."""

import csv
import pathlib

import pytest

import mtran
from conftest import ROOT

TINY = ROOT / "benches" / "sweeps" / "tiny.ron"
TIMINGS = {"time", "wall_time", "propagation_time"}


def _untimed(records: list[dict]) -> list[dict]:
    return [{k: v for k, v in r.items() if k not in TIMINGS} for r in records]


@pytest.fixture(scope="module")
def local(tmp_path_factory: pytest.TempPathFactory) -> tuple[pathlib.Path, list[dict]]:
    out = tmp_path_factory.mktemp("bench") / "local"
    return out, mtran.bench(TINY, out=out, jobs=2)


def test_the_local_executor_writes_the_sweep(local: tuple[pathlib.Path, list[dict]]) -> None:
    out, records = local
    assert [(r["planner"], r["seed"]) for r in records] == [("model", 1), ("model", 2), ("rrt", 1), ("rrt", 2)]
    assert all(r["iterations"] == 3 and not r["solved"] for r in records)
    rows = list(csv.DictReader((out / "runs.csv").open()))
    assert len(rows) == 4 and [int(r["rollouts"]) for r in rows] == [r["rollouts"] for r in records]
    log = (out / "open_field.log").read_text()
    assert log.splitlines()[1] == "Experiment tiny_open_field" and "control_rrt" in log
    # Run again: nothing is re-run, the same records come back.
    assert mtran.bench(TINY, out=out) == records


def test_ray_with_two_workers_gives_the_same_rows(
    local: tuple[pathlib.Path, list[dict]], tmp_path: pathlib.Path, ray_cluster: object
) -> None:
    records = mtran.bench(TINY, out=tmp_path / "ray", executor="ray")
    assert _untimed(records) == _untimed(local[1])
    assert (tmp_path / "ray" / "runs.csv").read_text().count("\n") == 5


def test_a_bad_executor_is_refused() -> None:
    with pytest.raises(ValueError, match="executor"):
        mtran.bench(TINY, executor="slurm", out="/nonexistent-never-written")
