"""mtran: plan dynamic behaviours of M-TRAN modular robots.

The robot is simulated in Rapier, driven by a network of phase-synchronised oscillators, and
a kinodynamic RRT searches the oscillator parameters for a path to a goal.

>>> import mtran
>>> sim = mtran.Simulator(mtran.Robot.nine_module())
>>> start = sim.settle()
>>> r = sim.rollout(start, mtran.Params.preset("fig5"), 2.0)
>>> r.pose.shape[1]
3

Everything lives in the native module ``mtran._mtran``; this package re-exports it.
"""

from ._mtran import (
    InputSet,
    InputSetError,
    MtranError,
    NetworkError,
    Obstacle,
    ParamError,
    Params,
    PlanResult,
    Replay,
    Robot,
    RobotError,
    Rollout,
    Scenario,
    ScenarioError,
    SimError,
    Simulator,
    State,
    Tree,
    __version__,
    plan,
)

__all__ = [
    "InputSet",
    "InputSetError",
    "MtranError",
    "NetworkError",
    "Obstacle",
    "ParamError",
    "Params",
    "PlanResult",
    "Replay",
    "Robot",
    "RobotError",
    "Rollout",
    "Scenario",
    "ScenarioError",
    "SimError",
    "Simulator",
    "State",
    "Tree",
    "__version__",
    "plan",
]
