"""BID running as a reduced controller of the whole-body embedding (thesis Sec. 6.8).

:class:`RunningAdapter` turns the BID runner's (:mod:`footfall.running`) commands into
:class:`~footfall.whole_body.BodyCommand`: in stance, the stance force (6.45) as F_ext,des
on the one foot that stands; in flight, no contact (the CoM falls freely whatever the legs
do) and both feet swing to their footholds. The foot that lands next aims at the BID
target (6.42) at the previewed touch-down time; the foot that took off last aims at the
foothold after it, one stance and one flight later; in stance the swinging foot aims at
the next foothold, at the time the preview from the predicted take-off (6.43) gives.

The touch-down is sensed, not assumed: the stance begins at the first tick the ground
pushes on the landing foot (its measured contact force above a share of the robot's
weight; the foot that took off may brush the ground early in the flight) while the CoM
falls, on the foot where it is measured to stand, and the stance plan is frozen from the
state of that tick, so a touch-down earlier, later or elsewhere than previewed does not
upset it (Sec. 6.4: every stance is planned from its actual touch-down state). The
landing swing ends at the previewed touch-down time coming down at ``touchdown_speed`` and
goes on down after it: a foot that arrived at rest would spend its last centimetres
creeping (a swing's end is flat) and touch the ground early, or hover above it when the
CoM comes down late.

In stance the force is the part of (6.45) along the leg, from the point foot to the CoM
(6.46): a force beside the CoM would turn the body, and the whole-body QP, unable to move
the CoP off the sole, would trade the angular momentum task for it.

The runner's point foot is the ankle, not the sole's centre: BID's force points from the
foothold to the CoM (Sec. 6.4.2), so a foothold under the ankle joint asks the least ankle
torque of the stance foot (G1's ankles hold 35 N m, its sole centre lies 3.5 cm ahead of
them). Each sole target is its foothold moved by ``sole_offset``, the sole centre's place
in the foot frame, turned by the foothold's heading.

Impacts: the BID force is zero at touch-down and take-off (6.9), so the commanded
contact force rises from zero over the stance, and the landing sole meets the ground at
``touchdown_speed`` with no horizontal speed. Both were measured against the first
choices: a sole arriving at rest (the sextic's flat end) still hit the ground at
0.4–0.7 m/s, the last millimetres of that end lying inside the contact margin, and a
contact sensed by the total force took the foot that had just taken off, brushing the
ground, for the landing one and held the other in the air as a contact; the BID plan
then overshot its apex by 5 cm. What is left is the leg's own impact (a few N s in the
first 10 ms) and feet that land tilted; the README says how far the robots run.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import replace

import numpy as np
import numpy.typing as npt
import pinocchio as pin

from footfall._checks import as_array
from footfall._typing import FloatArray
from footfall.centroidal import GRAVITY, ComState, point_foot_leg_force
from footfall.errors import InvalidInputError
from footfall.footsteps import Side
from footfall.robot import RobotDescription, RobotModel
from footfall.robot.model import sole_frame_name
from footfall.running import (
    Joystick,
    RunningController,
    RunningPhase,
)
from footfall.whole_body.command import BodyCommand, FootMeasurement, SwingGoal

CONTACT_WEIGHT_SHARE = 0.1
"""A touch-down is sensed when the ground pushes up with this share of the robot's weight."""

TOUCHDOWN_SPEED = 0.15
"""Downward speed [m/s] at which a landing sole meets the ground."""

LANDING_GAP = 0.0075
"""Height [m] above the ground from which a landing sole comes down at the touchdown speed."""


class RunningAdapter:
    """BID running, as a :class:`~footfall.whole_body.ReducedController`.

    Parameters
    ----------
    running
        The BID runner, built with ``touchdown_from_height=False`` (reachable as
        ``running``: its placed footholds, phase, reference).
    sole_offset
        Horizontal position [m] of the sole's centre from the point foot (the ankle), in
        the sole frame, shape (2,).
    touchdown_speed
        See :data:`TOUCHDOWN_SPEED` [m/s].
    first_step
        The swing number of stance 0 (stance k's swing is ``first_step + k``): a run that
        follows a walk numbers on from the walk's footsteps.

    Raises
    ------
    InvalidInputError
        A runner that touches down by the CoM's height, not by contact.
    """

    def __init__(
        self,
        running: RunningController,
        sole_offset: npt.ArrayLike = (0.0, 0.0),
        touchdown_speed: float = TOUCHDOWN_SPEED,
        first_step: int = 0,
    ) -> None:
        if running.touchdown_from_height:
            raise InvalidInputError(
                "the whole body senses its touch-downs: build the RunningController with "
                "touchdown_from_height=False"
            )
        self.running = running
        self.touchdown_speed = touchdown_speed
        self.first_step = first_step
        self.sole_offset = as_array(sole_offset, "sole_offset", (2,))
        self._contact_force = CONTACT_WEIGHT_SHARE * running.parameters.mass * GRAVITY
        self.touchdown_times: list[float] = []
        self.targets: list[FloatArray] = []  # the point foot's target at each touch-down
        self.initial_heading: float | None = running.reference.foothold(0, 0.0).heading

    def update(
        self,
        t: float,
        com: ComState,
        applied_force: npt.ArrayLike | None,
        feet: Mapping[Side, FootMeasurement] | None = None,
    ) -> BodyCommand:
        """Return the running command at time ``t`` [s] (see the module docstring)."""
        runner = self.running
        landing = self._landed(t, com, feet) if runner.phase is RunningPhase.FLIGHT else None
        if landing is not None:
            self.targets.append(runner.target.copy())
            runner.touch_down(t, com, landing)
            self.touchdown_times.append(t)
        command = runner.update(t, com)
        upcoming = command.footholds[len(runner.placed) :]
        k = runner.stance_index
        swing: dict[Side, SwingGoal] = {}
        force = command.external_force
        if runner.phase is RunningPhase.STANCE:
            stance: tuple[Side, ...] = (self._side(k, t),)
            force = point_foot_leg_force(force, com.position, runner.placed[-1])  # (6.46)
            swing[self._side(k + 1, t)] = self._goal(k + 1, upcoming[0], runner.touchdown_time)
        else:
            stance = ()
            touchdown = runner.touchdown_time
            swing[self._side(k, t)] = self._goal(k, upcoming[0], touchdown)
            gait = runner.gait(touchdown)
            later = touchdown + gait.stance_time + gait.flight_time
            swing[self._side(k + 1, t)] = self._goal(k + 1, upcoming[1], later)
        diagnostics = {
            **command.diagnostics,
            "force_command": force,
            "touchdown_time": np.array([runner.touchdown_time]),
            "stance_side": np.array([float(stance[0].lateral_sign) if stance else 0.0]),
        }
        if isinstance(runner.reference, Joystick):
            diagnostics["joystick"] = np.array(runner.reference.pose(t))
        centroidal = replace(command, diagnostics=diagnostics)
        yaw = next(iter(swing.values())).yaw  # the torso turns as the swing lands
        return BodyCommand(force, stance, centroidal, swing, heading=yaw)

    def swing_target_frozen(self, side: Side, position: FloatArray) -> None:
        """Take no note: the landing foot is measured where it touches down."""

    def _landed(
        self, t: float, com: ComState, feet: Mapping[Side, FootMeasurement] | None
    ) -> FloatArray | None:
        """Return the landed point foot [m], or None while the landing foot is in the air.

        It has landed when the ground pushes on it and the CoM falls.

        Raises
        ------
        InvalidInputError
            No foot measurements: a runner cannot tell when it lands.
        """
        if feet is None:
            raise InvalidInputError(
                "whole-body running senses its touch-downs: pass the measured foot forces"
            )
        foot = feet[self._side(self.running.stance_index, t)]
        if not (foot.force[2] > self._contact_force and com.velocity[2] < 0.0):
            return None
        sole = np.array([foot.position[0], foot.position[1], self.running.target[2]])
        return self.point_foot(sole, foot.yaw)  # on the ground it aimed at

    def _side(self, stance: int, t: float) -> Side:
        return self.running.reference.foothold(stance, t).side

    def _goal(self, stance: int, foothold: FloatArray, time: float) -> SwingGoal:
        """Return the swing goal of the foot of ``stance``, landing on ``foothold`` at ``time``.

        The swing ends ``LANDING_GAP`` above the foothold, as early as it takes to come down
        from there at the touchdown speed.
        """
        yaw = self.running.reference.foothold(stance, time).heading
        above = foothold + self._offset(yaw) + np.array([0.0, 0.0, LANDING_GAP])
        end = time - LANDING_GAP / self.touchdown_speed
        step = self.first_step + stance
        return SwingGoal(above, yaw, end, step, touchdown_speed=self.touchdown_speed)

    def point_foot(self, sole: npt.ArrayLike, yaw: float) -> FloatArray:
        """Return the point foot [m] of a sole centred at ``sole`` [m], turned by ``yaw``."""
        return as_array(sole, "sole", (3,)) - self._offset(yaw)

    def _offset(self, yaw: float) -> FloatArray:
        """Return the sole offset [m] turned by ``yaw`` [rad], shape (3,)."""
        c, s = np.cos(yaw), np.sin(yaw)
        x, y = self.sole_offset
        return np.array([c * x - s * y, s * x + c * y, 0.0])


def straight_leg_com_height(description: RobotDescription) -> float:
    """Return the CoM height [m] above the soles of the robot standing on straight legs.

    The robot's neutral configuration (every joint at zero: straight legs for Talos and
    G1), measured from the left sole. The leg length of the gait design (Sec. 6.7.1).
    """
    model = RobotModel(description)
    model.update(pin.neutral(model.model), np.zeros(model.nv))
    sole = model.frame_placement(sole_frame_name(description, Side.LEFT.value)).translation
    return float(model.com[2] - sole[2])


def start_running(
    running: RunningController,
    sole_offset: npt.ArrayLike,
    t: float,
    com: ComState,
    foot: FootMeasurement,
    first_step: int = 0,
) -> RunningAdapter:
    """Return the adapter of ``running`` with its stance 0 begun now on ``foot``.

    ``running`` senses its touch-downs (``touchdown_from_height=False``); the stance begins
    at ``t`` [s] from the CoM state ``com`` on the point foot of the sole measured as
    ``foot``; ``sole_offset`` and ``first_step`` are :class:`RunningAdapter`'s.
    """
    adapter = RunningAdapter(running, sole_offset, first_step=first_step)
    running.begin_stance(t, com, adapter.point_foot(foot.position, foot.yaw))
    return adapter
