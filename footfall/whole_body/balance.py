"""Standing balance as a reduced controller of the whole-body embedding.

The CoM follows a scripted reference by a PD law on the CoM force,

    F_ext,des = m (c̈_ref + k_p (c − c_ref) + k_d (ċ − ċ_ref)) + m g,

with k_p, k_d < 0 from pole placement (Sec. 3.2); the script also says which feet stand
and gives frame targets (a lifted foot, a hand). No swing goals and no heading: the torso
keeps its orientation at the start. The scripts here: :func:`com_sine` (sway sideways) and
:func:`foot_lifts` (lift each foot in turn).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from footfall._typing import FloatArray
from footfall.centroidal import GRAVITY, CentroidalCommand, ComState
from footfall.footsteps import Side
from footfall.math import (
    QuaternionPoint,
    TrajectoryPoint,
    from_rotation_matrix,
    pole_placement_gains,
    quintic_blend,
)
from footfall.robot import RobotModel
from footfall.robot.model import sole_frame_name
from footfall.wbc import FrameReference
from footfall.whole_body.command import BodyCommand, FootMeasurement

BOTH_FEET = (Side.LEFT, Side.RIGHT)

_NO_FOOTHOLDS = np.zeros((0, 3))
_NO_FOOTHOLDS.flags.writeable = False


@dataclass(frozen=True)
class BalanceReference:
    """A balance script's references at one instant.

    Attributes
    ----------
    com
        CoM position, velocity and acceleration [m, m/s, m/s²] (world).
    stance
        Feet in contact.
    frame_targets
        References of frames by name (e.g. a lifted foot's sole).
    """

    com: TrajectoryPoint
    stance: tuple[Side, ...] = BOTH_FEET
    frame_targets: dict[str, FrameReference] = field(default_factory=dict)


BalanceScript = Callable[[float], BalanceReference]
"""t [s] → the references for that instant."""


class BalanceController:
    """The CoM PD force law over a script, as a :class:`~footfall.whole_body.ReducedController`.

    Parameters
    ----------
    mass
        m [kg], the robot's.
    script
        The references over time.
    com_poles
        Closed-loop poles [1/s] of the CoM error (both negative).
    """

    initial_heading: float | None = None  # the torso holds its orientation

    def __init__(
        self, mass: float, script: BalanceScript, com_poles: tuple[float, float] = (-8.0, -8.0)
    ) -> None:
        self.mass = mass
        self.script = script
        self._pd = pole_placement_gains(com_poles)  # negative: ë = k_p e + k_d ė
        self._weight = np.array([0.0, 0.0, mass * GRAVITY])

    def update(
        self,
        t: float,
        com: ComState,
        applied_force: npt.ArrayLike | None,
        feet: Mapping[Side, FootMeasurement] | None = None,
    ) -> BodyCommand:
        """Return F_ext,des of the PD law and the script's contacts at ``t`` [s].

        The applied force is not needed: the law feeds back the CoM state alone. The
        CoM reference is in the diagnostics as ``com_ref``.
        """
        reference = self.script(t)
        c_ref, v_ref, a_ref = reference.com
        k_p, k_d = self._pd
        acceleration = a_ref + k_p * (com.position - c_ref) + k_d * (com.velocity - v_ref)
        force = self.mass * acceleration + self._weight
        centroidal = CentroidalCommand(force, (), _NO_FOOTHOLDS, 0, {"com_ref": np.array(c_ref)})
        return BodyCommand(
            force, reference.stance, centroidal, frame_targets=reference.frame_targets
        )

    def swing_target_frozen(self, side: Side, position: FloatArray) -> None:
        """Never called: balance plans no swings."""


def com_sine(amplitude: float, frequency: float, start: FloatArray) -> BalanceScript:
    """Return a script: both feet down, the CoM swaying sideways ±``amplitude`` [m].

    ``frequency`` [Hz]; ``start`` the CoM's middle position [m].
    """
    omega = 2.0 * math.pi * frequency

    def script(t: float) -> BalanceReference:
        y = amplitude * np.array([0.0, math.sin(omega * t), 0.0])
        v = amplitude * omega * np.array([0.0, math.cos(omega * t), 0.0])
        a = -(omega**2) * y
        return BalanceReference(TrajectoryPoint(start + y, v, a))

    return script


def foot_lifts(
    robot: RobotModel, height: float = 0.10, hold: float = 2.0
) -> tuple[BalanceScript, float]:
    """Return a script that lifts each foot in turn, and its duration [s].

    Per side: shift the CoM over the other foot (1.5 s), lift ``height`` [m] (1 s), hold
    ``hold`` [s], put down (1 s), shift back to the middle (1.5 s). ``robot``'s state must
    be current: the feet rest where they stand now.
    """
    frames = {side: sole_frame_name(robot.description, side.value) for side in BOTH_FEET}
    soles = {side: robot.frame_placement(frame) for side, frame in frames.items()}
    centre = robot.com.copy()
    shift, move = 1.5, 1.0
    cycle = 2 * shift + 2 * move + hold

    def script(t: float) -> BalanceReference:
        index = min(int(t // cycle), 1)
        lifted = BOTH_FEET[index]
        standing = lifted.other
        tau = t - index * cycle
        over = centre.copy()
        over[:2] = soles[standing].translation[:2]
        over[:2] = centre[:2] + 0.9 * (over[:2] - centre[:2])  # just inside the stance sole
        if tau < shift:
            com = quintic_blend(tau, shift, centre, over)
        elif tau < shift + 2 * move + hold:
            com = quintic_blend(0.0, 1.0, over, over)
        else:
            com = quintic_blend(tau - shift - 2 * move - hold, shift, over, centre)
        if shift <= tau < shift + 2 * move + hold:
            rest = soles[lifted].translation
            up = rest + np.array([0.0, 0.0, height])
            if tau < shift + move:
                foot = quintic_blend(tau - shift, move, rest, up)
            elif tau < shift + move + hold:
                foot = quintic_blend(0.0, 1.0, up, up)
            else:
                foot = quintic_blend(tau - shift - move - hold, move, up, rest)
            orientation = QuaternionPoint(
                from_rotation_matrix(soles[lifted].rotation), np.zeros(4), np.zeros(4)
            )
            target = FrameReference(foot.position, foot.velocity, foot.acceleration, orientation)
            return BalanceReference(com, (standing,), {frames[lifted]: target})
        return BalanceReference(com)

    return script, 2 * cycle
