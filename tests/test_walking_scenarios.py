from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from footfall.cli import main
from footfall.errors import ScenarioError
from footfall.scenarios.common import builtin_scenarios
from footfall.scenarios.experiment import Run
from footfall.scenarios.registry import load_scenario
from footfall.scenarios.walking import WalkingScenario

CRATER = (Path(__file__).resolve().parents[1] / "footfall/scenarios/data/crater.toml").read_text()


@pytest.fixture(scope="module")
def crater_run() -> Run:
    (run,) = WalkingScenario.from_file("crater").run().runs
    return run


@pytest.fixture(scope="module")
def crater_metrics(crater_run: Run) -> dict[str, object]:
    return crater_run.metrics


def test_crater_leans_into_the_lateral_force(crater_run: Run) -> None:
    # From 4.75 s (a second after the last push) to the force's end at 6.75 s, the robot
    # leans into the unknown lateral force F = 58.86 N: the observer's estimate (5.75)
    # shifts the DCM and VRP references by -(b^2/m) F (5.79), so the CoM runs that far
    # beside the planned footholds, and the point feet stay on the plan. Without leaning,
    # step adjustment instead moves every foothold ~44 cm sideways; with a slow observer
    # the CoM leans half as far.
    scenario = WalkingScenario.from_file("crater")
    force, mass = 58.86, scenario.parameters.mass  # [N], [kg]
    b_squared = scenario.parameters.dz_vrp / 9.81  # b^2 = dz_vrp / g [s^2] (5.21)
    log = crater_run.log
    feet = log["footholds"]
    planned = log["planned_footholds"][: len(feet)]
    landed = (log["touchdown_times"][: len(feet)] > 4.75) & (
        log["touchdown_times"][: len(feet)] <= 6.75
    )
    assert landed.sum() == 4
    np.testing.assert_allclose(feet[landed, 1], planned[landed, 1], atol=0.01)  # [m]
    window = (log["time"] > 4.75) & (log["time"] < 6.75)
    lean = log["com"][window, 1].mean() - planned[landed, 1].mean()
    assert lean == pytest.approx(-b_squared * force / mass, abs=0.01)  # [m], -8.0 cm
    np.testing.assert_allclose(log["force_estimate"][window][-1], [0.0, force, 0.0], atol=0.5)


def test_crater_is_walked_without_a_fall(crater_metrics: dict[str, object]) -> None:
    assert crater_metrics["fell"] is False
    assert crater_metrics["steps_taken"] == 22  # and the closing one
    assert crater_metrics["duration_s"] == pytest.approx(12.5)


def test_point_mass_lean_observer_lags_a_ramp_by_rate_over_gain() -> None:
    # The observer (5.70)-(5.75) is first order in the force: against a force rising at
    # 15 N/s its estimate lags by rate / k_F = 1.5 N once the start transient (1/k_F =
    # 0.1 s) has died out. The walker leans into the growing force without falling.
    scenario = WalkingScenario.from_file("point-mass-lean")
    (run,) = scenario.run().runs
    assert run.metrics["fell"] is False
    log = run.log
    ramp = (log["time"] > 2.0) & (log["time"] < 11.0)
    lag = log["perturbation"][ramp, 1] - log["force_estimate"][ramp, 1]
    np.testing.assert_allclose(lag, 15.0 / scenario.parameters.observer_gain, atol=0.01)  # [N]
    np.testing.assert_allclose(log["force_estimate"][ramp][:, [0, 2]], 0.0, atol=0.01)


def test_crater_falls_with_a_step_adjustment_capped_at_0_6_m() -> None:
    # The second push needs a 1.01 m adjustment; the thesis's point foot has no cap.
    scenario = WalkingScenario.from_file("crater")
    capped = replace(scenario, parameters=replace(scenario.parameters, max_adjustment=0.6))
    metrics = capped.run().metrics
    assert metrics["fell"] is True
    assert metrics["duration_s"] == pytest.approx(4.07, abs=0.01)  # [s]
    assert metrics["recovery_steps"] is None  # a fallen walker has not recovered


def test_crater_footholds_are_back_on_the_plan_within_3_steps(
    crater_metrics: dict[str, object],
) -> None:
    recovery = crater_metrics["recovery_steps"]
    assert isinstance(recovery, int)
    assert recovery <= 3


def test_simulate_command_writes_metrics_and_plots(tmp_path: Path) -> None:
    scenario = tmp_path / "short.toml"
    scenario.write_text(
        CRATER.replace("steps = 22", "steps = 2").replace('name = "crater"', 'name = "short"')
    )
    assert main(["simulate", str(scenario), "--out", str(tmp_path / "out"), "--quiet"]) == 0
    for name in (
        "metrics.json",
        "log.npz",
        "dcm_ecmp.png",
        "terrain_views.png",
        "force_estimate.png",
    ):
        assert (tmp_path / "out" / name).is_file()


def write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "bad.toml"
    path.write_text(text)
    return path


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (("steps = 22", "steps = 22\nstepz = 3"), "unknown key 'plan.stepz'"),
        (("mass = 60.0", ""), "missing key 'model.mass'"),
        (("dz_vrp = 0.8", 'dz_vrp = "high"'), "'model.dz_vrp' must be float"),
        (("dz_vrp = 0.8", "dz_vrp = -0.8"), "dz_vrp must be positive"),
        (("dcm_gain = 4.0", "dcm_gain = 0.0"), "dcm_gain must be positive"),
        (("steps = 22", "steps = -1"), "steps must be >= 0"),
        (("step_duration = 0.5", "step_duration = 0.0"), "step_duration must be positive"),
        (('type = "crater"', 'type = "volcano"'), "'terrain.type' must be one of"),
        (("end = 6.75", "end = 1.0"), "must end after it starts"),
        (("[model]", "[model"), "not valid TOML"),
    ],
)
def test_malformed_scenarios_name_the_problem(
    tmp_path: Path, edit: tuple[str, str], message: str
) -> None:
    with pytest.raises(ScenarioError, match=message.replace("(", r"\(").replace(")", r"\)")):
        WalkingScenario.from_file(write(tmp_path, CRATER.replace(*edit, 1)))


def test_builtin_scenarios_load() -> None:
    assert "crater" in builtin_scenarios()
    for name in builtin_scenarios():
        load_scenario(name)
    with pytest.raises(ScenarioError, match="unknown scenario"):
        WalkingScenario.from_file("no-such-walk")


def test_push_envelope_brackets_the_survivable_push() -> None:
    from dataclasses import replace

    import numpy as np

    from footfall.scenarios.push_envelope import push_envelope, survives
    from footfall.sim import Push

    scenario = replace(WalkingScenario.from_file("point-mass-stairs"), duration=6.0)
    (entry,) = push_envelope(
        scenario,
        scenario.push_moments(4, ("mid-single",)),
        max_speed=2.0,
        iterations=3,
        settle_time=2.0,
        selected_directions=("left",),
        workers=1,
    )
    assert 0.0 < entry.survived < entry.failed <= 2.0
    assert entry.failed - entry.survived == pytest.approx(2.0 / 2**3)
    push_time = 2.0 + 0.5 * 0.5
    left = np.array([0.0, 1.0, 0.0])
    assert survives(scenario, Push(push_time, entry.survived * left), 2.0)
    assert not survives(scenario, Push(push_time, entry.failed * left), 2.0)
