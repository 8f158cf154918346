"""``mtran.learn``: learn a coherent structure from Python, as the ``learn`` command does."""

from __future__ import annotations

import json
import os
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
    threads: int = 0,
) -> dict[str, Any]:
    """Learns ``robot``: its stances (offsets of its stance groups that settle without tipping
    and differ in their contacts or height), one input per stance and behaviour evolved by
    CMA-ES and checked at the fine physics step and over ``tip_seconds`` from start states the
    search never saw, the input set ``NAME_learned.ron`` and its motion model
    ``NAME_learned.mtm``, written into ``out`` with ``learn.json``; a stopped run resumes from
    what it saved in ``out/progress``. Every random choice comes from ``seed``; the result
    does not depend on ``threads``. Returns the report (``learn.json``) as a dict: ``stances``,
    ``inputs`` (each with ``per_step``, its motion per planner step in u, or degrees for a
    turn, from the unseen start states), ``left_out``, ``rollouts`` and ``seconds``.

    ``behaviours`` are among ``forward``, ``backward``, ``turn_left``, ``turn_right``,
    ``sideways_left``, ``sideways_right`` and ``low`` (default all but ``low``);
    ``stance_values`` are the offsets tried on every stance group (default -30, 0, 30 deg).
    """
    text = _mtran._learn(
        robot,
        os.fspath(out),
        seed=seed,
        generations=generations,
        stances=stances,
        starts=starts,
        check_starts=check_starts,
        candidates=candidates,
        tip_seconds=tip_seconds,
        behaviours=behaviours,
        stance_values=stance_values,
        threads=threads,
    )
    report: dict[str, Any] = json.loads(text)
    return report
