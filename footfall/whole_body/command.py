"""What a reduced-model controller asks of the whole body, one tick.

A reduced-model controller (DCM walking, standing balance, BID running) stays robot-free:
it knows the CoM, the feet by :class:`~footfall.footsteps.Side` and the ground, never a
joint. Each tick it returns one :class:`BodyCommand`; the embedding
(:class:`~footfall.whole_body.WholeBodyEmbedding`) maps it onto the robot. The
:class:`ReducedController` protocol is all the embedding knows of it, so a new gait is an
adapter of its own controller to this protocol, in a file of its own:

- walking (:mod:`~footfall.whole_body.walking`): support from the footstep plan, one swing
  goal per swinging foot, the torso heading of each step;
- balance (:mod:`~footfall.whole_body.balance`): a CoM force law, a scripted stance and
  frame targets (a lifted foot, a hand);
- running: no stance in flight and a swing goal for both feet, the same fields.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Protocol

import numpy.typing as npt

from footfall._typing import FloatArray
from footfall.centroidal import CentroidalCommand, ComState
from footfall.footsteps import Side
from footfall.wbc import FrameReference


@dataclass(frozen=True)
class SwingGoal:
    """Where and when a swinging foot should land.

    Attributes
    ----------
    target
        Touchdown position of the sole origin (world) [m], shape (3,); it may move from
        tick to tick (step adjustment), the swing follows until it freezes.
    yaw
        Touchdown yaw of the sole [rad].
    touchdown_time
        [s].
    step
        Identifies the footstep: a new value starts a new swing (from where the foot is).
    report_frozen
        Call :meth:`ReducedController.swing_target_frozen` each tick once the swing can no
        longer follow a moving target.
    touchdown_speed
        Downward speed [m/s] of the sole at the touchdown time, and on after it until the
        foot meets the ground (0: it lands at rest on the target).
    max_acceleration
        Bound [m/s²] on the horizontal acceleration that a move of the target may ask of
        the swing (:meth:`~footfall.whole_body.SwingTrajectory.retarget`): beyond it the
        foot lands part-way; infinite: the swing follows any move.
    """

    target: FloatArray
    yaw: float
    touchdown_time: float
    step: int
    report_frozen: bool = False
    touchdown_speed: float = 0.0
    max_acceleration: float = math.inf


@dataclass(frozen=True)
class FootMeasurement:
    """What the robot senses of one foot.

    Attributes
    ----------
    position
        The sole origin (world) [m], shape (3,).
    yaw
        The sole's heading [rad].
    force
        The ground's force on the foot in the last step (world axes) [N], shape (3,).
    """

    position: FloatArray
    yaw: float
    force: FloatArray


@dataclass(frozen=True)
class BodyCommand:
    """One tick's command of a reduced-model controller.

    Attributes
    ----------
    external_force
        F_ext,des [N] on the CoM, shape (3,): the sum of the contact forces.
    stance
        Feet in contact.
    swing
        Per swinging foot, its goal; a foot neither standing nor swinging is left free.
    frame_targets
        Direct references of frames by name (a hand, a foot lifted by a script, the torso).
    heading
        Torso yaw [rad] to turn to over a swing that starts now; None: keep the torso's
        reference.
    force_estimate
        The reduced controller's estimate F̂ [N] of the unknown force on the CoM, shape (3,),
        which ``external_force`` already leaves to it (5.86): the whole-body model adds its
        vertical part to its equations of motion, so that the joints carry it too (a
        heavier robot's missing weight; :func:`~footfall.whole_body.embedding.missing_weight`);
        None: no estimate.
    centroidal
        The reduced controller's own command (footholds, phase, diagnostics), for logs.
    """

    external_force: FloatArray
    stance: tuple[Side, ...]
    centroidal: CentroidalCommand
    swing: dict[Side, SwingGoal] = field(default_factory=dict)
    frame_targets: dict[str, FrameReference] = field(default_factory=dict)
    heading: float | None = None
    force_estimate: FloatArray | None = None


class ReducedController(Protocol):
    """A robot-free controller the whole-body embedding can drive.

    Attributes
    ----------
    initial_heading
        The torso yaw [rad] to hold until the first heading, or None: hold the torso's
        orientation at the start.
    """

    initial_heading: float | None

    def update(
        self,
        t: float,
        com: ComState,
        applied_force: npt.ArrayLike | None,
        feet: Mapping[Side, FootMeasurement] | None = None,
    ) -> BodyCommand:
        """Return the command at time ``t`` [s] for the measured CoM state.

        ``applied_force`` [N] is the contact force applied since the last update (measured,
        or what the whole body commanded), None before any; ``feet``, where force sensors
        measure them, each foot's sole and the ground's force on it.
        """
        ...

    def swing_target_frozen(self, side: Side, position: FloatArray) -> None:
        """Learn that the swing of ``side`` lands at ``position`` [m], whatever the target does."""
        ...
