"""Bad input on the command line: a named error, exit code 2, before any run, nothing written.

Each case drives ``footfall.cli.main`` as a user would and checks the exit status, that the
message names the key or file and what is allowed, that nothing ran (the run's header is
printed only once every input is checked) and that no output folder was left behind.
"""

import math
from pathlib import Path

import numpy as np
import pytest

from footfall.cli import main
from footfall.errors import DegenerateQuaternionError, InvalidInputError
from footfall.footsteps import Footstep, Side
from footfall.robot import RobotModel, get_robot
from footfall.scenarios.common import builtin_scenario_text
from footfall.scenarios.running import RunningScenario
from footfall.sim.bridge import StateBridge
from footfall.sim.mujoco_sim import MujocoRobot
from footfall.sim.replay import Replay, load_log


def _refused(argv: list[str], message: str, capsys: pytest.CaptureFixture[str]) -> str:
    """Run the command; check exit 2, the message, and that nothing ran. Return stderr."""
    status = main(argv)
    captured = capsys.readouterr()
    assert status == 2, captured.err
    assert message in captured.err
    assert "footfall: error:" in captured.err
    assert "Traceback" not in captured.err
    assert captured.out == ""  # refused before the run's header: nothing simulated
    return captured.err


def _scenario(tmp_path: Path, name: str, text: str) -> str:
    path = tmp_path / f"{name}.toml"
    path.write_text(text)
    return str(path)


def _crater_with(extra_root: str = "", terrain: str | None = None) -> str:
    text = builtin_scenario_text("crater")
    text = text.replace('name = "crater"', f'name = "crater"\n{extra_root}', 1)
    if terrain is not None:
        start, end = text.index("[terrain]"), text.index("[plan]")
        text = text[:start] + terrain + "\n" + text[end:]
    return text


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        ("dt = 0.0", "dt must be positive, got 0.0 s"),
        ("dt = -0.001", "dt must be positive"),
        ("dt = nan", "dt must be finite"),
        ("dt = 1.0", "dt must be at most 0.01 s, got 1 s"),
        ("duration = -1.0", "duration must be positive, got -1.0 s"),
        ("duration = nan", "duration must be finite"),
    ],
)
def test_a_point_mass_time_step_or_duration_that_cannot_run(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], extra: str, message: str
) -> None:
    scenario = _scenario(tmp_path, "bad", _crater_with(extra))
    out = tmp_path / "out"
    _refused(["simulate", scenario, "--out", str(out)], message, capsys)
    assert not out.exists()


def test_a_zero_time_step_in_a_running_scenario(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    text = builtin_scenario_text("run-perturbed")
    text = text.replace('kind = "running"', 'kind = "running"\ndt = 0.0', 1)
    assert "dt = 0.0" in text
    _refused(["simulate", _scenario(tmp_path, "run", text)], "dt must be positive", capsys)


@pytest.mark.parametrize(
    ("duration", "message"),
    [
        ("inf", "duration must be finite, got inf"),
        ("-2", "duration must be positive"),
        ("nan", "finite"),
    ],
)
def test_a_duration_on_the_command_line_that_cannot_run(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], duration: str, message: str
) -> None:
    out = tmp_path / "out"
    _refused(["simulate", "crater", "--duration", duration, "--out", str(out)], message, capsys)
    assert not out.exists()


def test_an_unwritable_out_is_found_before_the_run(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    blocker = tmp_path / "a-file"
    blocker.write_text("")
    out = blocker / "run"
    error = _refused(["simulate", "walk", "--out", str(out)], "--out", capsys)
    assert str(out) in error
    assert "cannot write there" in error
    # A folder that cannot be made anywhere (/proc takes no new entries, even from root).
    _refused(["simulate", "crater", "--out", "/proc/footfall-out"], "cannot write there", capsys)
    _refused(["orientation", "--out", str(out)], "--out", capsys)


def test_checking_an_out_folder_leaves_nothing_behind(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "new" / "deeper"
    _refused(["simulate", "walk", "--out", str(out), "--resolution", "big"], "WIDTHxHEIGHT", capsys)
    assert not (tmp_path / "new").exists()


def _height_map_scenario(tmp_path: Path, file: Path) -> str:
    terrain = f'[terrain]\ntype = "heightmap"\nfile = "{file.name}"\n'
    return _scenario(tmp_path, "hm", _crater_with(terrain=terrain))


def test_a_text_file_given_as_a_height_map(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    file = tmp_path / "heights.npz"
    file.write_text("0 0 0\n1 1 1\n")
    error = _refused(["simulate", _height_map_scenario(tmp_path, file)], "terrain.file", capsys)
    assert "not an .npz archive" in error
    assert "x, y, heights" in error


def test_a_truncated_archive_given_as_a_height_map(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    whole = tmp_path / "whole.npz"
    np.savez(whole, x=np.arange(3.0), y=np.arange(2.0), heights=np.zeros((3, 2)))
    file = tmp_path / "cut.npz"
    file.write_bytes(whole.read_bytes()[:100])
    error = _refused(["simulate", _height_map_scenario(tmp_path, file)], "cut.npz", capsys)
    assert "cannot read height map 'terrain.file'" in error


def test_a_run_log_given_as_a_height_map(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    file = tmp_path / "log.npz"
    np.savez(file, time=np.arange(3.0), com=np.zeros((3, 3)))
    error = _refused(["simulate", _height_map_scenario(tmp_path, file)], "log.npz", capsys)
    assert "lacks the arrays ['x', 'y', 'heights']" in error
    assert "['com', 'time']" in error


def test_a_folder_given_as_the_scenario(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    folder = tmp_path / "my-scenario"
    folder.mkdir()
    _refused(["simulate", str(folder)], "is a folder; a scenario is a .toml file or a name", capsys)


def test_a_folder_named_like_a_built_in_scenario_does_not_hide_it(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.chdir(tmp_path)
    (tmp_path / "crater").mkdir()  # an output folder, say
    (tmp_path / "run-perturbed").mkdir()
    out = tmp_path / "out"
    assert main(["simulate", "crater", "--duration", "0.05", "--no-plots", "--out", str(out)]) == 0
    assert (out / "metrics.json").is_file()
    capsys.readouterr()
    # What max-down-force reads first: the running scenario by name.
    assert RunningScenario.from_file("run-perturbed").name == "run-perturbed"


def test_negative_sensing_noise(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    text = builtin_scenario_text("stand-push") + "\n[sensing]\nbase_position_noise = -0.01\n"
    _refused(
        ["simulate", _scenario(tmp_path, "noisy", text), "--no-video"],
        "'sensing.base_position_noise' must be finite and >= 0, got -0.01",
        capsys,
    )


def test_push_envelope_with_negative_iterations(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "envelope"
    _refused(
        ["push-envelope", "crater", "--iterations", "-1", "--out", str(out)],
        "bisection iterations must be >= 0, got -1",
        capsys,
    )
    assert not out.exists()


@pytest.mark.parametrize("command", ["simulate", "push-envelope"])
def test_a_robot_for_a_point_mass_scenario(
    capsys: pytest.CaptureFixture[str], command: str
) -> None:
    _refused(
        [command, "crater", "--robot", "g1"],
        "a walking scenario simulates a point mass; it takes no robot (got 'g1')",
        capsys,
    )


def test_a_plan_start_heading_away_from_the_feet(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    text = f'base = "walk"\n[plan]\nstart = [0.0, 0.0, {math.pi / 2}]\n'
    error = _refused(["simulate", _scenario(tmp_path, "turned", text)], "'plan.start'", capsys)
    assert "the plan must start where the robot stands (within 2 cm" in error


def test_a_plan_start_a_little_off_the_feet_is_accepted(tmp_path: Path) -> None:
    from footfall.scenarios.registry import load_scenario

    text = f'base = "walk"\n[plan]\nstart = [0.0, 0.0, {math.radians(3.0)}]\n'
    assert load_scenario(_scenario(tmp_path, "turned", text), "talos").name == "turned"


def test_a_zero_base_quaternion_is_refused_not_taken_for_identity() -> None:
    description = get_robot("g1")
    robot = RobotModel(description)
    sim = MujocoRobot(description, robot)
    q = robot.reference_configuration.copy()
    q[3:7] = 0.0
    with pytest.raises(DegenerateQuaternionError, match=r"base quaternion .* has norm 0"):
        sim.reset(q, np.zeros(robot.nv))
    bridge = StateBridge(robot.model, sim.model)
    qpos = sim.data.qpos.copy()
    qpos[3:7] = 0.0
    with pytest.raises(DegenerateQuaternionError, match="unit quaternion"):
        bridge.to_pinocchio(qpos, np.zeros(robot.nv))


def test_a_logged_zero_base_quaternion_is_refused_by_replay(tmp_path: Path) -> None:
    out = tmp_path / "run"
    assert main(["simulate", "stand-push", "--robot", "g1", "--duration", "0.01",
                 "--no-video", "--no-plots", "--quiet", "--out", str(out)]) == 0  # fmt: skip
    log = load_log(out)
    log["base_configuration"][2, 3:7] = 0.0
    with pytest.raises(InvalidInputError, match="zero quaternion at tick 2"):
        Replay.from_log(log)


@pytest.mark.parametrize("content", [b"", b"PK\x03\x04 cut short", b"just text\n"])
def test_replay_of_a_log_that_is_no_log(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], content: bytes
) -> None:
    (tmp_path / "log.npz").write_bytes(content)
    _refused(["replay", str(tmp_path)], "is not a readable run log", capsys)


def test_an_unknown_foot_name() -> None:
    with pytest.raises(
        InvalidInputError, match=r"a foot is one of \('left', 'right'\), got 'front'"
    ):
        Footstep(np.zeros(3), "front", 0.0)  # type: ignore[arg-type]
    assert Footstep(np.zeros(3), "left", 0.0).side is Side.LEFT  # type: ignore[arg-type]


# Further bad inputs found by trying: each was a traceback, or ran where it should not.
@pytest.mark.parametrize(
    ("text", "message"),
    [
        ('base = "walk"\nsettle_time = -5.0\n', "'settle_time' must be finite and >= 0"),
        ('base = "walk"\nduration = -1.0\n', "duration must be positive"),
        ('base = "walk"\n[wbc]\nswing_weight = -1.0\n', "'wbc.swing_weight' of talos must be"),
        ('base = "walk"\n[sensing]\nseed = -1\n', "'sensing.seed' must be >= 0"),
        ('base = "walk"\n[sensing]\nbase_velocity_noise = nan\n', "base_velocity_noise"),
        ('base = "walk"\n[plan]\nstep_duration = 0.0\n', "step_duration must be positive"),
        ('base = "walk"\n[plan]\nsteps = "many"\n', "'plan.steps' must be int"),
        ('base = "walk"\n[plan]\nstart = [0.0, 0.0]\n', "'plan.start' must be a list of 3"),
        (
            'base = "walk"\n[terrain]\ntype = "stairs"\nfirst_edge = 0.5\ntread = -0.3\n'
            "rises = [0.1]\n",
            "a stair tread must be positive",
        ),
        ('base = "walk"\n[model]\nmass = 80.0\n', "unknown key 'model'"),
        ('base = "walk"\n[robots.talos]\nfoo = 1\n', "'robots.talos' may replace"),
        ('base = "walk"\nrobot = 3\n', "'robot' must be str, got 3"),
        (
            'base = "walk-push"\n[[perturbation]]\ntype = "push"\ntime = -1.0\n'
            "velocity_change = [0.0, 0.1, 0.0]\n",
            "a push's time must be >= 0 s",
        ),
        ('base = "walk"\n[world]\nfriction = -0.4\n', "friction must be positive"),
        ("base = 3\n", "'base' must be a scenario's name or file"),
        ('base = "no-such-scenario"\n', "unknown scenario 'no-such-scenario'"),
        ("kind = \n", "is not valid TOML"),
    ],
)
def test_further_bad_scenario_files(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], text: str, message: str
) -> None:
    out = tmp_path / "out"
    _refused(["simulate", _scenario(tmp_path, "bad", text), "--out", str(out)], message, capsys)
    assert not out.exists()


def test_a_base_that_names_itself(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "loop.toml"
    path.write_text('base = "loop.toml"\n')
    _refused(["simulate", str(path)], "loops", capsys)


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["simulate", "walk", "--duration", "1e-9"], "must be at least one time step (dt = 0.001"),
        (["simulate", "walk", "--fps", "0"], "a video needs a positive size and frame rate"),
        (["simulate", "walk", "--resolution", "wide"], "a resolution is WIDTHxHEIGHT"),
        (["simulate", "walk", "--robot", "nobody"], "unknown robot 'nobody'"),
        (["simulate", "walk", "--robot", "missing.toml"], "missing.toml"),
        (["simulate", "walk", "--solver", "nope"], "unknown QP solver 'nope'"),
        (["simulate", "missing.toml"], "no scenario file missing.toml"),
        (["push-envelope", "walk-push", "--phases", "noon"], "unknown phase 'noon'"),
        (["push-envelope", "walk-push", "--directions", "up-left"], "unknown direction"),
        (["push-envelope", "walk-push", "--max-speed", "-1"], "upper bound must be positive"),
        (["push-envelope", "walk-push", "--step", "99"], "step must lie in"),
        (["push-envelope", "stand-push", "--step", "1"], "a standing robot has no steps"),
        (["replay", "/nonexistent-run"], "no run log at /nonexistent-run"),
        (["scenarios", "--show", "nope"], "unknown scenario 'nope'"),
    ],
)
def test_further_bad_command_lines(
    capsys: pytest.CaptureFixture[str], argv: list[str], message: str
) -> None:
    _refused(argv, message, capsys)


def test_a_bad_robot_description_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    robot = tmp_path / "robot.toml"
    robot.write_text('urdf = "nowhere.urdf"\ntorso_frame = "torso"\n')
    _refused(["simulate", "walk", "--robot", str(robot)], "robot.toml", capsys)
