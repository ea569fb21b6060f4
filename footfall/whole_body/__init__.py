"""The whole-body layer: any reduced-model controller embedded in the whole-body QP.

- :mod:`~footfall.whole_body.command`: the per-tick :class:`BodyCommand` and the
  :class:`ReducedController` protocol;
- :mod:`~footfall.whole_body.embedding`: :class:`WholeBodyEmbedding`, which maps a command
  onto a robot (feet to sole frames, swings, torso heading, frame targets) and solves the
  whole-body QP;
- :mod:`~footfall.whole_body.swing`: swing-foot trajectories (4.14)–(4.17);
- adapters: :mod:`~footfall.whole_body.walking` (DCM walking),
  :mod:`~footfall.whole_body.balance` (standing balance) and
  :mod:`~footfall.whole_body.running` (BID running), and
  :mod:`~footfall.whole_body.transition` (walk, then run).
"""

from __future__ import annotations

from footfall.whole_body.balance import (
    BalanceController,
    BalanceReference,
    BalanceScript,
    com_sine,
    foot_lifts,
)
from footfall.whole_body.command import (
    BodyCommand,
    FootMeasurement,
    ReducedController,
    SwingGoal,
)
from footfall.whole_body.embedding import BodyTick, WholeBodyEmbedding
from footfall.whole_body.running import (
    RunningAdapter,
    start_running,
    straight_leg_com_height,
)
from footfall.whole_body.swing import SwingReference, SwingTrajectory, heading, yaw_quaternion
from footfall.whole_body.transition import RunnerFactory, WalkToRunAdapter
from footfall.whole_body.walking import WalkingAdapter, mean_yaw, walking_embedding

__all__ = [
    "BalanceController",
    "BalanceReference",
    "BalanceScript",
    "BodyCommand",
    "BodyTick",
    "FootMeasurement",
    "ReducedController",
    "RunnerFactory",
    "RunningAdapter",
    "SwingGoal",
    "SwingReference",
    "SwingTrajectory",
    "WalkToRunAdapter",
    "WalkingAdapter",
    "WholeBodyEmbedding",
    "com_sine",
    "foot_lifts",
    "heading",
    "mean_yaw",
    "start_running",
    "straight_leg_com_height",
    "walking_embedding",
    "yaw_quaternion",
]
