"""Robot descriptions as data: which URDF, which feet, which posture.

Adding a robot means adding one :class:`RobotDescription` to :data:`ROBOTS`. The URDFs
come from the ``example-robot-data`` package, installed as data (no network at run time).
"""

from __future__ import annotations

import sys
from dataclasses import dataclass, field
from pathlib import Path

from footfall.errors import InvalidInputError, RobotModelError, UnknownRobotError


@dataclass(frozen=True)
class SoleRectangle:
    """The contact rectangle of a sole in the sole frame (x forward, y left) [m]."""

    front: float
    back: float
    half_width: float

    def corners(self, margin: float = 0.0) -> tuple[tuple[float, float, float], ...]:
        """Return the four corners (x, y, 0) [m]: front left, front right, back right, back left.

        ``margin`` [m] moves every edge inwards by that much.

        Raises
        ------
        InvalidInputError
            The margin is negative or leaves no rectangle.
        """
        if not 0.0 <= margin < min(self.front, self.back, self.half_width):
            raise InvalidInputError(
                f"a sole margin must lie in [0, {min(self.front, self.back, self.half_width)}) m,"
                f" got {margin}"
            )
        front, back, half_width = self.front - margin, self.back - margin, self.half_width - margin
        return (
            (front, half_width, 0.0),
            (front, -half_width, 0.0),
            (-back, -half_width, 0.0),
            (-back, half_width, 0.0),
        )


@dataclass(frozen=True)
class FootDescription:
    """Where a foot's sole is.

    Attributes
    ----------
    parent_frame
        A frame of the URDF the sole is fixed to.
    sole_offset
        Position of the sole centre in ``parent_frame`` [m]; the sole frame has the
        parent's orientation.
    """

    parent_frame: str
    sole_offset: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class RobotDescription:
    """Everything footfall needs to know about one humanoid.

    Attributes
    ----------
    name
        Registry name.
    urdf
        Path below example-robot-data's ``robots`` folder.
    left_foot, right_foot
        The soles.
    sole
        The sole rectangle, shared by both feet.
    torso_frame
        The frame whose orientation the torso task controls.
    srdf, posture_name
        SRDF below ``robots`` and the name of its reference configuration, if any.
    posture
        Joint angles [rad] of the reference posture (bent knees), overriding the SRDF;
        joints not named stay at zero (or at the SRDF value).
    upper_body_posture_weight
        Whole-body posture weight of the joints off the legs [1/(rad/s²)²], the default of
        ``WbcGains.upper_body_posture_weight``: how firmly arms, waist and head keep their
        posture while the legs walk.
    sole_margin
        How far inside the sole's edges the whole-body controller keeps the contact forces'
        corners [m], the default of ``WbcGains.sole_margin``.
    """

    name: str
    urdf: str
    left_foot: FootDescription
    right_foot: FootDescription
    sole: SoleRectangle
    torso_frame: str
    srdf: str | None = None
    posture_name: str | None = None
    posture: dict[str, float] = field(default_factory=dict)
    upper_body_posture_weight: float = 1e-2
    sole_margin: float = 0.0


TALOS = RobotDescription(
    name="talos",
    urdf="talos_data/robots/talos_reduced.urdf",
    left_foot=FootDescription("left_sole_link"),
    right_foot=FootDescription("right_sole_link"),
    sole=SoleRectangle(front=0.10, back=0.11, half_width=0.069),
    torso_frame="torso_2_link",
    srdf="talos_data/srdf/talos.srdf",
    posture_name="half_sitting",
    # 100 times the legs': with the legs' weight the heavy arms serve the foot and torso
    # tasks as reaction masses, swinging up to 1.8 rad with their torques at the limit a
    # third of the time. (G1 keeps the legs' weight: its light arms and wrists, held this
    # firmly, make the QP ill-conditioned and the robot fall.)
    upper_body_posture_weight=1.0,
    # With the corners on the edges, the QP puts the centre of pressure on the toe edge in
    # early single support: the heel lifts and the stance foot twists by 15° and slides
    # 3 cm every step of `walk`; 3 cm inside, by 3° and 1 cm. The price: pushes while
    # walking survived drop by 12–40 % (README). (G1's 5.5 cm wide sole has
    # no room for a margin: 1 cm made it fall in `lean`.)
    sole_margin=0.03,
)

G1 = RobotDescription(
    name="g1",
    urdf="g1_description/urdf/g1_29dof_rev_1_0.urdf",
    # The URDF has no sole link: its contact spheres sit 3 cm below the ankle roll link,
    # from 5 cm behind to 12 cm ahead of it.
    left_foot=FootDescription("left_ankle_roll_link", (0.035, 0.0, -0.035)),
    right_foot=FootDescription("right_ankle_roll_link", (0.035, 0.0, -0.035)),
    sole=SoleRectangle(front=0.085, back=0.085, half_width=0.0275),
    torso_frame="torso_link",
    posture={
        **{f"{side}_hip_pitch_joint": -0.3 for side in ("left", "right")},
        **{f"{side}_knee_joint": 0.6 for side in ("left", "right")},
        **{f"{side}_ankle_pitch_joint": -0.3 for side in ("left", "right")},
        "left_shoulder_roll_joint": 0.2,
        "right_shoulder_roll_joint": -0.2,
        **{f"{side}_elbow_joint": 1.0 for side in ("left", "right")},
    },
)

ROBOTS = {description.name: description for description in (TALOS, G1)}
"""The robot descriptions shipped with footfall, by name."""


def get_robot(name: str) -> RobotDescription:
    """Return the description of robot ``name``.

    Raises
    ------
    UnknownRobotError
        No such robot; the message lists the known ones.
    """
    try:
        return ROBOTS[name]
    except KeyError:
        raise UnknownRobotError(
            f"unknown robot {name!r}; footfall knows {', '.join(sorted(ROBOTS))}"
        ) from None


def robots_directory() -> Path:
    """Return example-robot-data's ``robots`` folder.

    Raises
    ------
    RobotModelError
        The package is not installed.
    """
    for base in (Path(p) for p in sys.path if p):
        candidate = base / "cmeel.prefix" / "share" / "example-robot-data" / "robots"
        if candidate.is_dir():
            return candidate
    raise RobotModelError(
        "example-robot-data is not installed (pip install example-robot-data): its robots "
        "folder was not found below any sys.path entry"
    )
