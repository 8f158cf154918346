"""Evolve the planner's input set: CMA-ES over the oscillator parameters, one named behaviour
per stance, instead of the paper's empirical Table I.

Run it as a command::

    python -m mtran.evolve --out scenarios/inputs/evolved.ron --report evolve.json

or from Python with :func:`evolve`. It needs the ``cma`` package (``pip install mtran[evolve]``).

What is searched (twelve numbers per input): ``alpha1-4`` each in [0, 30] deg, ``alpha5``,
``alpha6`` in [0, 20] deg, ``beta5`` in [-90, -60] and ``beta6`` in [60, 90] deg, ``phi1-5``
in [-180, 180] deg and ``omega`` in [90, 270] deg/s; ``beta1-4`` stay at one of Table I's
three stances, so that the stance contexts of the motion model stay three. The ranges: the
legged stance's ``beta4 = 40`` plus 30 deg of swing stays inside the joints' +-90 deg; Module
1's offsets from Table I's -90/90 (on the joint limits) to 30 deg inside them; and any phase.
``omega`` is by default not searched but fixed at 360 deg/s: two whole oscillations per 2 s
planner step, so that the oscillator phase at every step boundary is the same and a held
input repeats its step, which the motion model assumes (its contexts are stances, not
phases; a first run with ``omega`` searched in [90, 270] ended at 265-270 deg/s for every
input, 1.5 oscillations per step, whose held steps alternate between two lengths and misled
the model planner). 30 deg of swing at 360 deg/s commands at most 3.3 rad/s, under the
motors' top speed (5 rad/s). ``--omega 0`` searches it in [90, 270] (50 deg/s either side of
Table I's 140-220).

How an input is scored: it is rolled out for two planner steps (4 s) from each of several
start states of its stance (the robot settled, then walked for 4 s by a different seeded
Table I input of that stance: the stance's own settled gait), and its displacement in the
start state's frame is scored by the behaviour (forward: along the heading, less half the
sideways drift and 0.02 u per degree of turn; turns: degrees turned less one degree per u
moved; sideways: across the heading; ``low``: forward, less 20 u per u that its highest point
rises above the height limit). The fitness is the mean of the start states' scores and their
worst, so that one lucky start cannot carry it; a rollout that tips over, blows up or leaves
the bounds scores -1000.

An evolved input counts only if physics at 1/1200 s gives the same direction and at least 75%
of its displacement from the same start states (so that the optimiser cannot win by
exploiting solver error), and, for the straight behaviours, if it runs 20 s from every start
state without tipping. The optimiser's best candidates are tried in order of fitness until
one passes; a behaviour none of whose candidates pass is left out of the set and reported.

Every random choice comes from the seed; the result does not depend on the number of worker
processes (each rollout is deterministic and the optimiser sees the scores in order).
"""

from __future__ import annotations

import argparse
import json
import math
import multiprocessing as mp
import os
import sys
import time
from dataclasses import dataclass, field
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

import mtran

#: Table I's three stances (beta1-4), by name.
STANCES: Dict[str, Tuple[float, float, float, float]] = {
    "flat": (0.0, 0.0, 0.0, 0.0),
    "low_arch": (0.0, -5.0, -5.0, -5.0),
    "legged": (0.0, 10.0, 20.0, 40.0),
}

#: The behaviours; ``low`` only in the flat stance (the other two stand 1.8 u high at rest).
BEHAVIOURS: Tuple[str, ...] = (
    "forward",
    "backward",
    "turn_left",
    "turn_right",
    "sideways_left",
    "sideways_right",
    "low",
)

#: The searched parameters and their ranges (see the module's docs).
GENES: Tuple[Tuple[str, float, float], ...] = (
    ("alpha1", 0.0, 30.0),
    ("alpha2", 0.0, 30.0),
    ("alpha3", 0.0, 30.0),
    ("alpha4", 0.0, 30.0),
    ("alpha5", 0.0, 20.0),
    ("alpha6", 0.0, 20.0),
    ("beta5", -90.0, -60.0),
    ("beta6", 60.0, 90.0),
    ("phi1", -180.0, 180.0),
    ("phi2", -180.0, 180.0),
    ("phi3", -180.0, 180.0),
    ("phi4", -180.0, 180.0),
    ("phi5", -180.0, 180.0),
    ("omega", 90.0, 270.0),
)

#: The order of the 18 parameters in an input set file's row.
PARAM_NAMES: Tuple[str, ...] = tuple(
    [f"alpha{i}" for i in range(1, 7)] + [f"beta{i}" for i in range(1, 7)] + [f"phi{i}" for i in range(1, 6)] + ["omega"]
)

INVALID_SCORE = -1000.0
STEP_SECONDS = 2.0


@dataclass
class Settings:
    """What :func:`evolve` does; every field has a command-line option of the same name."""

    seed: int = 1
    #: Start states per stance.
    starts: int = 3
    #: Planner steps per scored rollout (2 s each).
    steps: int = 2
    #: CMA-ES generations per behaviour.
    generations: int = 30
    #: The oscillators' speed, deg/s, the same for every input (0: searched in [90, 270]).
    #: 360 is two whole oscillations per 2 s planner step, so the oscillator phase at every
    #: step boundary is the same and an input held for a second step repeats its first, as
    #: the motion model (whose contexts are stances, not phases) assumes.
    omega: float = 360.0
    #: CMA-ES population (0: CMA-ES's default, 4 + 3 ln n = 11 for 14 genes).
    popsize: int = 0
    #: CMA-ES initial step, as a fraction of each gene's range.
    sigma: float = 0.2
    #: The height limit of ``low``, u (fig12's bar has its underside at 1.74 u).
    low_height: float = 1.65
    #: The fine physics step of the check, s.
    fine_dt: float = 1.0 / 1200.0
    #: The share of the displacement the fine step must keep.
    fine_share: float = 0.75
    #: Seconds a straight input must run without tipping.
    tip_seconds: float = 20.0
    #: Worker processes (0: one per core).
    workers: int = 0
    #: The stances to evolve (default all three).
    stances: Tuple[str, ...] = tuple(STANCES)
    #: The behaviours to evolve (default all).
    behaviours: Tuple[str, ...] = BEHAVIOURS
    #: Candidates tried against the fine step, best first.
    candidates: int = 6
    #: Table I inputs surveyed per stance (0: all 720; fewer only to try the command quickly).
    survey: int = 0


# ---------------------------------------------------------------------------------------------
# Parameters


def params_from_genes(genes: Sequence[float], stance: str) -> "mtran.Params":
    """The input of `genes` (one value per :data:`GENES` entry, clipped to its range) in
    `stance`."""
    g = {name: min(max(float(v), lo), hi) for (name, lo, hi), v in zip(GENES, genes)}
    b = STANCES[stance]
    return mtran.Params(
        [g["alpha1"], g["alpha2"], g["alpha3"], g["alpha4"], g["alpha5"], g["alpha6"]],
        [b[0], b[1], b[2], b[3], g["beta5"], g["beta6"]],
        [g["phi1"], g["phi2"], g["phi3"], g["phi4"], g["phi5"]],
        g["omega"],
    )


def genes_from_params(p: "mtran.Params") -> List[float]:
    """The genes of an input (its beta1-4 dropped)."""
    d = dict(zip(("alpha1", "alpha2", "alpha3", "alpha4", "alpha5", "alpha6"), p.alpha))
    d.update(beta5=p.beta[4], beta6=p.beta[5], omega=p.omega)
    d.update(zip(("phi1", "phi2", "phi3", "phi4", "phi5"), p.phi))
    return [float(d[name]) for name, _, _ in GENES]


def _normalise(genes: Sequence[float]) -> List[float]:
    return [(v - lo) / (hi - lo) for (_, lo, hi), v in zip(GENES, genes)]


def _denormalise(x: Sequence[float]) -> List[float]:
    return [lo + min(max(float(v), 0.0), 1.0) * (hi - lo) for (_, lo, hi), v in zip(GENES, x)]


def stance_of(p: "mtran.Params") -> Optional[str]:
    """The name of the Table I stance of an input, if it has one."""
    for name, b in STANCES.items():
        if tuple(p.beta[:4]) == b:
            return name
    return None


# ---------------------------------------------------------------------------------------------
# Scoring


@dataclass
class Motion:
    """What a rollout did, in its start state's frame: u, u, degrees, u; valid or not."""

    dx: float
    dy: float
    turn: float
    max_height: float
    valid: bool

    def to_dict(self) -> Dict[str, Any]:
        return {"dx": self.dx, "dy": self.dy, "turn": self.turn, "max_height": self.max_height, "valid": self.valid}


def motion_of(start: Tuple[float, float, float], end: Tuple[float, float, float], max_height: float, valid: bool) -> Motion:
    """The motion from pose `start` to `end` ((x, y, degrees)) in `start`'s frame."""
    x0, y0, t0 = start
    x1, y1, t1 = end
    c, s = math.cos(math.radians(t0)), math.sin(math.radians(t0))
    ddx, ddy = x1 - x0, y1 - y0
    turn = (t1 - t0 + 180.0) % 360.0 - 180.0
    return Motion(c * ddx + s * ddy, -s * ddx + c * ddy, turn, max_height, valid)


def main_metric(behaviour: str, m: Motion) -> float:
    """The behaviour's own motion, signed so that more is better: u (straight and sideways) or
    degrees (turns)."""
    return {
        "forward": m.dx,
        "low": m.dx,
        "backward": -m.dx,
        "turn_left": m.turn,
        "turn_right": -m.turn,
        "sideways_left": m.dy,
        "sideways_right": -m.dy,
    }[behaviour]


def score(behaviour: str, m: Motion, low_height: float) -> float:
    """The score of one rollout for `behaviour` (see the module's docs)."""
    if not m.valid:
        return INVALID_SCORE
    main = main_metric(behaviour, m)
    if behaviour in ("forward", "backward", "low"):
        s = main - 0.5 * abs(m.dy) - 0.02 * abs(m.turn)
        if behaviour == "low":
            s -= 20.0 * max(0.0, m.max_height - low_height)
        return s
    if behaviour.startswith("turn"):
        return main - math.hypot(m.dx, m.dy)
    return main - 0.5 * abs(m.dx) - 0.02 * abs(m.turn)


def fitness(scores: Sequence[float]) -> float:
    """The mean of the start states' scores and their worst."""
    return 0.5 * (sum(scores) / len(scores) + min(scores))


# ---------------------------------------------------------------------------------------------
# Workers: one simulator per process and per physics step


_SIMS: Dict[float, "mtran.Simulator"] = {}
_STARTS: Dict[Tuple[float, str, int, int], List["mtran.State"]] = {}


def _config(dt: Optional[float]) -> Dict[str, Any]:
    cfg = mtran.default_config()
    if dt is not None and dt != cfg["dt"]:
        cfg["dt"] = dt
        # A fine step needs one stabilisation pass (the default's 0 is tuned for 1/150 s).
        cfg["stabilization_iterations"] = 1
    return cfg


def _sim(dt: Optional[float]) -> "mtran.Simulator":
    key = -1.0 if dt is None else dt
    if key not in _SIMS:
        _SIMS[key] = mtran.Simulator(mtran.Robot.nine_module(), config=_config(dt))
    return _SIMS[key]


def history_inputs(stance: str, count: int, seed: int) -> List[int]:
    """The Table I inputs (indices) whose 4 s walks make the start states of `stance`."""
    table = mtran.InputSet.table1()
    return [j for j in table.sample(len(table), seed) if stance_of(table[j]) == stance][:count]


def start_states(stance: str, count: int, seed: int, dt: Optional[float] = None) -> List["mtran.State"]:
    """The start states of `stance`: the settled robot after 4 s of each history input."""
    key = (-1.0 if dt is None else dt, stance, count, seed)
    if key not in _STARTS:
        sim = _sim(dt)
        table = mtran.InputSet.table1()
        settled = sim.settle()
        states = []
        for h in history_inputs(stance, count, seed):
            r = sim.rollout(settled, table[h], 4.0)
            if not r.valid:
                raise RuntimeError(f"history input {h} of stance {stance} is invalid: {r.invalid}")
            states.append(r.end)
        _STARTS[key] = states
    return _STARTS[key]


def _rollout(task: Tuple[str, int, int, "mtran.Params", int, float, Optional[float]]) -> Motion:
    """One scored rollout: (stance, start states, seed, input, which start state, seconds, dt)."""
    stance, starts, seed, p, k, seconds, dt = task
    sim = _sim(dt)
    state = start_states(stance, starts, seed, dt)[k]
    r = sim.rollout(state, p, seconds)
    return motion_of(sim.pose(state), r.final_pose, r.max_height, r.valid)


def _row(p: "mtran.Params") -> List[float]:
    return list(p.alpha) + list(p.beta) + list(p.phi) + [p.omega]


class Evaluator:
    """Rolls inputs out from the start states, in worker processes, results in order."""

    def __init__(self, settings: Settings):
        self.s = settings
        self.rollouts = 0
        workers = settings.workers or os.cpu_count() or 1
        self.pool = mp.get_context("spawn").Pool(workers) if workers > 1 else None

    def motions(
        self, stance: str, inputs: Sequence["mtran.Params"], seconds: float, dt: Optional[float] = None
    ) -> List[List[Motion]]:
        """Per input, its motion from each start state of `stance`."""
        n = self.s.starts
        tasks = [
            (stance, n, self.s.seed, p, k, seconds, dt) for p in inputs for k in range(n)
        ]
        self.rollouts += len(tasks)
        out = self.pool.map(_rollout, tasks, chunksize=1) if self.pool else [_rollout(t) for t in tasks]
        return [out[i * n : (i + 1) * n] for i in range(len(inputs))]

    def close(self) -> None:
        if self.pool:
            self.pool.close()
            self.pool.join()


# ---------------------------------------------------------------------------------------------
# The search


@dataclass
class Result:
    """One evolved behaviour of one stance."""

    stance: str
    behaviour: str
    params: Optional["mtran.Params"]
    fitness: float
    motion: List[Motion]
    fine_motion: List[Motion]
    tip_valid: Optional[bool]
    table1_best: int
    table1_motion: List[Motion]
    generations: int
    evaluations: int
    seconds: float
    passed: bool
    why: str = ""
    tried: int = 0

    def mean(self, behaviour_metric: Callable[[Motion], float], motions: List[Motion]) -> float:
        return sum(behaviour_metric(m) for m in motions) / max(len(motions), 1)

    def to_dict(self) -> Dict[str, Any]:
        metric = lambda m: main_metric(self.behaviour, m)  # noqa: E731
        d: Dict[str, Any] = {
            "stance": self.stance,
            "behaviour": self.behaviour,
            "params": None if self.params is None else self.params.to_dict(),
            "fitness": self.fitness,
            "main_per_step": self.mean(metric, self.motion) / 2.0 if self.motion else None,
            "fine_main_per_step": self.mean(metric, self.fine_motion) / 2.0 if self.fine_motion else None,
            "table1_best": self.table1_best,
            "table1_main_per_step": self.mean(metric, self.table1_motion) / 2.0 if self.table1_motion else None,
            "motion": [m.to_dict() for m in self.motion],
            "fine_motion": [m.to_dict() for m in self.fine_motion],
            "table1_motion": [m.to_dict() for m in self.table1_motion],
            "tip_valid_20s": self.tip_valid,
            "generations": self.generations,
            "evaluations": self.evaluations,
            "seconds": self.seconds,
            "passed": self.passed,
            "why": self.why,
            "candidates_tried": self.tried,
        }
        return d


def survey_table1(ev: Evaluator, stance: str, seconds: float) -> Tuple[List[int], List[List[Motion]]]:
    """Every Table I input of `stance` (or a seeded sample of ``settings.survey`` of them),
    rolled out from the stance's start states."""
    table = mtran.InputSet.table1()
    members = [i for i in range(len(table)) if stance_of(table[i]) == stance]
    if 0 < ev.s.survey < len(members):
        order = table.sample(len(table), ev.s.seed + 1)
        members = sorted([i for i in order if i in set(members)][: ev.s.survey])
    return members, ev.motions(stance, [table[i] for i in members], seconds)


def _check(ev: Evaluator, s: Settings, stance: str, behaviour: str, p: "mtran.Params", coarse: List[Motion]) -> Tuple[bool, str, List[Motion], Optional[bool]]:
    """The fine-step and the 20 s checks of one candidate."""
    seconds = s.steps * STEP_SECONDS
    fine = ev.motions(stance, [p], seconds, s.fine_dt)[0]
    c = sum(main_metric(behaviour, m) for m in coarse) / len(coarse)
    f = sum(main_metric(behaviour, m) for m in fine) / len(fine)
    if not all(m.valid for m in fine):
        return False, "invalid at the fine step", fine, None
    if c <= 0 or f < s.fine_share * c:
        return False, f"the fine step keeps {f:.3g} of {c:.3g}", fine, None
    if behaviour == "low" and max(m.max_height for m in fine) > s.low_height + 0.05:
        return False, "too high at the fine step", fine, None
    tip: Optional[bool] = None
    if behaviour in ("forward", "backward", "low"):
        long = ev.motions(stance, [p], s.tip_seconds)[0]
        tip = all(m.valid for m in long)
        if not tip:
            return False, f"tips over within {s.tip_seconds:g} s", fine, tip
    return True, "", fine, tip


def evolve_one(ev: Evaluator, s: Settings, stance: str, behaviour: str, index: int, survey: Tuple[List[int], List[List[Motion]]], log: Callable[[str], None]) -> Result:
    """CMA-ES for one behaviour of one stance, warm-started from Table I's best."""
    import cma  # the optimiser (PyPI `cma`)

    t0 = time.time()
    table = mtran.InputSet.table1()
    members, motions = survey
    seconds = s.steps * STEP_SECONDS
    # Table I's best by the behaviour's own motion (the comparison) and by its score (the start).
    by_main = max(range(len(members)), key=lambda i: sum(main_metric(behaviour, m) for m in motions[i]))
    if behaviour == "low":
        ok = [i for i in range(len(members)) if max(m.max_height for m in motions[i]) <= s.low_height]
        by_main = max(ok, key=lambda i: sum(m.dx for m in motions[i])) if ok else by_main
    by_fit = max(range(len(members)), key=lambda i: fitness([score(behaviour, m, s.low_height) for m in motions[i]]))
    fixed = s.omega > 0
    # With omega fixed, CMA-ES searches the other genes (omega is the last).
    x0 = _normalise(genes_from_params(table[members[by_fit]]))
    if fixed:
        x0 = x0[:-1]

    def to_params(x: Sequence[float]) -> "mtran.Params":
        p = params_from_genes(_denormalise(list(x) + ([0.0] if fixed else [])), stance)
        return p.with_value("omega", s.omega) if fixed else p

    opts = {
        "seed": s.seed * 1000 + index + 1,
        "bounds": [0.0, 1.0],
        "maxiter": s.generations,
        "verbose": -9,
        "tolfun": 1e-4,
    }
    if s.popsize:
        opts["popsize"] = s.popsize
    es = cma.CMAEvolutionStrategy(x0, s.sigma, opts)
    seen: List[Tuple[float, List[float], List[Motion]]] = []
    evaluations = 0
    while not es.stop():
        xs = es.ask()
        inputs = [to_params(x) for x in xs]
        ms = ev.motions(stance, inputs, seconds)
        fits = [fitness([score(behaviour, m, s.low_height) for m in mm]) for mm in ms]
        evaluations += len(xs)
        es.tell(xs, [-f for f in fits])
        seen.extend(zip(fits, [list(x) for x in xs], ms))
    log(f"  {stance:8} {behaviour:14} {es.countiter:3} generations, best fitness {max(f for f, _, _ in seen):.3f}")
    # The Table I start itself competes (when omega is searched, so that it is the Table I
    # input), so the evolved input is never worse than it.
    if not fixed:
        seen.append((fitness([score(behaviour, m, s.low_height) for m in motions[by_fit]]), x0, motions[by_fit]))
    seen.sort(key=lambda t: -t[0])
    tried = 0
    for fit, x, ms in seen[: s.candidates]:
        tried += 1
        p = to_params(x)
        if fit <= INVALID_SCORE / 2:
            break
        ok, why, fine, tip = _check(ev, s, stance, behaviour, p, ms)
        if ok:
            return Result(stance, behaviour, p, fit, ms, fine, tip, members[by_main], motions[by_main], es.countiter, evaluations, time.time() - t0, True, "", tried)
        log(f"    candidate {tried} refused: {why}")
    return Result(stance, behaviour, None, seen[0][0], seen[0][2], [], None, members[by_main], motions[by_main], es.countiter, evaluations, time.time() - t0, False, "no candidate passed the fine-step and 20 s checks", tried)


def evolve(settings: Settings = Settings(), log: Callable[[str], None] = lambda m: print(m, file=sys.stderr)) -> Dict[str, Any]:
    """Evolves every (stance, behaviour) of `settings`; returns the report (a dict: the
    settings, one entry per behaviour, the input set's RON text, counts and timings)."""
    for st in settings.stances:
        if st not in STANCES:
            raise ValueError(f"unknown stance {st!r}; the stances are {', '.join(STANCES)}")
    for b in settings.behaviours:
        if b not in BEHAVIOURS:
            raise ValueError(f"unknown behaviour {b!r}; the behaviours are {', '.join(BEHAVIOURS)}")
    for name, v, lo in (
        ("starts", settings.starts, 1),
        ("steps", settings.steps, 1),
        ("generations", settings.generations, 1),
        ("candidates", settings.candidates, 1),
        ("survey", settings.survey, 0),
        ("workers", settings.workers, 0),
    ):
        if v < lo:
            raise ValueError(f"{name} = {v}: must be at least {lo}")
    if settings.omega != 0 and not (0 < settings.omega <= 720):
        raise ValueError(f"omega = {settings.omega}: must be 0 (searched) or in (0, 720] deg/s")
    for name, x, lo, hi in (
        ("sigma", settings.sigma, 0.0, 1.0),
        ("fine_share", settings.fine_share, 0.0, 1.0),
        ("fine_dt", settings.fine_dt, 1e-5, 0.05),
        ("low_height", settings.low_height, 0.5, 10.0),
        ("tip_seconds", settings.tip_seconds, 0.0, 600.0),
    ):
        if not (lo < x <= hi):
            raise ValueError(f"{name} = {x}: must be in ({lo:g}, {hi:g}]")
    t0 = time.time()
    ev = Evaluator(settings)
    results: List[Result] = []
    survey_seconds = 0.0
    try:
        index = 0
        for stance in settings.stances:
            ts = time.time()
            log(f"{stance}: surveying Table I from {settings.starts} start states")
            survey = survey_table1(ev, stance, settings.steps * STEP_SECONDS)
            survey_seconds += time.time() - ts
            for behaviour in settings.behaviours:
                index += 1
                if behaviour == "low" and stance != "flat":
                    continue
                results.append(evolve_one(ev, settings, stance, behaviour, index, survey, log))
    finally:
        ev.close()
    kept = [r for r in results if r.passed and r.params is not None]
    return {
        "settings": {k: (list(v) if isinstance(v, tuple) else v) for k, v in settings.__dict__.items()},
        "results": [r.to_dict() for r in results],
        "input_set": to_ron([(f"{r.stance} {r.behaviour}", r.params) for r in kept if r.params], settings),
        "inputs": [f"{r.stance} {r.behaviour}" for r in kept],
        "rollouts": ev.rollouts,
        "survey_seconds": survey_seconds,
        "seconds": time.time() - t0,
    }


def to_ron(inputs: Sequence[Tuple[str, "mtran.Params"]], settings: Settings) -> str:
    """Named inputs as an input set file (the format of ``inputs/table1.ron``): one
    alternative per input, in order, each axis named after its input."""

    def num(v: float) -> str:
        r = round(v, 3)
        return f"{r:g}" if r != int(r) else f"{int(r)}"

    lines = [
        "// The evolved input set of the nine-module robot: one input per Table I stance and behaviour,",
        "// found by CMA-ES over the oscillator parameters (`python -m mtran.evolve`, seed "
        f"{settings.seed}, {settings.generations} generations, omega {settings.omega:g},",
        f"// {settings.starts} start states per stance; BENCHMARKS.md compares it with Table I). Degrees and",
        "// degrees per second. Input N of the set is the Nth alternative:",
    ]
    lines += [f"//   {k}: {name}" for k, (name, _) in enumerate(inputs)]
    lines += ["InputSet(", "    axes: [", '        (name: "evolved", choices: Union([']
    params = ", ".join(f'"{n}"' for n in PARAM_NAMES)
    for name, p in inputs:
        row = ", ".join(num(v) for v in _row(p))
        lines.append(f'            (axes: [(name: "{name}", choices: Tied(params: [{params}], values: [[{row}]]))]),')
    lines += ["        ])),", "    ],", ")", ""]
    return "\n".join(lines)


def markdown(report: Dict[str, Any]) -> str:
    """The report as a Markdown table: per stance and behaviour, the evolved input's motion
    per 2 s step (mean over the start states) against Table I's best of the same stance from
    the same start states, the ratio, the fine step's share and the checks."""
    rows = [
        "| stance | behaviour | evolved, per 2 s step | Table I best (index), per step | ratio | at 1/1200 s | highest point, u | 20 s without tipping | counts |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in report["results"]:
        unit = " deg" if r["behaviour"].startswith("turn") else " u"
        ev = r["main_per_step"]
        t1 = r["table1_main_per_step"]
        ratio = f"{ev / t1:.2f}x" if ev is not None and t1 and t1 > 0 else "-"
        fine = f"{r['fine_main_per_step'] / ev:.0%}" if r["fine_main_per_step"] is not None and ev else "-"
        height = max(m["max_height"] for m in r["motion"]) if r["motion"] else float("nan")
        tip = {None: "-", True: "yes", False: "no"}[r["tip_valid_20s"]]
        status = "yes" if r["passed"] else f"no: {r['why']}"
        rows.append(
            f"| {r['stance']} | {r['behaviour']} | {ev:+.2f}{unit} | {t1:+.2f}{unit} ({r['table1_best']}) | {ratio} | {fine} | {height:.2f} | {tip} | {status} |"
        )
    return "\n".join(rows) + "\n"


def _parse(argv: Optional[Sequence[str]]) -> Tuple[argparse.Namespace, Settings]:
    d = Settings()
    ap = argparse.ArgumentParser(prog="python -m mtran.evolve", description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default="evolved.ron", help="the input set file to write (default evolved.ron)")
    ap.add_argument("--report", default=None, help="a JSON report of every behaviour (default: none)")
    ap.add_argument("--markdown", default=None, help="the comparison with Table I as a Markdown table (default: none)")
    for name, value in d.__dict__.items():
        if isinstance(value, tuple):
            ap.add_argument(f"--{name.replace('_', '-')}", default=",".join(value), help=f"comma-separated (default {','.join(value)})")
        else:
            ap.add_argument(f"--{name.replace('_', '-')}", type=type(value), default=value, help=f"default {value:g}" if isinstance(value, float) else f"default {value}")
    a = ap.parse_args(argv)
    kw = {}
    for name, value in d.__dict__.items():
        v = getattr(a, name)
        kw[name] = tuple(x for x in v.split(",") if x) if isinstance(value, tuple) else v
    return a, Settings(**kw)


def main(argv: Optional[Sequence[str]] = None) -> int:
    """The command: exit 0 when the set is written, 2 on bad settings."""
    args, settings = _parse(argv)
    try:
        report = evolve(settings)
    except ValueError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    with open(args.out, "w") as f:
        f.write(report["input_set"])
    if args.report:
        with open(args.report, "w") as f:
            json.dump({k: v for k, v in report.items() if k != "input_set"}, f, indent=1)
    if args.markdown:
        with open(args.markdown, "w") as f:
            f.write(markdown(report))
    print(
        f"{len(report['inputs'])} inputs written to {args.out}; {report['rollouts']} rollouts in {report['seconds']:.0f} s",
        file=sys.stderr,
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
