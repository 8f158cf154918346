"""mtran.generate: checked problems of a family, drawn from a seed, written as scenario files."""

import pathlib

import pytest

import mtran


def test_generate_writes_checked_problems_that_plan(tmp_path: pathlib.Path) -> None:
    info = mtran.generate("walls", 2, 3, tmp_path)
    written = [pathlib.Path(p) for p in info["written"]]
    assert len(written) == 2 and all(p.exists() for p in written)
    assert isinstance(info["rejected"], dict)
    s = mtran.Scenario.load(written[0])
    assert s.to_dict()["inputs"] == {"Builtin": "table1_evolved"}
    r = mtran.plan(s, max_iterations=2)
    assert r.status in ("exact", "approximate", "timeout", "stuck")
    # The same seed writes the same files.
    again = mtran.generate("walls", 2, 3, tmp_path / "again")
    assert [pathlib.Path(p).read_text() for p in again["written"]] == [p.read_text() for p in written]


def test_generate_refuses_an_unknown_family_and_a_bad_count(tmp_path: pathlib.Path) -> None:
    with pytest.raises(ValueError, match="walls, boxes"):
        mtran.generate("nope", 1, 1, tmp_path)
    with pytest.raises(ValueError, match="count"):
        mtran.generate("gap", 0, 1, tmp_path)
