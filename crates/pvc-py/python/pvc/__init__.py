"""pvc: minimum-time path following for industrial robots.

Offline, :func:`solve` computes the fastest admissible speed profile along a fixed joint-space
path (a convex optimisation, Verscheure et al. 2009). Online, :class:`Pvc` — the Path Velocity
Controller — tracks that profile at a fixed sample time, slowing down along the path instead of
leaving it when the robot cannot keep up; :func:`simulate` runs it in closed loop with the
thesis's controller and plant.

Units are SI and radians throughout: joint positions in rad, the path parameter ``s``
dimensionless, ``s_dot`` in 1/s, ``s_ddot`` in 1/s², times in s. Arrays are numpy float64;
integer arrays and lists are converted, anything else raises :class:`InputError`.

Every error is a :class:`PvcError` (a subclass of ``ValueError``)::

    PvcError
    ├── InputError        wrong type, dtype, shape or value of an argument
    ├── PathError         a path could not be built
    ├── ModelError        a model or limit with bad parameters
    ├── SolveError        the solve failed
    │   └── InfeasibleError   no admissible profile (where and which joint)
    ├── ControllerError   PVC / controller / plant / closed-loop settings
    ├── LogError          writing an MCAP log failed
    └── InternalError     a bug in pvc (please report)

Minimal use::

    import numpy as np, pvc
    path = pvc.Line([0.0, 0.0], [4.0, 1.0])
    model = pvc.LinearDynamics(M=[1.0, 1.5], D=[0.5, 0.3], tau_min=-1.0, tau_max=1.0)
    result = pvc.solve(path, model, intervals=1000)
    print(result.T, result.status)
"""
from pvc import _pvc
from pvc._pvc import *  # noqa: F401,F403
from pvc._pvc import __version__

__all__ = [name for name in dir(_pvc) if not name.startswith("_")] + ["__version__"]
