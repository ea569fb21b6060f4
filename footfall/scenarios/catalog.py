"""Load and run any scenario file, walking or running, by its ``kind``."""

from __future__ import annotations

from pathlib import Path

from footfall.scenarios.common import read_scenario_file
from footfall.scenarios.config import Table
from footfall.scenarios.running import RunningScenario, load_running_scenario
from footfall.scenarios.walking import WalkingScenario, load_walking_scenario


def scenario_kind(source: str | Path) -> str:
    """Return ``"walking"`` or ``"running"`` for a built-in name or file path."""
    data, _ = read_scenario_file(source)
    return Table(data, "").choice("kind", ("walking", "running"), "walking")


def load_scenario(source: str | Path) -> WalkingScenario | RunningScenario:
    """Read a walking or running scenario by built-in name or file path."""
    if scenario_kind(source) == "running":
        return load_running_scenario(source)
    return load_walking_scenario(source)
