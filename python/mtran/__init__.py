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

from . import _mtran
from ._mtran import *  # noqa: F401,F403  (the native module's __all__ lists every class)

from ._bench import bench  # noqa: E402

__all__ = list(_mtran.__all__) + ["bench"]
