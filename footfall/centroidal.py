"""The interface between a reduced-model controller and whatever executes it.

Walking (:mod:`footfall.walking`) and running (:mod:`footfall.running`) controllers take a
:class:`ComState` and return a :class:`CentroidalCommand`, so a point-mass simulator or a
whole-body controller can drive either.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from footfall import _core
from footfall._build import require_current_core
from footfall._checks import as_array
from footfall._typing import FloatArray

require_current_core()  # the reduced models compute their per-tick formulas there

GRAVITY = 9.81
"""g [m/s²]; the world z axis points up."""

GRAVITY_VECTOR: FloatArray = np.array([0.0, 0.0, -GRAVITY])
"""g = [0, 0, −g] [m/s²]."""


@dataclass(frozen=True)
class ComState:
    """Centre-of-mass position and velocity in the world frame.

    Attributes
    ----------
    position
        x [m], shape (3,).
    velocity
        ẋ [m/s], shape (3,).
    """

    position: FloatArray
    velocity: FloatArray

    def __post_init__(self) -> None:
        object.__setattr__(self, "position", as_array(self.position, "CoM position", (3,)))
        object.__setattr__(self, "velocity", as_array(self.velocity, "CoM velocity", (3,)))

    @classmethod
    def unchecked(cls, position: FloatArray, velocity: FloatArray) -> ComState:
        """Return the state of a simulator's own arrays, without the checks of the constructor.

        For a loop that builds a state each tick from float64 arrays of shape (3,) it made
        itself and never changes afterwards: the checks would be much of its tick.
        """
        state = object.__new__(cls)
        object.__setattr__(state, "position", position)
        object.__setattr__(state, "velocity", velocity)
        return state


@dataclass(frozen=True)
class CentroidalCommand:
    """What a reduced-model controller asks of the robot at one instant.

    Attributes
    ----------
    external_force
        F_ext,des [N], shape (3,): the sum of contact forces to apply at the CoM.
    support
        Indices of the footsteps in contact now.
    footholds
        Where each footstep of the plan is (placed) or will be (targeted) [m], shape (n, 3):
        placed footsteps where they were put, the next one at its possibly adjusted target,
        later ones as planned.
    phase
        Index of the current transition phase.
    diagnostics
        Named reference and internal quantities for logs and plots, each an array.
    force_estimate
        F̂ [N], shape (3,): the estimate of the unknown force on the CoM that
        ``external_force`` leaves to it; None where the controller uses none.
    """

    external_force: FloatArray
    support: tuple[int, ...]
    footholds: FloatArray
    phase: int
    diagnostics: dict[str, FloatArray] = field(default_factory=dict)
    force_estimate: FloatArray | None = None


def point_foot_leg_force(
    desired_force: npt.ArrayLike, com: npt.ArrayLike, foot: npt.ArrayLike
) -> FloatArray:
    """Return the part of a desired contact force a massless point-foot leg can apply [N].

    The leg pushes only along itself: F_f = u uᵀ F_des with u the unit vector from the CoM
    to the foot (6.46), the force form of the walking eCMP projection (5.87). A force that
    would pull the CoM towards the foot (uᵀ F_des > 0) becomes zero. Computed by the compiled
    core, whose point-mass loop applies it every tick.

    Raises
    ------
    InvalidInputError
        The CoM is at the foot (the leg has no direction) or a value is NaN.
    """
    return _core.point_foot_leg_force(
        np.asarray(desired_force, dtype=np.float64),
        np.asarray(com, dtype=np.float64),
        np.asarray(foot, dtype=np.float64),
    )
