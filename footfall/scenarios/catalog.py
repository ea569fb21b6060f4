"""Load and run any scenario file, walking or running, by its ``kind``."""

from __future__ import annotations

from pathlib import Path

from footfall.scenarios.common import KINDS, read_scenario_file
from footfall.scenarios.config import Table
from footfall.scenarios.running import RunningScenario, load_running_scenario
from footfall.scenarios.stand_push import BalanceScenario, load_balance_scenario
from footfall.scenarios.transition import TransitionScenario, load_transition_scenario
from footfall.scenarios.walking import WalkingScenario, load_walking_scenario
from footfall.scenarios.whole_body import WholeBodyWalkScenario, load_whole_body_scenario


def scenario_kind(source: str | Path) -> str:
    """Return the ``kind`` of a built-in name or file path."""
    data, _ = read_scenario_file(source)
    return Table(data, "").choice("kind", KINDS, "walking")


Scenario = (
    WalkingScenario | RunningScenario | TransitionScenario | BalanceScenario | WholeBodyWalkScenario
)
"""Any scenario footfall can simulate."""


def load_scenario(source: str | Path, robot: str | None = None) -> Scenario:
    """Read a scenario of any kind by built-in name or file path.

    ``robot`` overrides the robot of a balance or whole-body scenario.
    """
    kind = scenario_kind(source)
    if kind == "balance":
        return load_balance_scenario(source, robot)
    if kind == "whole-body-walk":
        return load_whole_body_scenario(source, robot)
    if kind == "running":
        return load_running_scenario(source)
    if kind == "transition":
        return load_transition_scenario(source)
    return load_walking_scenario(source)
