from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from footfall.cli import main
from footfall.errors import InvalidInputError, ScenarioError
from footfall.running import design_gait
from footfall.scenarios.common import builtin_scenarios
from footfall.scenarios.max_down_force import max_down_force, survives_down_force
from footfall.scenarios.registry import load_scenario, scenario_kind
from footfall.scenarios.running import RunningScenario
from footfall.sim import ForceWindow

DATA = Path(__file__).resolve().parents[1] / "footfall/scenarios/data"
RUNNING = ("run-perturbed", "stepping-stones", "force-focus", "sharp-turn", "speed-ramp")
# and the walk-to-run transition of walk-run-walk


def test_running_scenarios_are_built_in() -> None:
    names = builtin_scenarios()
    for name in RUNNING:
        assert name in names
        assert scenario_kind(name) == "running"
        load_scenario(name)


def test_stepping_stones_are_hit_and_a_lateral_force_is_recovered_from() -> None:
    nominal, pushed = RunningScenario.from_file("stepping-stones").run().runs
    assert nominal.metrics["fell"] is False
    assert nominal.metrics["stones_missed"] == 0
    errors = np.linalg.norm(
        (nominal.log["footholds"] - nominal.log["desired_footholds"])[:, :2], axis=1
    )
    assert errors[1:].max() < 0.03  # [m] after the first, the control variable from the
    assert errors[0] < 0.1  # start state; stones have a 10 cm half side
    # Fig. 6.11: under 30 N sideways the footholds leave the stones to keep the runner up;
    # one step after the force ends they are back, and the legs never cross.
    assert pushed.metrics["fell"] is False
    assert pushed.metrics["stones_missed"] > 0
    assert pushed.metrics["recovery_steps"] == 1
    assert pushed.metrics["min_lateral_clearance_m"] >= 0.05 - 1e-9  # the margin


def test_sharp_turn_legs_cross_only_without_avoidance() -> None:
    result = RunningScenario.from_file("sharp-turn").run()
    clearance = {run.name: run.metrics["min_lateral_clearance_m"] for run in result.runs}
    assert all(run.metrics["fell"] is False for run in result.runs)
    assert clearance["avoidance"] > 0.0
    assert clearance["no-avoidance"] < 0.0


def test_force_focus_start_up_transient_is_fig_6_12s() -> None:
    # Thesis: "the initial range of deviation is about 22 mm, while for stationary running
    # it is about 6 mm"; the steady range here is 3.9 mm, with the heights of Fig. 6.10's
    # runs that the text leaves open (docs/force-focusing.md). Without focusing (6.35) the
    # rays spread by centimetres.
    (run,) = RunningScenario.from_file("force-focus").run().runs
    spread = run.metrics["intersection_spread_m"]
    assert spread["initial"] == pytest.approx(0.022, rel=0.3)  # [m]
    assert 0.003 < spread["steady_state"] < 0.006  # [m]
    assert spread["initial"] > 3.0 * spread["steady_state"]
    assert run.log["intersection_deviation"].shape[1] == 3


def test_run_perturbed_recovers_along_every_axis_without_crossing_legs() -> None:
    runs = {run.name: run for run in RunningScenario.from_file("run-perturbed").run().runs}
    assert set(runs) == {"x", "y", "z"}
    for run in runs.values():
        assert run.metrics["fell"] is False
        assert run.metrics["min_lateral_clearance_m"] >= 0.05 - 1e-9  # Fig. 6.7, the margin
        assert run.metrics["recovery_steps"] is not None
        assert run.metrics["recovery_steps"] <= 3
    assert runs["z"].metrics["recovery_steps"] == 0  # a vertical force moves no foothold


def test_max_down_force_at_the_thesis_stance_time() -> None:
    # Sec. 6.8.1: the runner withstands -750 N (1.5 x its weight), beyond which its CoM hits
    # the ground. With the one stance time the section states (150 ms, Fig. 6.12) the
    # limit here is 922 N; with 250 ms it is 453 N (docs/max-down-force.md).
    scenario = RunningScenario.from_file("run-perturbed")
    first = scenario.variants[0]
    fast = replace(first, parameters=replace(first.parameters, stance_time=0.15))
    short = replace(scenario, variants=(fast,))
    assert survives_down_force(short, 750.0, 4.0, 4.0)
    assert not survives_down_force(short, 1000.0, 4.0, 4.0)
    assert not survives_down_force(replace(scenario, variants=(first,)), 750.0, 4.0, 4.0)


def test_a_fallen_runner_reports_no_recovery() -> None:
    scenario = RunningScenario.from_file("run-perturbed")
    push = (ForceWindow(1.0, 3.0, np.array([0.0, 0.0, -1000.0])),)
    down = replace(scenario.variants[0], perturbations=push)
    (run,) = replace(scenario, variants=(down,), duration=3.0).run().runs
    assert run.metrics["fell"] is True
    assert run.metrics["fall_reason"] == "CoM too close to the ground"
    assert run.metrics["recovery_steps"] is None


def test_max_down_force_refuses_a_bound_that_is_not_a_positive_force(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    scenario = RunningScenario.from_file("run-perturbed")
    with pytest.raises(InvalidInputError, match="upper bound must be a positive, finite force"):
        max_down_force(scenario, upper=-100.0)
    out = tmp_path / "out"
    assert main(["max-down-force", "--upper", "-100", "--out", str(out)]) == 2
    assert "upper bound" in capsys.readouterr().err
    assert not out.exists()


def test_speed_ramp_reaches_5_mps_with_the_designed_gait() -> None:
    # Sec. 6.8.2's ramp (0 to 5 m/s in 3 s) on the point mass: after it, each stride covers
    # 5 m/s x its duration, and stance time and flight follow (6.47)-(6.52) at 5 m/s.
    scenario = RunningScenario.from_file("speed-ramp")
    design = scenario.variants[0].parameters.gait_design
    assert design is not None
    (run,) = scenario.run().runs
    assert run.metrics["fell"] is False
    steps = run.metrics["per_step"]
    late = np.array(steps["touchdown_time_s"]) > 4.0
    gait = design_gait(5.0, design)
    np.testing.assert_allclose(
        np.array(steps["stance_time_s"])[late], gait.stance_time, atol=1.5e-3
    )
    np.testing.assert_allclose(np.array(steps["flight_time_s"])[late], gait.flight_time, atol=3e-3)
    stance = run.log["in_stance"][:, 0] > 0.5
    touchdowns = np.nonzero(stance[1:] & ~stance[:-1])[0] + 1
    times, x = run.log["time"][touchdowns], run.log["com"][touchdowns, 0]
    strides = np.diff(x) / np.diff(times)
    np.testing.assert_allclose(strides[times[1:] > 4.5], 5.0, atol=0.05)  # [m/s]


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
