from dataclasses import replace

import pytest

from footfall.errors import ScenarioError
from footfall.robot import TALOS, RobotModel
from footfall.scenarios.catalog import load_scenario
from footfall.scenarios.stand_push import (
    BalanceScenario,
    _survives,
    run_balance_scenario,
    standing_push_envelope,
)


def test_stand_push_loads_for_both_robots_and_refuses_unknown_ones() -> None:
    for robot in ("talos", "g1"):
        scenario = load_scenario("stand-push", robot)
        assert isinstance(scenario, BalanceScenario)
        assert scenario.robot == robot
        assert len(scenario.perturbations) == 4
    with pytest.raises(ScenarioError, match="unknown robot 'asimo'"):
        load_scenario("stand-push", "asimo")


def test_talos_survives_the_first_push() -> None:
    scenario = load_scenario("stand-push", "talos")
    assert isinstance(scenario, BalanceScenario)
    result = run_balance_scenario(replace(scenario, duration=3.0))
    assert result.metrics["fell"] is False
    assert result.metrics["qp_failures"] == 0
    assert result.metrics["com_error_max_m"] > 0.001  # the push did move the CoM


def test_standing_envelope_brackets_a_fall() -> None:
    (limit,) = standing_push_envelope(TALOS, upper=200.0, iterations=1, directions=("forward",))
    assert limit.failed == pytest.approx(200.0) or limit.failed == pytest.approx(100.0)
    mass = RobotModel(TALOS).total_mass
    assert _survives(TALOS, mass, "forward", limit.survived) or limit.survived == 0.0
    assert not _survives(TALOS, mass, "forward", limit.failed)
