"""Standing balance under pushes, and the largest push survived (Talos, G1 in MuJoCo).

A push is an impulse on the root body (pelvis/base), instantaneous: the CoM velocity jumps
by ι / m. The envelope bisects the impulse ι [N s] per direction; a push counts as
survived when the robot still stands (CoM above 60 % of its start height) 3 s later.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from footfall.errors import InvalidInputError
from footfall.robot import RobotDescription, RobotModel, get_robot
from footfall.scenarios.balance import BalanceResult, run_balance
from footfall.scenarios.common import open_scenario, perturbations_from, scenario_errors
from footfall.sim.perturbations import Perturbation, Push

DIRECTIONS = {
    "forward": (1.0, 0.0),
    "backward": (-1.0, 0.0),
    "left": (0.0, 1.0),
    "right": (0.0, -1.0),
}
"""Horizontal push directions (x forward, y left)."""


@dataclass(frozen=True)
class PushLimit:
    """Largest impulse survived and smallest that was not [N s] (inf if none failed)."""

    direction: str
    survived: float
    failed: float


def _survives(description: RobotDescription, mass: float, direction: str, impulse: float) -> bool:
    """Return whether the robot (``mass`` [kg]) still stands 3 s after ``impulse`` [N s]."""
    dx, dy = DIRECTIONS[direction]
    speed = impulse / mass
    push = Push(0.5, np.array([speed * dx, speed * dy, 0.0]))
    return not run_balance(description, 3.5, perturbations=(push,)).metrics["fell"]


def standing_push_envelope(
    description: RobotDescription,
    upper: float = 100.0,
    iterations: int = 5,
    directions: tuple[str, ...] = tuple(DIRECTIONS),
) -> list[PushLimit]:
    """Bisect the largest impulse [N s] survived standing, per direction.

    Raises
    ------
    InvalidInputError
        A direction other than those of ``DIRECTIONS``.
    """
    unknown = sorted(set(directions) - set(DIRECTIONS))
    if unknown:
        raise InvalidInputError(f"unknown push directions {unknown}; use {sorted(DIRECTIONS)}")
    mass = RobotModel(description).total_mass  # [kg], once for all trials
    limits = []
    for direction in directions:
        low, high = 0.0, upper
        if _survives(description, mass, direction, upper):
            limits.append(PushLimit(direction, upper, math.inf))
            continue
        for _ in range(iterations):
            mid = 0.5 * (low + high)
            low, high = (mid, high) if _survives(description, mass, direction, mid) else (low, mid)
        limits.append(PushLimit(direction, low, high))
    return limits


@dataclass(frozen=True)
class BalanceScenario:
    """A ``kind = "balance"`` scenario file: a robot standing in MuJoCo, perturbed."""

    name: str
    description: str
    robot: str
    duration: float
    perturbations: tuple[Perturbation, ...]


def load_balance_scenario(source: str | Path, robot: str | None = None) -> BalanceScenario:
    """Read a balance scenario by built-in name or path; ``robot`` overrides its robot."""
    root, _ = open_scenario(source, "balance")
    with scenario_errors(source):
        file_robot = root.get("robot", str, "talos")
        perturbations = perturbations_from(root.get("perturbation", list, []))
        scenario = BalanceScenario(
            name=root.get("name", str, Path(str(source)).stem),
            description=root.get("description", str, ""),
            robot=robot or file_robot,
            duration=root.get("duration", float),
            perturbations=perturbations,
        )
        get_robot(scenario.robot)  # an unknown robot fails here, by name
        root.finish()
    return scenario


def run_balance_scenario(scenario: BalanceScenario) -> BalanceResult:
    """Simulate the scenario."""
    return run_balance(
        get_robot(scenario.robot), scenario.duration, perturbations=scenario.perturbations
    )
