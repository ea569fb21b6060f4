"""What the TSID and PlaCo peer benchmarks share: robots, stance, gains, timing and output.

This module needs only the standard library and NumPy, so that each peer script can import
it from its own virtual environment, whatever Pinocchio version that environment pins.

Both peers see the same rigid-body model: the robot's URDF from ``example-robot-data``
without visual and collision elements, plus one massless link per foot, fixed at the centre
of the sole rectangle with the foot's orientation (``peer_left_sole``, ``peer_right_sole``).
The sole rectangles, torso frames and reference postures follow footfall's robot
descriptions (``footfall/robot/description.py``), copied here as plain numbers so that the
peers do not import footfall.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
import xml.etree.ElementTree as ET
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]

DT = 1e-3
"""Control period [s]: the solved accelerations are integrated over it between ticks."""

FRICTION = 0.7
"""Friction coefficient of the soles (footfall's ``WbcGains.friction``)."""

MAX_NORMAL_FORCE = 3000.0
"""Upper bound on a contact's normal force [N] (footfall's ``max_contact_force``)."""

FORCE_REGULARIZATION = 1e-5
"""Weight of the contact-force regularisation (footfall's ``force_regularization``)."""

TORQUE_REGULARIZATION = 1e-4
"""Weight of the torque regularisation where the formulation has torques as variables."""

ACCELERATION_LIMIT = 100.0
"""Joint acceleration bound [rad/s²] that joint-limit viability constraints assume."""

SIDES = ("left", "right")


@dataclass(frozen=True)
class TaskGains:
    """Weight and PD gains of one acceleration task: desired ẍ = kp e + kd ė."""

    weight: float
    kp: float
    kd: float


# Gains from footfall's WbcGains poles: (s + p)² gives kp = p², kd = 2 p.
CONTACT_GAINS = TaskGains(weight=1.0, kp=625.0, kd=50.0)  # stance feet, poles -25
COM_GAINS = TaskGains(weight=10.0, kp=100.0, kd=20.0)  # poles -10
TORSO_GAINS = TaskGains(weight=10.0, kp=100.0, kd=20.0)  # poles -10
POSTURE_GAINS = TaskGains(weight=1.0, kp=36.0, kd=12.0)  # poles -6


@dataclass(frozen=True)
class PeerRobot:
    """One robot as both peers set it up.

    Attributes
    ----------
    name
        ``talos`` or ``g1``.
    urdf, srdf
        Paths below example-robot-data's ``robots`` folder (no SRDF: None).
    posture_name
        The SRDF configuration used as reference posture, if any.
    posture
        Joint angles [rad] that override (or, without SRDF, define) the reference posture.
    foot_links
        URDF link of each foot, left then right.
    sole_offset
        Position of the sole centre's reference point in the foot link [m].
    sole_front, sole_back, sole_half_width
        The contact rectangle around that point [m] (x forward, y left).
    torso_link
        The link whose orientation the torso task holds.
    """

    name: str
    urdf: str
    srdf: str | None
    posture_name: str | None
    posture: dict[str, float]
    foot_links: tuple[str, str]
    sole_offset: tuple[float, float, float]
    sole_front: float
    sole_back: float
    sole_half_width: float
    torso_link: str

    @property
    def sole_length(self) -> float:
        """Length of the sole rectangle [m]."""
        return self.sole_front + self.sole_back

    @property
    def sole_width(self) -> float:
        """Width of the sole rectangle [m]."""
        return 2.0 * self.sole_half_width

    def sole_corners(self) -> FloatArray:
        """Return the rectangle's corners in the peer sole frame, shape (3, 4) [m]."""
        half_length = self.sole_length / 2.0
        w = self.sole_half_width
        return np.array(
            [
                [half_length, half_length, -half_length, -half_length],
                [w, -w, -w, w],
                [0.0, 0.0, 0.0, 0.0],
            ]
        )


TALOS = PeerRobot(
    name="talos",
    urdf="talos_data/robots/talos_reduced.urdf",
    srdf="talos_data/srdf/talos.srdf",
    posture_name="half_sitting",
    posture={},
    foot_links=("left_sole_link", "right_sole_link"),
    sole_offset=(0.0, 0.0, 0.0),
    sole_front=0.10,
    sole_back=0.11,
    sole_half_width=0.069,
    torso_link="torso_2_link",
)

G1 = PeerRobot(
    name="g1",
    urdf="g1_description/urdf/g1_29dof_rev_1_0.urdf",
    srdf=None,
    posture_name=None,
    posture={
        **{f"{side}_hip_pitch_joint": -0.312 for side in SIDES},
        **{f"{side}_knee_joint": 0.669 for side in SIDES},
        **{f"{side}_ankle_pitch_joint": -0.363 for side in SIDES},
    },
    # The URDF has no sole link: the ankle roll link's contact spheres span 5 cm behind to
    # 12 cm ahead of it, 3 cm below it (radius 5 mm).
    foot_links=("left_ankle_roll_link", "right_ankle_roll_link"),
    sole_offset=(0.035, 0.0, -0.035),
    sole_front=0.085,
    sole_back=0.085,
    sole_half_width=0.0275,
    torso_link="torso_link",
)

ROBOTS = {robot.name: robot for robot in (TALOS, G1)}


def sole_frame(side: str) -> str:
    """Return the name of the sole-centre link the peers add to foot ``side``."""
    return f"peer_{side}_sole"


def robots_directory(override: Path | None = None) -> Path:
    """Return example-robot-data's ``robots`` folder (``override`` if given).

    example-robot-data 6 ships data only, below ``cmeel.prefix/share`` of site-packages. It
    is looked for on this interpreter's ``sys.path``, then in footfall's own ``.venv``.
    """
    if override is not None:
        if not (override / "talos_data").is_dir():
            sys.exit(f"error: {override} is not example-robot-data's robots folder")
        return override
    repository = Path(__file__).resolve().parents[2]
    site_packages = [Path(entry) for entry in sys.path if entry]
    site_packages += sorted(repository.glob(".venv/lib/python3*/site-packages"))
    for entry in site_packages:
        candidate = entry / "cmeel.prefix" / "share" / "example-robot-data" / "robots"
        if candidate.is_dir():
            return candidate
    sys.exit("error: example-robot-data is not installed here; pass --robots-dir")


def dynamics_urdf(robot: PeerRobot, robots_dir: Path) -> str:
    """Return the URDF text without visuals and collisions, with the two sole links added."""
    root = ET.fromstring((robots_dir / robot.urdf).read_text())
    for link in root.findall("link"):
        for tag in ("visual", "collision"):
            for element in link.findall(tag):
                link.remove(element)
    centre_shift = (robot.sole_front - robot.sole_back) / 2.0
    x, y, z = robot.sole_offset
    for side, parent in zip(SIDES, robot.foot_links, strict=True):
        name = sole_frame(side)
        ET.SubElement(root, "link", name=name)
        joint = ET.SubElement(root, "joint", name=f"{name}_joint", type="fixed")
        ET.SubElement(joint, "origin", xyz=f"{x + centre_shift} {y} {z}", rpy="0 0 0")
        ET.SubElement(joint, "parent", link=parent)
        ET.SubElement(joint, "child", link=name)
    return ET.tostring(root, encoding="unicode")


def reference_posture(robot: PeerRobot, robots_dir: Path) -> dict[str, float]:
    """Return the reference joint angles [rad] by joint name (joints not named: zero)."""
    angles: dict[str, float] = {}
    if robot.srdf is not None and robot.posture_name is not None:
        root = ET.parse(robots_dir / robot.srdf).getroot()
        for state in root.iter("group_state"):
            if state.get("name") != robot.posture_name:
                continue
            for joint in state.iter("joint"):
                values = joint.get("value", "").split()
                if len(values) == 1:
                    angles[joint.get("name", "")] = float(values[0])
        if not angles:
            sys.exit(f"error: {robot.srdf} has no configuration {robot.posture_name!r}")
    angles.update(robot.posture)
    return angles


@dataclass(frozen=True)
class Options:
    """The command line of a peer benchmark."""

    robot: PeerRobot
    ticks: int
    warmup: int
    robots_dir: Path


def parse_options(description: str, argv: Sequence[str] | None = None) -> Options:
    """Parse ``--robot``, ``--ticks``, ``--warmup`` and ``--robots-dir``."""
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--robot", choices=sorted(ROBOTS), default="talos")
    parser.add_argument("--ticks", type=int, default=1000, help="timed ticks")
    parser.add_argument(
        "--warmup", type=int, default=50, help="untimed ticks run first (default 50)"
    )
    parser.add_argument(
        "--robots-dir",
        type=Path,
        default=None,
        help="example-robot-data's robots folder (default: found on sys.path)",
    )
    args = parser.parse_args(argv)
    if args.ticks < 1 or args.warmup < 0:
        parser.error("--ticks must be positive and --warmup non-negative")
    return Options(ROBOTS[args.robot], args.ticks, args.warmup, robots_directory(args.robots_dir))


def run_ticks(
    tick: Callable[[], bool], advance: Callable[[], None], options: Options
) -> dict[str, Any]:
    """Run warm-up then timed ticks; return the timing summary.

    Parameters
    ----------
    tick
        The timed work of one control tick (state update, dynamics, tasks, QP, solve);
        returns whether the QP was solved.
    advance
        The untimed step to the next state (integration of the solved accelerations).
    options
        Tick counts.
    """
    for _ in range(options.warmup):
        tick()
        advance()
    durations = np.empty(options.ticks)
    failures = 0
    for k in range(options.ticks):
        start = time.perf_counter()
        solved = tick()
        durations[k] = time.perf_counter() - start
        failures += not solved
        advance()
    milliseconds = 1e3 * durations
    return {
        "tick_ms_median": round(float(np.median(milliseconds)), 4),
        "tick_ms_p99": round(float(np.percentile(milliseconds, 99)), 4),
        "ticks": options.ticks,
        "failed_ticks": failures,
    }


def emit(record: dict[str, Any]) -> None:
    """Print the one JSON line that is the benchmark's result."""
    print(json.dumps(record), flush=True)
