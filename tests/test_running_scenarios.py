from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from footfall.cli import main
from footfall.errors import ScenarioError
from footfall.scenarios.common import builtin_scenarios
from footfall.scenarios.max_down_force import max_down_force, survives_down_force
from footfall.scenarios.registry import load_scenario, scenario_kind
from footfall.scenarios.running import RunningScenario

DATA = Path(__file__).resolve().parents[1] / "footfall/scenarios/data"
RUNNING = ("run-perturbed", "stepping-stones", "force-focus", "sharp-turn", "speed-ramp")
# and the walk-to-run transition of walk-run-walk


def test_running_scenarios_are_built_in() -> None:
    names = builtin_scenarios()
    for name in RUNNING:
        assert name in names
        assert scenario_kind(name) == "running"
        load_scenario(name)


def test_stepping_stones_are_hit() -> None:
    scenario = RunningScenario.from_file("stepping-stones")
    scenario = replace(scenario, variants=scenario.variants[:1], duration=3.5)
    (run,) = scenario.run().runs
    assert run.metrics["fell"] is False
    assert run.metrics["foothold_error_max_m"] < 0.03  # [m], stones have a 10 cm half side


def test_sharp_turn_legs_cross_only_without_avoidance() -> None:
    result = RunningScenario.from_file("sharp-turn").run()
    clearance = {run.name: run.metrics["min_lateral_clearance_m"] for run in result.runs}
    assert all(run.metrics["fell"] is False for run in result.runs)
    assert clearance["avoidance"] > 0.0
    assert clearance["no-avoidance"] < 0.0


def test_force_focus_reports_the_intersection_spread() -> None:
    scenario = replace(RunningScenario.from_file("force-focus"), duration=3.0)
    (run,) = scenario.run().runs
    spread = run.metrics["intersection_spread_m"]
    assert 0.0 < spread["steady_state"] < 0.03  # [m]: forces focused on the foot
    assert run.log["intersection_deviation"].shape[1] == 3


def test_run_perturbed_z_returns_to_its_limit_cycle(tmp_path: Path) -> None:
    scenario = RunningScenario.from_file("run-perturbed")
    z_only = replace(scenario, variants=scenario.variants[2:], duration=9.0)
    (run,) = z_only.run().runs
    assert run.metrics["fell"] is False
    assert run.metrics["recovery_steps"] is not None
    assert run.metrics["recovery_steps"] <= 2


def test_max_down_force_bisection_brackets_a_fall() -> None:
    scenario = RunningScenario.from_file("run-perturbed")
    short = replace(scenario, variants=scenario.variants[:1])
    result = max_down_force(short, upper=1600.0, iterations=2, start=1.0, hold=2.0)
    assert result.failed - result.survived == pytest.approx(400.0)
    assert survives_down_force(short, result.survived, 1.0, 2.0)
    assert not survives_down_force(short, result.failed, 1.0, 2.0)


def test_simulate_running_writes_plots(tmp_path: Path) -> None:
    text = (DATA / "force-focus.toml").read_text().replace("duration = 5.0", "duration = 1.5")
    path = tmp_path / "ff.toml"
    path.write_text(text)
    assert main(["simulate", str(path), "--out", str(tmp_path / "out"), "--quiet"]) == 0
    for name in (
        "metrics.json",
        "log.npz",
        "running_phase.png",
        "running_footholds.png",
        "running_steps.png",
        "force_focus.png",
    ):
        assert (tmp_path / "out" / name).is_file()


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (("stance_time = 0.25", "stance_time = 0.0"), "stance_time must be positive"),
        (("apex_height = 1.03", "apex_height = 0.9"), "apex_height"),
        (("preview = 4", "preview = 1"), "N >= 2"),
        (("speeds = [1.5, 1.5]", "speeds = [1.5]"), "speeds"),
        (('type = "joystick"', 'type = "mouse"'), "'reference.type' must be one of"),
        (("mass = 50.0", "mass = 50.0\nheight = 1.8"), "unknown key 'model.height'"),
    ],
)
def test_malformed_running_scenarios_name_the_problem(
    tmp_path: Path, edit: tuple[str, str], message: str
) -> None:
    path = tmp_path / "bad.toml"
    path.write_text((DATA / "run-perturbed.toml").read_text().replace(*edit, 1))
    with pytest.raises(ScenarioError, match=message):
        RunningScenario.from_file(path)


def test_walking_loader_refuses_running_files() -> None:
    from footfall.scenarios.walking import WalkingScenario

    with pytest.raises(ScenarioError, match="is a running scenario, not a walking one"):
        WalkingScenario.from_file("run-perturbed")
    assert np.isfinite(RunningScenario.from_file("speed-ramp").duration)


def test_walk_run_walk_transitions_without_a_fall() -> None:
    from footfall.scenarios.transition import TransitionScenario

    result = TransitionScenario.from_file("walk-run-walk").run()
    log, metrics = result.log, result.metrics
    assert metrics["fell"] is False
    assert len(metrics["switch_times_s"]) == 2  # walk → run → walk
    assert metrics["max_run_speed_mps"] > 2.0
    assert metrics["final_speed_mps"] < 0.05  # at rest at the end
    assert metrics["min_lateral_margin_m"] > 0.05  # left and right keep alternating
    assert metrics["max_step_m"] < 1.5
    modes = log["mode"][:, 0]
    assert set(np.unique(modes)) == {0.0, 1.0, 2.0}
