"""Standing balance under pushes, and the largest push survived (Talos, G1 in MuJoCo).

A push is a force pulse on the root body (pelvis/base) of 0.1 s; its impulse [N s] is the
force times the duration. The envelope bisects the impulse per direction; a push counts
as survived when the robot still stands (CoM above 60 % of its start height) 3 s later.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from footfall.robot import RobotDescription, get_robot
from footfall.scenarios.balance import BalanceResult, ForcePulse, run_balance
from footfall.scenarios.common import open_scenario, scenario_errors
from footfall.scenarios.config import Table

PULSE = 0.1
"""Duration of a push [s]."""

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


def _survives(description: RobotDescription, direction: str, impulse: float) -> bool:
    dx, dy = DIRECTIONS[direction]
    force = impulse / PULSE
    pulse = ForcePulse(0.5, PULSE, (force * dx, force * dy, 0.0))
    return not run_balance(description, 3.5, pushes=(pulse,)).metrics["fell"]


def standing_push_envelope(
    description: RobotDescription,
    upper: float = 100.0,
    iterations: int = 5,
    directions: tuple[str, ...] = tuple(DIRECTIONS),
) -> list[PushLimit]:
    """Bisect the largest impulse [N s] survived standing, per direction."""
    limits = []
    for direction in directions:
        low, high = 0.0, upper
        if _survives(description, direction, upper):
            limits.append(PushLimit(direction, upper, math.inf))
            continue
        for _ in range(iterations):
            mid = 0.5 * (low + high)
            low, high = (mid, high) if _survives(description, direction, mid) else (low, mid)
        limits.append(PushLimit(direction, low, high))
    return limits


@dataclass(frozen=True)
class BalanceScenario:
    """A ``kind = "balance"`` scenario file: a robot standing in MuJoCo under pushes."""

    name: str
    description: str
    robot: str
    duration: float
    pushes: tuple[ForcePulse, ...]


def load_balance_scenario(source: str | Path, robot: str | None = None) -> BalanceScenario:
    """Read a balance scenario by built-in name or path; ``robot`` overrides its robot."""
    root, _ = open_scenario(source, "balance")
    with scenario_errors(source):
        file_robot = root.get("robot", str, "talos")
        pushes = []
        for i, item in enumerate(root.get("push", list, [])):
            table = Table(item, f"push[{i}]")
            fx, fy, fz = table.vector("force", 3)
            pushes.append(
                ForcePulse(
                    table.get("time", float), table.get("duration", float, PULSE), (fx, fy, fz)
                )
            )
            table.finish()
        scenario = BalanceScenario(
            name=root.get("name", str, Path(str(source)).stem),
            description=root.get("description", str, ""),
            robot=robot or file_robot,
            duration=root.get("duration", float),
            pushes=tuple(pushes),
        )
        get_robot(scenario.robot)  # an unknown robot fails here, by name
        root.finish()
    return scenario


def run_balance_scenario(scenario: BalanceScenario) -> BalanceResult:
    """Simulate the scenario."""
    return run_balance(get_robot(scenario.robot), scenario.duration, pushes=scenario.pushes)
