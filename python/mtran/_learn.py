"""``mtran.learn``: learn a coherent structure from Python, as the ``learn`` command does."""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path
from typing import Any, Optional, Sequence, Union

from . import _mtran

_PathLike = Union[str, "os.PathLike[str]"]


def learn(
    robot: _mtran.Robot,
    out: _PathLike,
    *,
    seed: int = 1,
    generations: int = 25,
    stances: int = 2,
    starts: int = 2,
    check_starts: int = 3,
    candidates: int = 6,
    tip_seconds: float = 20.0,
    behaviours: Optional[Sequence[str]] = None,
    stance_values: Optional[Sequence[float]] = None,
    veer_deg: float = 10.0,
    spin_penalty: float = 10.0,
    low_height: float = 1.2,
    max_amplitude: float = 30.0,
    max_rise: float = 1.0,
    threads: int = 0,
    executor: Optional[str] = None,
) -> dict[str, Any]:
    """Learns ``robot``: its stances (offsets of its stance groups that settle without tipping
    and differ in their contacts or height), one input per stance and behaviour evolved by
    CMA-ES and checked at the fine physics step and over ``tip_seconds`` from start states the
    search never saw, the input set ``NAME_learned.ron`` and its motion model
    ``NAME_learned.mtm``, written into ``out`` with ``learn.json``; a stopped run resumes from
    what it saved in ``out/progress``, and a run that only adds behaviours reuses the
    searches it shares with the run before. Every random choice comes from ``seed``; the result
    does not depend on ``threads``. Returns the report (``learn.json``) as a dict: ``stances``,
    ``inputs`` (each with ``per_step``, its motion per planner step in u, or degrees for a
    turn, from the unseen start states), ``left_out``, ``rollouts`` and ``seconds``.

    ``behaviours`` are among ``forward``, ``backward``, ``turn_left``, ``turn_right``,
    ``sideways_left``, ``sideways_right``, ``veer_left``, ``veer_right``, ``low``,
    ``low_sideways_left``, ``low_sideways_right``, ``spin_left`` and ``spin_right`` (default
    the first six; the veers, forward on an arc of about ``veer_deg`` per step, the low
    crawls, forward or across under ``low_height`` u when held, and the spins, turning where
    the robot stands, are learned in the flat stance only; a spin's score loses
    ``spin_penalty`` degrees of turn per u its reference moves); ``stance_values``
    are the offsets tried on every stance group (default -30, 0, 30 deg). ``max_amplitude`` is
    the largest joint amplitude searched, and how far an offset that is not the stance may move
    from its hold value (degrees, at most 90); a gait whose highest point rises more than
    ``max_rise`` u above its stance's at rest pays for it in its score.

    ``executor``: ``None`` or ``"local"`` runs every search here, on ``threads`` threads (0:
    one per core); ``"ray"`` finds the stances here, sends each stance and behaviour's search
    to Ray as one task of ``threads`` CPUs (at least 1; ``ray.init()`` is called if Ray is not
    running; a worker needs no shared folder: it gets the stances and returns its search's
    result, saved here in ``out/progress``), then writes the set and builds its model here.
    The result is the same as a local run's.
    """
    settings: dict[str, Any] = dict(
        seed=seed,
        generations=generations,
        stances=stances,
        starts=starts,
        check_starts=check_starts,
        candidates=candidates,
        tip_seconds=tip_seconds,
        behaviours=behaviours,
        stance_values=stance_values,
        veer_deg=veer_deg,
        spin_penalty=spin_penalty,
        low_height=low_height,
        max_amplitude=max_amplitude,
        max_rise=max_rise,
        threads=threads,
    )
    if executor == "ray":
        _learn_on_ray(robot, Path(out), settings)
    elif executor not in (None, "local"):
        raise ValueError(f"executor must be None, 'local' or 'ray', not {executor!r}")
    report: dict[str, Any] = json.loads(_mtran._learn(robot, os.fspath(out), **settings))
    return report


def _learn_on_ray(robot: _mtran.Robot, out: Path, settings: dict[str, Any]) -> None:
    """Runs the searches of ``learn`` as Ray tasks and saves each one's result in
    ``out/progress``, where the final local run finds them."""
    import ray

    keys: list[str] = json.loads(_mtran._learn(robot, os.fspath(out), list_tasks=True, **settings))
    progress = out / "progress"
    stances = (progress / "stances.json").read_text()
    if not ray.is_initialized():
        ray.init()
    remote = ray.remote(num_cpus=max(1, int(settings["threads"])))(_search)
    refs = [remote.remote(robot.to_ron(), key, settings, stances) for key in keys]
    for ref in refs:
        name, text = ray.get(ref)
        (progress / name).write_text(text)


def _search(robot_ron: str, key: str, settings: dict[str, Any], stances: str) -> tuple[str, str]:
    """One search on a Ray worker, in a folder of its own: the stances the driver found, the
    search, and its saved result (file name and text) for the driver."""
    robot = _mtran.Robot.from_ron(robot_ron, "<robot>")
    with tempfile.TemporaryDirectory(prefix="mtran-learn-") as tmp:
        progress = Path(tmp) / "progress"
        progress.mkdir()
        (progress / "stances.json").write_text(stances)
        _mtran._learn(robot, tmp, task=key, **settings)
        name = f"{key}.json"
        return name, (progress / name).read_text()
