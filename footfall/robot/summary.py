"""One line per built-in robot, for a listing such as ``footfall robots``."""

from __future__ import annotations

from dataclasses import dataclass

from footfall.robot.description import ROBOTS, RobotDescription
from footfall.robot.urdf import dynamics_urdf


@dataclass(frozen=True)
class RobotSummary:
    """A robot in a line.

    Attributes
    ----------
    name
        Its name (``--robot NAME``).
    urdf
        The URDF's path as its description gives it.
    mass
        Total mass of its links [kg], after any inertia repair.
    sole_length, sole_width
        Of its sole rectangle [m].
    repaired_links
        How many links' inertias were repaired.
    """

    name: str
    urdf: str
    mass: float
    sole_length: float
    sole_width: float
    repaired_links: int

    def __str__(self) -> str:
        repaired = f", {self.repaired_links} inertias repaired" if self.repaired_links else ""
        return (
            f"{self.name:8s} {self.mass:6.1f} kg  {self.sole_length:.3f} × "
            f"{self.sole_width:.3f} m  {self.urdf}{repaired}"
        )


def summarize(description: RobotDescription) -> RobotSummary:
    """Return the robot's summary (reads its URDF, builds no model).

    Raises
    ------
    RobotModelError
        The URDF is missing, or has inertias MuJoCo refuses and no repair is asked for.
    """
    urdf = dynamics_urdf(description)
    sole = description.sole
    return RobotSummary(
        description.name,
        description.urdf,
        urdf.total_mass,
        sole.front + sole.back,
        2.0 * sole.half_width,
        len(urdf.repairs),
    )


def robot_summaries() -> list[RobotSummary]:
    """Return the summaries of the built-in robots, by name."""
    return [summarize(ROBOTS[name]) for name in sorted(ROBOTS)]
