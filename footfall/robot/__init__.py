"""Robot descriptions (data) and the controller's Pinocchio model."""

from __future__ import annotations

from footfall.robot.description import (
    G1,
    ROBOTS,
    TALOS,
    FootDescription,
    RobotDescription,
    SoleRectangle,
    get_robot,
    robots_directory,
)
from footfall.robot.model import RobotModel, dynamics_urdf, sole_frame_name

__all__ = [
    "G1",
    "ROBOTS",
    "TALOS",
    "FootDescription",
    "RobotDescription",
    "RobotModel",
    "SoleRectangle",
    "dynamics_urdf",
    "get_robot",
    "robots_directory",
    "sole_frame_name",
]
