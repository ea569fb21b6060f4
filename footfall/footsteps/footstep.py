"""Footsteps and the contact sequence of transition phases (thesis Sec. 5.3.1).

A *footstep* says where and when a foot is placed. A *transition phase* is a time interval
in which the reference eCMP moves from one waypoint to the next by the quintic blend
(5.34)–(5.36) (or stays, when both waypoints coincide). A step may consist of several
phases: with point feet one phase per step (the eCMP jumps from foot to foot); with finite
feet a double-support transfer from the old foot's toe to the new foot's heel, then a
heel-to-toe shift within the stance foot (Fig. 5.5).
"""

from __future__ import annotations

import bisect
from dataclasses import dataclass, field, replace
from enum import Enum
from itertools import pairwise

import numpy as np
import numpy.typing as npt

from footfall._checks import as_array, as_positive_duration, as_scalar
from footfall._typing import FloatArray
from footfall.errors import InvalidDurationError, InvalidInputError


class Side(str, Enum):
    """Which foot."""

    LEFT = "left"
    RIGHT = "right"

    @property
    def other(self) -> Side:
        """The opposite foot."""
        return Side.RIGHT if self is Side.LEFT else Side.LEFT

    @property
    def lateral_sign(self) -> float:
        """+1 for the left foot, −1 for the right (the y axis points left)."""
        return 1.0 if self is Side.LEFT else -1.0


SIDES: tuple[Side, ...] = (Side.LEFT, Side.RIGHT)
"""Both feet in :class:`Side`'s order: a tuple, which a control tick iterates several times
faster than the enum itself."""


def side_named(name: str) -> Side:
    """Return the foot of a name, "left" or "right".

    Raises
    ------
    InvalidInputError
        Any other name.
    """
    try:
        return Side(name)
    except ValueError:
        raise InvalidInputError(
            f"a foot is one of {tuple(side.value for side in Side)}, got {name!r}"
        ) from None


@dataclass(frozen=True)
class Footstep:
    """A foothold.

    Attributes
    ----------
    position
        Contact point (point foot) or sole centre in the world frame [m], shape (3,).
    side
        Which foot is placed.
    touchdown_time
        When the foot is placed and starts to carry weight [s].
    yaw
        Heading of the foot about the world z axis [rad].
    """

    position: FloatArray
    side: Side
    touchdown_time: float
    yaw: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "position", as_array(self.position, "position", shape=(3,)))
        object.__setattr__(self, "touchdown_time", as_scalar(self.touchdown_time, "time"))
        object.__setattr__(self, "yaw", as_scalar(self.yaw, "yaw"))
        if not isinstance(self.side, Side):
            object.__setattr__(self, "side", side_named(self.side))

    def moved_to(self, position: npt.ArrayLike) -> Footstep:
        """Return the same footstep at another position [m]."""
        return replace(self, position=as_array(position, "position", shape=(3,)))

    def point_in_sole(self, forward: float, lateral: float = 0.0) -> FloatArray:
        """Return the world point at ``forward``, ``lateral`` [m] in the sole frame."""
        c, s = np.cos(self.yaw), np.sin(self.yaw)
        return self.position + np.array([c * forward - s * lateral, s * forward + c * lateral, 0])


@dataclass(frozen=True)
class TransitionPhase:
    """One transition phase of the eCMP reference (Sec. 5.3.1).

    Attributes
    ----------
    start_time
        t at which the phase begins [s].
    duration
        T_i [s], positive.
    ecmp_start, ecmp_end
        r_ecmp,ref,ini,i and r_ecmp,ref,end,i [m], shape (3,).
    support
        Indices of the footsteps in contact during the phase.
    """

    start_time: float
    duration: float
    ecmp_start: FloatArray
    ecmp_end: FloatArray
    support: tuple[int, ...]

    def __post_init__(self) -> None:
        as_positive_duration(self.duration, "phase duration")
        object.__setattr__(self, "ecmp_start", as_array(self.ecmp_start, "ecmp_start", (3,)))
        object.__setattr__(self, "ecmp_end", as_array(self.ecmp_end, "ecmp_end", (3,)))

    @property
    def end_time(self) -> float:
        """Return the time at which the phase ends [s]."""
        return self.start_time + self.duration


@dataclass(frozen=True)
class ContactSequence:
    """Footsteps and the transition phases they imply, back to back in time.

    Build one with :func:`point_foot_sequence` or :func:`finite_foot_sequence`.
    """

    footsteps: tuple[Footstep, ...]
    phases: tuple[TransitionPhase, ...]
    _starts: tuple[float, ...] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if not self.phases:
            raise InvalidInputError("a contact sequence needs at least one phase")
        object.__setattr__(self, "_starts", tuple(phase.start_time for phase in self.phases))
        for before, after in pairwise(self.phases):
            if abs(after.start_time - before.end_time) > 1e-9:
                raise InvalidDurationError(
                    f"phases must follow each other without gap: one ends at "
                    f"{before.end_time} s, the next starts at {after.start_time} s"
                )

    @property
    def start_time(self) -> float:
        """Start of the first phase [s]."""
        return self.phases[0].start_time

    @property
    def end_time(self) -> float:
        """End of the last phase [s]."""
        return self.phases[-1].end_time

    def phase_index(self, t: float) -> int:
        """Return the index of the phase containing ``t`` (clamped to the first and last)."""
        return min(max(bisect.bisect_right(self._starts, t) - 1, 0), len(self._starts) - 1)


def _check_footsteps(footsteps: tuple[Footstep, ...], minimum: int) -> None:
    if len(footsteps) < minimum:
        raise InvalidInputError(f"need at least {minimum} footsteps, got {len(footsteps)}")
    times = [f.touchdown_time for f in footsteps]
    if any(b <= a for a, b in pairwise(times)):
        raise InvalidDurationError(f"touchdown times must be strictly increasing, got {times}")


def point_foot_sequence(footsteps: tuple[Footstep, ...], final_duration: float) -> ContactSequence:
    """Return one phase per footstep with the eCMP fixed on the point foot.

    Phase k lasts from the touchdown of footstep k to that of footstep k + 1 (the last one
    ``final_duration`` [s]); its eCMP waypoints both equal the contact point, so the eCMP
    jumps from foot to foot (the instantaneous transitions of Sec. 5.4.1).
    """
    _check_footsteps(footsteps, 1)
    ends = [f.touchdown_time for f in footsteps[1:]]
    ends.append(footsteps[-1].touchdown_time + as_positive_duration(final_duration, "final"))
    phases = tuple(
        TransitionPhase(f.touchdown_time, end - f.touchdown_time, f.position, f.position, (k,))
        for k, (f, end) in enumerate(zip(footsteps, ends, strict=True))
    )
    return ContactSequence(tuple(footsteps), phases)


def finite_foot_sequence(
    footsteps: tuple[Footstep, ...],
    double_support_duration: float,
    heel_offset: float,
    toe_offset: float,
    final_duration: float,
) -> ContactSequence:
    """Return the phases of walking on finite feet: double support and heel-to-toe.

    The first two footsteps are the initial stance, the last two the final stance. The
    eCMP starts midway between the initial feet; each later footstep k adds a
    double-support transfer from the toe of footstep k − 1 to the heel of k
    (``double_support_duration``), then a heel-to-toe shift on k until the next
    touchdown. The last footstep's double support ends midway between the final feet and
    the eCMP rests there for ``final_duration``.

    Parameters
    ----------
    heel_offset, toe_offset
        Distances [m] of the heel and toe waypoints behind and ahead of the sole centre
        along the foot's heading; 0 for an eCMP fixed at the centre.
    """
    _check_footsteps(footsteps, 3)
    t_ds = as_positive_duration(double_support_duration, "double_support_duration")
    final = as_positive_duration(final_duration, "final_duration")
    heel = [f.point_in_sole(-heel_offset) for f in footsteps]
    toe = [f.point_in_sole(toe_offset) for f in footsteps]
    first, second = footsteps[0], footsteps[1]
    phases = [
        TransitionPhase(
            first.touchdown_time,
            second.touchdown_time + t_ds - first.touchdown_time,
            0.5 * (first.position + second.position),
            heel[1],
            (0, 1),
        )
    ]
    last = len(footsteps) - 1
    for k in range(1, last):
        ss_start = footsteps[k].touchdown_time + t_ds
        ss_duration = footsteps[k + 1].touchdown_time - ss_start
        if ss_duration <= 0.0:
            step = footsteps[k + 1].touchdown_time - footsteps[k].touchdown_time
            raise InvalidDurationError(
                f"step {k + 1} leaves no single support: double support of {t_ds} s is not "
                f"shorter than the {step} s step"
            )
        phases.append(TransitionPhase(ss_start, ss_duration, heel[k], toe[k], (k,)))
        end_point = (
            heel[k + 1]
            if k + 1 < last
            else 0.5 * (footsteps[k].position + footsteps[last].position)
        )
        phases.append(
            TransitionPhase(footsteps[k + 1].touchdown_time, t_ds, toe[k], end_point, (k, k + 1))
        )
    rest = phases[-1].ecmp_end
    phases.append(TransitionPhase(phases[-1].end_time, final, rest, rest, (last - 1, last)))
    return ContactSequence(tuple(footsteps), tuple(phases))


@dataclass(frozen=True)
class PointFootGait:
    """Builds :func:`point_foot_sequence` phases; the last lasts ``final_duration`` [s]."""

    final_duration: float = 0.5

    @property
    def double_support(self) -> float:
        """Return the double support after each touchdown [s]: none on point feet."""
        return 0.0

    def sequence(self, footsteps: tuple[Footstep, ...]) -> ContactSequence:
        """Return the contact sequence of ``footsteps``."""
        return point_foot_sequence(footsteps, self.final_duration)


@dataclass(frozen=True)
class FiniteFootGait:
    """Builds :func:`finite_foot_sequence` phases with these timings [s] and offsets [m]."""

    double_support_duration: float = 0.1
    heel_offset: float = 0.05
    toe_offset: float = 0.08
    final_duration: float = 1.0

    @property
    def double_support(self) -> float:
        """Return the double support after each touchdown [s]."""
        return self.double_support_duration

    def sequence(self, footsteps: tuple[Footstep, ...]) -> ContactSequence:
        """Return the contact sequence of ``footsteps``."""
        return finite_foot_sequence(
            footsteps,
            self.double_support_duration,
            self.heel_offset,
            self.toe_offset,
            self.final_duration,
        )


Gait = PointFootGait | FiniteFootGait
"""How footsteps become transition phases."""
