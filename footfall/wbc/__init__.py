"""The weighted-QP whole-body controller of thesis chapter 4."""

from __future__ import annotations

from footfall.wbc.contacts import ContactMaps, SoleContact, contact_maps, pyramid_edges
from footfall.wbc.controller import (
    FootTarget,
    WbcGains,
    WbcReferences,
    WbcResult,
    WholeBodyController,
)
from footfall.wbc.dynamics import InputDynamics, input_dynamics
from footfall.wbc.qp import QpProblem, QpSolution, QpSolver, assemble
from footfall.wbc.tasks import Task, acceleration_task, com_wrench_task, joint_acceleration_task

__all__ = [
    "ContactMaps",
    "FootTarget",
    "InputDynamics",
    "QpProblem",
    "QpSolution",
    "QpSolver",
    "SoleContact",
    "Task",
    "WbcGains",
    "WbcReferences",
    "WbcResult",
    "WholeBodyController",
    "acceleration_task",
    "assemble",
    "com_wrench_task",
    "contact_maps",
    "input_dynamics",
    "joint_acceleration_task",
    "pyramid_edges",
]
