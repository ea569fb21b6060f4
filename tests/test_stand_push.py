import numpy as np
import pytest

from footfall.errors import ScenarioError
from footfall.scenarios.push_envelope import push_envelope, survives
from footfall.scenarios.registry import load_scenario
from footfall.scenarios.stand import PUSH_TIME, BalanceScenario
from footfall.sim import Push


def test_stand_push_loads_for_both_robots_and_refuses_unknown_ones() -> None:
    for robot in ("talos", "g1"):
        scenario = load_scenario("stand-push", robot)
        assert isinstance(scenario, BalanceScenario)
        assert scenario.robot == robot
        assert len(scenario.perturbations) == 4
    with pytest.raises(ScenarioError, match="unknown robot 'asimo'"):
        load_scenario("stand-push", "asimo")


def test_talos_survives_the_first_push() -> None:
    scenario = BalanceScenario.from_file("stand-push", "talos").with_duration(3.0)
    metrics = scenario.run().metrics
    assert metrics["fell"] is False
    assert metrics["qp_failures"] == 0
    assert metrics["com_error_max_m"] > 0.001  # the push did move the CoM


def test_standing_envelope_brackets_a_fall() -> None:
    scenario = BalanceScenario.from_file("stand-push", "talos")
    upper = 200.0 / scenario.mass  # [m/s]: a 200 N s impulse
    (entry,) = push_envelope(
        scenario,
        scenario.push_moments(None, None),
        max_speed=upper,
        iterations=1,
        selected_directions=("forward",),
        workers=1,
    )
    assert entry.phase == "standing"
    assert entry.failed == pytest.approx(upper) or entry.failed == pytest.approx(upper / 2)
    clean = scenario.perturbed((), scenario.duration)
    forward = np.array([1.0, 0.0, 0.0])
    assert survives(clean, Push(PUSH_TIME, entry.survived * forward), 3.0) or (
        entry.survived == 0.0
    )
    assert not survives(clean, Push(PUSH_TIME, entry.failed * forward), 3.0)
