"""mtran: plan dynamic behaviours of M-TRAN modular robots.

The robot is simulated in Rapier and driven by a network of phase-synchronised oscillators.
By default ``plan`` searches a motion model learned from the physics (weighted A* over the
model's steps) and executes every step of the path in physics before it joins, repairing
where the physics leaves the plan; ``plan(scenario, kind="Rrt")`` runs the paper's
kinodynamic RRT instead. Every planner parameter is a keyword argument of ``plan``
(``planner_params()`` lists them with their sections, defaults and ranges).

>>> import mtran
>>> sim = mtran.Simulator(mtran.Robot.nine_module())
>>> start = sim.settle()
>>> r = sim.rollout(start, mtran.Params.preset("fig5"), 2.0)
>>> r.pose.shape[1]
3

Everything lives in the native module ``mtran._mtran``; this package re-exports it.
"""

from . import _mtran
from ._mtran import *  # noqa: F401,F403  (the native module's __all__ lists every class)

from ._bench import bench  # noqa: E402
from ._learn import learn  # noqa: E402

__all__ = list(_mtran.__all__) + ["bench", "learn"]
