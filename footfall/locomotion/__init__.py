"""Whole-body locomotion: the reduced-model controllers embedded in the whole-body QP."""

from __future__ import annotations

from footfall.locomotion.swing import SwingReference, SwingTrajectory, heading, yaw_quaternion
from footfall.locomotion.walker import WalkerTick, WholeBodyWalker

__all__ = [
    "SwingReference",
    "SwingTrajectory",
    "WalkerTick",
    "WholeBodyWalker",
    "heading",
    "yaw_quaternion",
]
