"""The registry of experiment kinds: a scenario file's ``kind`` → its :class:`Experiment`.

A new kind is one file with an :class:`~footfall.scenarios.experiment.Experiment` subclass
and one line here.
"""

from __future__ import annotations

from pathlib import Path

from footfall.errors import ScenarioError
from footfall.scenarios.experiment import Experiment, load_experiment, open_scenario_file
from footfall.scenarios.running import RunningScenario
from footfall.scenarios.stand import BalanceScenario
from footfall.scenarios.stand_reach import StandReachScenario
from footfall.scenarios.transition import TransitionScenario
from footfall.scenarios.walking import WalkingScenario
from footfall.scenarios.whole_body_run import WholeBodyRunScenario
from footfall.scenarios.whole_body_walk import WholeBodyWalkScenario

KINDS: dict[str, type[Experiment]] = {
    kind.kind: kind
    for kind in (
        WalkingScenario,
        RunningScenario,
        TransitionScenario,
        BalanceScenario,
        WholeBodyWalkScenario,
        StandReachScenario,
        WholeBodyRunScenario,
    )
}
"""Every experiment kind by the name a scenario file's ``kind`` key gives it."""


def experiment_kind(name: str) -> type[Experiment]:
    """Return the experiment class of a kind's name.

    Raises
    ------
    ScenarioError
        No such kind; the message lists the known ones.
    """
    try:
        return KINDS[name]
    except KeyError:
        raise ScenarioError(f"'kind' must be one of {tuple(KINDS)}, got {name!r}") from None


def scenario_kind(source: str | Path) -> str:
    """Return the ``kind`` of a built-in name or file path (checked to be known)."""
    kind, _ = open_scenario_file(source)
    return experiment_kind(kind).kind


def load_scenario(source: str | Path, robot: str | None = None) -> Experiment:
    """Read a scenario of any kind by built-in name or file path.

    ``robot`` replaces the robot of a whole-body scenario; point-mass kinds refuse one.

    Raises
    ------
    ScenarioError
        The file is missing or malformed (the message names the key), or its kind unknown.
    """
    kind, file = open_scenario_file(source)
    return load_experiment(experiment_kind(kind), source, file, robot)
