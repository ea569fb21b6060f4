"""The standard whole-body controller of a robot: the tasks and contacts of chapter 4.

:func:`standard_controller` builds, from :class:`~footfall.wbc.WbcGains` and the robot's
description, a sole contact per foot (corners ``sole_margin`` inside the sole, the robot's
margin unless the gains give one; stance rows at ``stance_weight``) and the tasks, in this
order: the CoM wrench with angular momentum regulation (4.9)–(4.13), a 6D frame task per
sole for its swing (4.14)–(4.21), at ``swing_weight`` (footnote 4 of chapter 4 lowers it
about 100 times from the stance weight; 10 times here), the torso's orientation
(4.22)–(4.25) and the posture (4.26)–(4.27), the legs at ``posture_weight`` and the other
joints at the robot's ``upper_body_posture_weight`` unless the gains give one. Further
tasks (a hand, say) follow them. The result gives typed access to each task, to set its
reference per tick.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

import numpy as np
import numpy.typing as npt

from footfall.centroidal import GRAVITY
from footfall.footsteps import Side
from footfall.math import QuaternionPoint, from_rotation_matrix
from footfall.robot.model import RobotModel, sole_frame_name
from footfall.wbc.contacts import SoleContact
from footfall.wbc.controller import WbcGains, WholeBodyController
from footfall.wbc.solvers import QpSolver
from footfall.wbc.tasks import (
    ComWrenchTask,
    FrameAxes,
    FrameReference,
    FrameTask,
    PostureTask,
    Task,
)


class StandardWbc(NamedTuple):
    """A robot's standard whole-body controller and its tasks.

    Attributes
    ----------
    controller
        The controller; its contacts are the soles, by sole frame name.
    com_wrench
        Set ``external_force`` [N] each tick.
    feet
        Per sole frame name, its 6D swing task; set ``reference`` while the foot swings,
        None while it stands.
    torso
        Orientation task of the description's torso frame; set ``reference`` each tick.
    posture
        Posture task, its reference the robot's reference configuration.
    """

    controller: WholeBodyController
    com_wrench: ComWrenchTask
    feet: dict[str, FrameTask]
    torso: FrameTask
    posture: PostureTask


def sole_contacts(robot: RobotModel, gains: WbcGains) -> tuple[SoleContact, ...]:
    """Return one sole contact per foot, left then right, named by its sole frame."""
    d = robot.description
    margin = d.sole_margin if gains.sole_margin is None else gains.sole_margin
    corners = np.array(d.sole.corners(margin))
    return tuple(
        SoleContact(sole_frame_name(d, side.value), corners, gains.friction, gains.stance_weight)
        for side in Side
    )


def standard_controller(
    robot: RobotModel,
    gains: WbcGains | None = None,
    solver: str | QpSolver = "daqp",
    extra_tasks: Sequence[Task] = (),
) -> StandardWbc:
    """Return the standard controller of ``robot`` (see the module docstring).

    ``gains`` default to the robot's (:meth:`WbcGains.for_robot`).

    Raises
    ------
    SolverNotFoundError
        An unknown solver name.
    """
    g = gains or WbcGains.for_robot(robot.description)
    contacts = sole_contacts(robot, g)
    com_wrench = ComWrenchTask(g.com_force_weight, g.com_torque_weight, g.angular_momentum_gain)
    feet = {c.frame: FrameTask(c.frame, g.swing_weight, g.foot_poles) for c in contacts}
    torso = FrameTask(
        robot.description.torso_frame, g.torso_weight, g.torso_poles, FrameAxes.ORIENTATION, "torso"
    )
    upper_body = g.upper_body_posture_weight
    if upper_body is None:
        upper_body = robot.description.upper_body_posture_weight
    posture = PostureTask(
        robot.reference_configuration[7:],
        np.where(robot.leg_joints(), g.posture_weight, upper_body),
        g.posture_poles,
    )
    tasks = [com_wrench, *feet.values(), torso, posture, *extra_tasks]
    controller = WholeBodyController(robot, tasks, contacts, g, solver)
    return StandardWbc(controller, com_wrench, feet, torso, posture)


def hold_standing(wbc: StandardWbc, lateral_force: npt.ArrayLike = (0.0, 0.0)) -> tuple[str, ...]:
    """Set the references of standing still on both soles; return their contact names.

    F_ext,des = [lateral_force; m g] [N], the torso held at its current orientation, no
    foot swinging. The robot's state must be current.
    """
    robot = wbc.controller.robot
    torso = robot.frame_placement(robot.description.torso_frame).rotation
    wbc.com_wrench.external_force = np.array([*np.ravel(lateral_force), robot.total_mass * GRAVITY])
    orientation = QuaternionPoint(from_rotation_matrix(torso), np.zeros(4), np.zeros(4))
    wbc.torso.reference = FrameReference(orientation=orientation)
    for task in wbc.feet.values():
        task.reference = None
    return tuple(wbc.controller.contacts)
