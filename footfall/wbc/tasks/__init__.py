"""Whole-body tasks, one file per kind (thesis Sec. 4.2).

:mod:`~footfall.wbc.tasks.base` holds the protocol (:class:`Task`, :class:`TaskRows`,
:class:`TaskContext`) and the row helpers; a new kind is a :class:`Task` subclass with a
``rows`` method, needing no change to the controller.
"""

from __future__ import annotations

from footfall.wbc.tasks.base import (
    Task,
    TaskContext,
    TaskRows,
    acceleration_rows,
    joint_acceleration_rows,
    task_weights,
)
from footfall.wbc.tasks.com_wrench import ComWrenchTask
from footfall.wbc.tasks.frame import FrameAxes, FrameReference, FrameTask
from footfall.wbc.tasks.posture import PostureTask

__all__ = [
    "ComWrenchTask",
    "FrameAxes",
    "FrameReference",
    "FrameTask",
    "PostureTask",
    "Task",
    "TaskContext",
    "TaskRows",
    "acceleration_rows",
    "joint_acceleration_rows",
    "task_weights",
]
