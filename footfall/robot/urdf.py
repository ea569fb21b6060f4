"""The URDF text both the controller's model and the MuJoCo world are built from.

One reading for both, so that they agree: the robot's URDF without visual and collision
elements (the dynamics need only the links' inertias; dropping the meshes makes loading
fast and independent of mesh files), its inertias checked as MuJoCo checks them and, where
the description asks for it, repaired (:mod:`footfall.robot.inertia`).
"""

from __future__ import annotations

import logging
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

from footfall.errors import InertiaError, RobotModelError
from footfall.robot.description import RobotDescription, robot_file
from footfall.robot.inertia import InertiaRepair, inertia_problems, repair_inertias

logger = logging.getLogger(__name__)


@dataclass(frozen=True)
class DynamicsUrdf:
    """A robot's dynamics-only URDF.

    Attributes
    ----------
    text
        The URDF, without visuals and collisions, its inertias repaired if asked.
    path
        The file it was read from.
    repairs
        What the inertia repair changed, link by link (empty when nothing was repaired).
    """

    text: str
    path: Path
    repairs: tuple[InertiaRepair, ...]

    @property
    def total_mass(self) -> float:
        """Sum of the links' masses [kg]."""
        root = ET.fromstring(self.text)
        return sum(float(mass.get("value", 0.0)) for mass in root.iter("mass"))


def dynamics_urdf(description: RobotDescription) -> DynamicsUrdf:
    """Return the robot's URDF without visual and collision elements, inertias checked.

    The repairs, if any, are also logged (logger ``footfall.robot.urdf``, level INFO).

    Raises
    ------
    RobotModelError
        The URDF is missing or not valid XML.
    InertiaError
        A link's inertia is one MuJoCo refuses and the description does not ask for
        ``repair_inertias``; the message names each such link and why.
    """
    path = robot_file(description.urdf)
    try:
        root = ET.fromstring(path.read_text())
    except (OSError, ET.ParseError) as error:
        raise RobotModelError(
            f"cannot read the URDF of {description.name} at {path}: {error}"
        ) from error
    for link in root.findall("link"):
        for tag in ("visual", "collision"):
            for element in link.findall(tag):
                link.remove(element)
    repairs: tuple[InertiaRepair, ...] = ()
    if description.repair_inertias:
        repairs = tuple(repair_inertias(root))
        for repair in repairs:
            logger.info("%s: repaired the inertia of %s", description.name, repair)
    else:
        problems = inertia_problems(root)
        if problems:
            raise InertiaError(
                f"the URDF of {description.name} ({path}) has inertias MuJoCo refuses:\n  "
                + "\n  ".join(problems)
                + "\nSet repair_inertias = true in the robot's description file "
                "(RobotDescription.repair_inertias) to repair them minimally, for the "
                "controller and the simulator alike."
            )
    return DynamicsUrdf(ET.tostring(root, encoding="unicode"), path, repairs)
