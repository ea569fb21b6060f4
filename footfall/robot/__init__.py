"""Robot descriptions (data) and the controller's Pinocchio model."""

from __future__ import annotations

from footfall._build import require_current_core
from footfall.robot.description import (
    G1,
    ROBOTS,
    TALOS,
    FootDescription,
    RobotDescription,
    SoleRectangle,
    get_robot,
    load_description,
    robot_file,
    robots_directory,
)
from footfall.robot.inertia import InertiaRepair, inertia_problems, repair_inertias
from footfall.robot.model import RobotModel, sole_frame_name
from footfall.robot.summary import RobotSummary, robot_summaries, summarize
from footfall.robot.urdf import DynamicsUrdf, dynamics_urdf

require_current_core()  # the model's algorithms run there

__all__ = [
    "G1",
    "ROBOTS",
    "TALOS",
    "DynamicsUrdf",
    "FootDescription",
    "InertiaRepair",
    "RobotDescription",
    "RobotModel",
    "RobotSummary",
    "SoleRectangle",
    "dynamics_urdf",
    "get_robot",
    "inertia_problems",
    "load_description",
    "repair_inertias",
    "robot_file",
    "robot_summaries",
    "robots_directory",
    "sole_frame_name",
    "summarize",
]
