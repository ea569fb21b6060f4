"""The experiment protocol: registry, dispatch, one bisection, one reader per parameter set."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from footfall.cli import main
from footfall.errors import InvalidInputError, ScenarioError
from footfall.footsteps import straight_walk
from footfall.scenarios import registry
from footfall.scenarios.bisection import bisect_limit
from footfall.scenarios.common import builtin_scenarios, walking_parameters_from
from footfall.scenarios.config import Table
from footfall.scenarios.experiment import (
    PLAIN,
    Experiment,
    ExperimentResult,
    Run,
    RunOptions,
    ScenarioFile,
)
from footfall.scenarios.push_envelope import step_moments
from footfall.scenarios.registry import KINDS, load_scenario, scenario_kind
from footfall.scenarios.stand import BalanceScenario
from footfall.scenarios.whole_body_walk import WholeBodyWalkScenario
from footfall.walking import WalkingParameters


@pytest.mark.parametrize("threshold", [0.0, 0.137, 0.5, 0.999])
def test_bisection_brackets_the_threshold(threshold: float) -> None:
    tried: list[tuple[float, bool]] = []
    bracket = bisect_limit(
        lambda size: size <= threshold, 1.0, 6, progress=lambda s, ok: tried.append((s, ok))
    )
    assert bracket.survived <= threshold < bracket.failed
    assert bracket.failed - bracket.survived == pytest.approx(1.0 / 2**6)
    assert len(tried) == 7  # the upper bound, then one size per halving
    assert all(ok == (size <= threshold) for size, ok in tried)


def test_bisection_stops_when_the_upper_bound_survives_and_refuses_bad_bounds() -> None:
    bracket = bisect_limit(lambda size: True, 2.0, 5)
    assert (bracket.survived, bracket.failed) == (2.0, math.inf)
    for upper, iterations in ((-1.0, 3), (math.inf, 3), (math.nan, 3), (1.0, -1)):
        with pytest.raises(InvalidInputError, match="bisection"):
            bisect_limit(lambda size: True, upper, iterations)


def test_every_builtin_scenario_loads_as_its_registered_kind() -> None:
    names = builtin_scenarios()
    assert "stand-reach" in names
    kinds = set()
    for name in names:
        scenario = load_scenario(name)
        assert isinstance(scenario, KINDS[scenario_kind(name)])
        kinds.add(scenario.kind)
    assert kinds == set(KINDS)  # every kind has a built-in scenario


def test_an_unknown_kind_is_refused_with_the_known_ones(tmp_path: Path) -> None:
    path = tmp_path / "odd.toml"
    path.write_text('kind = "swimming"\n')
    with pytest.raises(ScenarioError, match=r"'kind' must be one of .*'stand-reach'"):
        load_scenario(path)


def test_point_mass_kinds_refuse_a_robot(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(ScenarioError, match="point mass; it takes no robot"):
        load_scenario("crater", "g1")
    assert main(["simulate", "walk-run-walk", "--robot", "g1", "--quiet"]) == 2
    assert "takes no robot" in capsys.readouterr().err


def test_walking_parameters_have_one_reader_with_the_same_keys_everywhere(tmp_path: Path) -> None:
    control = {"dcm_gain": 2.5, "observer_gain": 7.0, "leaning": False, "preview": 3}
    point_mass = walking_parameters_from(Table(control, "control"), WalkingParameters(60.0, 0.8))
    path = tmp_path / "walk.toml"
    text = Path(registry.__file__).parent.joinpath("data/walk.toml").read_text()
    path.write_text(
        text.replace(
            "dcm_gain = 3.0", "dcm_gain = 2.5\nobserver_gain = 7.0\nleaning = false\npreview = 3"
        )
    )
    whole_body = WholeBodyWalkScenario.from_file(path).parameters
    for key in ("dcm_gain", "observer_gain", "leaning", "preview", "step_adjustment"):
        assert getattr(whole_body, key) == getattr(point_mass, key), key
    # What differs is the model's: the robot's mass, CoM height and reach.
    assert whole_body.mass != point_mass.mass
    assert whole_body.max_adjustment == 0.2  # Talos's description
    assert point_mass.max_adjustment == WalkingParameters(1.0, 1.0).max_adjustment


@dataclass(frozen=True)
class Countdown(Experiment):
    """A kind that exists only in this test: it counts ticks down to zero."""

    kind = "countdown"

    ticks: int

    @classmethod
    def load(cls, file: ScenarioFile, robot: str | None) -> Countdown:
        duration = file.root.get("duration", float)
        return cls(*file.header(), duration=duration, ticks=file.root.get("ticks", int))

    def summary(self) -> str:
        return f"{self.ticks} ticks"

    def run(self, options: RunOptions = PLAIN) -> ExperimentResult:
        log = {"remaining": np.arange(self.ticks, -1, -1, dtype=float)}
        return ExperimentResult(self, (Run(self.name, log, {"fell": False, "ticks": self.ticks}),))

    def figures(self, result: ExperimentResult, out_dir: Path) -> list[Path]:
        path = out_dir / "countdown.txt"
        path.write_text(str(result.log["remaining"].tolist()))
        return [path]


def test_a_new_kind_needs_only_its_class_and_a_registry_line(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setitem(KINDS, Countdown.kind, Countdown)
    path = tmp_path / "count.toml"
    path.write_text('kind = "countdown"\nname = "count"\nduration = 1.0\nticks = 3\n')
    out = tmp_path / "out"
    assert main(["simulate", str(path), "--out", str(out), "--quiet"]) == 0
    saved = json.loads((out / "metrics.json").read_text())
    assert saved.pop("provenance")["scenario_tables"]["ticks"] == 3  # how it was made
    assert saved == {"fell": False, "ticks": 3}
    assert (out / "countdown.txt").read_text() == "[3.0, 2.0, 1.0, 0.0]"
    np.testing.assert_array_equal(np.load(out / "log.npz")["remaining"], [3, 2, 1, 0])
    path.write_text('kind = "countdown"\nduration = 1.0\nticks = 3\nspeed = 2\n')
    with pytest.raises(ScenarioError, match="unknown key 'speed'"):
        load_scenario(path)


def test_results_of_several_runs_merge_their_metrics_and_logs() -> None:
    experiment = Countdown("c", "", 1.0, 1)
    runs = (
        Run("a", {"x": np.zeros(2)}, {"fell": False}),
        Run("b", {"x": np.ones(2)}, {"fell": True}),
    )
    result = ExperimentResult(experiment, runs)
    assert result.metrics == {"fell": True, "a": {"fell": False}, "b": {"fell": True}}
    assert set(result.log) == {"a__x", "b__x"}
    single = ExperimentResult(experiment, runs[:1])
    assert single.metrics == {"fell": False}
    assert set(single.log) == {"x"}


def test_the_qp_solver_is_chosen_by_name_in_the_scenario_or_on_the_command_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "stand.toml"
    text = Path(registry.__file__).parent.joinpath("data/stand-push.toml").read_text()
    path.write_text(text + '\n[wbc]\nsolver = "qpsolvers:quadprog"\n')
    scenario = load_scenario(path, "g1")
    assert isinstance(scenario, BalanceScenario)
    assert scenario.settings.solver == "qpsolvers:quadprog"
    path.write_text(text + '\n[wbc]\nsolver = "gurobo"\n')
    with pytest.raises(ScenarioError, match="unknown QP solver 'gurobo'; known: daqp, proxqp"):
        load_scenario(path)
    out = tmp_path / "out"
    args = ["simulate", "stand-push", "--robot", "g1", "--duration", "0.1", "--quiet"]
    args += ["--no-video", "--no-plots", "--out", str(out)]
    assert main([*args, "--solver", "proxqp"]) == 0
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["fell"] is False
    assert metrics["qp_failures"] == 0
    assert main([*args, "--solver", "gurobo"]) == 2
    assert "unknown QP solver 'gurobo'" in capsys.readouterr().err


def test_a_robot_lost_at_the_first_tick_is_a_fall_not_a_crash(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    from footfall.errors import SimulationDivergedError
    from footfall.sim.mujoco_sim import MujocoRobot

    def diverge(self: MujocoRobot, joint_torques: object) -> None:
        raise SimulationDivergedError("diverged")

    monkeypatch.setattr(MujocoRobot, "step", diverge)
    result = WholeBodyWalkScenario.from_file("walk", "g1").run()
    assert result.metrics == {"robot": "g1", "fell": True, "duration_s": 0.0, "steps_taken": 0}
    assert result.figures(tmp_path) == []


def test_a_standing_envelope_refuses_steps_and_phases() -> None:
    scenario = load_scenario("stand-push", "g1")
    assert isinstance(scenario, BalanceScenario)
    assert scenario.push_moments(None, None) == {"standing": 0.5}
    with pytest.raises(ScenarioError, match="no steps or step phases"):
        scenario.push_moments(3, None)
    with pytest.raises(ScenarioError, match="no steps or step phases"):
        scenario.push_moments(None, ("early-single",))


def test_step_phases_lie_in_double_and_single_support_of_the_step() -> None:
    footsteps = straight_walk(4, 0.2, 0.2, 0.6)  # touchdowns every 0.6 s
    step = 2
    start = footsteps[step].touchdown_time
    moments = step_moments(footsteps, step, None, double_support=0.2)
    single = start + 0.2  # single support: 0.4 s to the next touchdown
    assert moments == pytest.approx(
        {
            "double-support": start + 0.1,
            "early-single": single + 0.08,
            "mid-single": single + 0.2,
            "late-single": single + 0.32,
            "pre-touchdown": single + 0.38,
        }
    )
    assert moments["pre-touchdown"] > footsteps[step + 1].touchdown_time - 0.1 * 0.4
    # On point feet the double-support moment is the touchdown.
    assert step_moments(footsteps, step, ("double-support",)) == {"double-support": start}
    with pytest.raises(InvalidInputError, match="no single support"):
        step_moments(footsteps, step, None, double_support=0.6)
    with pytest.raises(InvalidInputError, match="unknown phase 'mid'"):
        step_moments(footsteps, step, ("mid",))
