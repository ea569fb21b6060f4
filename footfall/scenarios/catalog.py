"""Load and run any scenario file, walking or running, by its ``kind``."""

from __future__ import annotations

from pathlib import Path

from footfall.scenarios.common import KINDS, read_scenario_file
from footfall.scenarios.config import Table
from footfall.scenarios.running import RunningScenario, load_running_scenario
from footfall.scenarios.transition import TransitionScenario, load_transition_scenario
from footfall.scenarios.walking import WalkingScenario, load_walking_scenario


def scenario_kind(source: str | Path) -> str:
    """Return the ``kind`` of a built-in name or file path."""
    data, _ = read_scenario_file(source)
    return Table(data, "").choice("kind", KINDS, "walking")


def load_scenario(source: str | Path) -> WalkingScenario | RunningScenario | TransitionScenario:
    """Read a walking, running or transition scenario by built-in name or file path."""
    kind = scenario_kind(source)
    if kind == "running":
        return load_running_scenario(source)
    if kind == "transition":
        return load_transition_scenario(source)
    return load_walking_scenario(source)
