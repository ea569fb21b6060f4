"""The weighted-QP whole-body controller of thesis chapter 4.

Layout, one concept per module: :mod:`~footfall.wbc.contacts` (sole contacts as force
generators, 4.1–4.4, and their stance rows), :mod:`~footfall.wbc.dynamics` (4.5–4.7),
:mod:`~footfall.wbc.tasks` (one file per task kind, d = D u of 4.8),
:mod:`~footfall.wbc.qp` (the problem 4.29–4.31), :mod:`~footfall.wbc.solvers` (backends
by name), :mod:`~footfall.wbc.controller` (stacks a list of tasks over a set of contacts
and solves) and :mod:`~footfall.wbc.standard` (a robot's standard tasks from its gains).
"""

from __future__ import annotations

from footfall._build import require_current_core
from footfall.wbc.contacts import ContactMaps, SoleContact, contact_maps, pyramid_edges
from footfall.wbc.controller import WbcGains, WbcProblem, WbcResult, WholeBodyController
from footfall.wbc.dynamics import InputDynamics, input_dynamics
from footfall.wbc.qp import QpProblem, assemble
from footfall.wbc.solvers import (
    QpSolution,
    QpSolver,
    SolveStatus,
    available_solvers,
    get_solver,
)
from footfall.wbc.standard import StandardWbc, hold_standing, sole_contacts, standard_controller
from footfall.wbc.tasks import (
    ComWrenchTask,
    FrameAxes,
    FrameReference,
    FrameTask,
    PostureTask,
    Task,
    TaskContext,
    TaskRows,
    acceleration_rows,
    joint_acceleration_rows,
)

require_current_core()

__all__ = [
    "ComWrenchTask",
    "ContactMaps",
    "FrameAxes",
    "FrameReference",
    "FrameTask",
    "InputDynamics",
    "PostureTask",
    "QpProblem",
    "QpSolution",
    "QpSolver",
    "SoleContact",
    "SolveStatus",
    "StandardWbc",
    "Task",
    "TaskContext",
    "TaskRows",
    "WbcGains",
    "WbcProblem",
    "WbcResult",
    "WholeBodyController",
    "acceleration_rows",
    "assemble",
    "available_solvers",
    "contact_maps",
    "get_solver",
    "hold_standing",
    "input_dynamics",
    "joint_acceleration_rows",
    "pyramid_edges",
    "sole_contacts",
    "standard_controller",
]
