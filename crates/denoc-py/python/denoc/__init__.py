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

from ._denoc import Robot, __version__, _unpickle_robot, bundled_models, check, load, loads
from ._denoc import Simulation, _unpickle_simulation, simulate
from ._analysis import Condition, Conditions
from ._denoc import Analysis, Element, analyze
from ._problem import Problem

import collections.abc as _collections_abc
from ._denoc import Design, _unpickle_design, report, simplify
from ._design import Alternative, Reason
from .errors import (
    BranchingTreeError,
    ConflictError,
    DegreeError,
    Error,
    FileError,
    InputError,
    ModelError,
    NotPhysicalError,
    OptionError,
    OutOfRangeError,
    OutputError,
    SimulationError,
    SingularInertiaError,
    TooLargeError,
    UnknownModelError,
    UnknownSymbolError,
)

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
    "Error",
    "ModelError",
    "UnknownModelError",
    "BranchingTreeError",
    "FileError",
    "OutputError",
    "InputError",
    "OptionError",
    "UnknownSymbolError",
    "OutOfRangeError",
    "ConflictError",
    "TooLargeError",
    "SingularInertiaError",
    "NotPhysicalError",
    "DegreeError",
    "SimulationError",
    "__version__",
]

_collections_abc.Mapping.register(Simulation)  # run["q"], keys(), items(), ...
