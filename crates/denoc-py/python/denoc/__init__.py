"""denoc: dynamics of serial robot manipulators by the DeNOC formulation.

Load an arm, compute its dynamics on one state or many (NumPy in and out), analyse which
elements of its generalized inertia matrix (GIM) vary with the configuration, and redesign it
for a constant, decoupled GIM::

    import denoc, numpy as np
    arm = denoc.load("ur5")
    M = arm.gim(np.zeros(6))                      # (6, 6)
    tau = arm.inverse_dynamics(q, qd, qdd)        # also rnea, aba, crba, nle

Guide: docs/python.md of the repository.
"""

import collections.abc as _collections_abc

from . import errors as _errors
from ._analysis import Condition, Conditions
from ._denoc import (
    Analysis,
    Design,
    Element,
    Robot,
    Simulation,
    __version__,
    analyze,
    bundled_models,
    check,
    load,
    loads,
    report,
    simplify,
    simulate,
)
from ._design import Alternative, Reason
from ._problem import Problem
from .errors import *  # noqa: F401,F403 (every exception class, listed in errors.__all__)

__all__ = [
    "Robot",
    "load",
    "loads",
    "check",
    "bundled_models",
    "simulate",
    "Simulation",
    "Problem",
    "analyze",
    "Analysis",
    "Element",
    "Conditions",
    "Condition",
    "simplify",
    "Design",
    "Reason",
    "Alternative",
    "report",
    "__version__",
]
__all__ += _errors.__all__

_collections_abc.Mapping.register(Simulation)  # run["q"], keys(), items(), ...
