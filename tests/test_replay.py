import subprocess
import sys
from pathlib import Path

import mujoco
import numpy as np
import pytest

from footfall.errors import InvalidInputError
from footfall.footsteps import FlatTerrain, StairsTerrain
from footfall.robot.description import ROBOTS
from footfall.robot.model import sole_frame_name
from footfall.sim.replay import (
    Replay,
    load_log,
    world_difference_from_record,
    world_from_record,
    world_record,
)
from footfall.sim.world import NOMINAL, PAYLOAD_BODY, Payload, WorldDifference

VIDEO = ["--fps", "10", "--resolution", "160x120"]


@pytest.mark.parametrize(
    ("robot", "terrain"),
    [("talos", FlatTerrain(0.1)), ("g1", StairsTerrain((1.0, 1.3), (0.0, 0.12, -0.05)))],
)
def test_a_world_record_gives_back_the_robot_and_terrain(robot: str, terrain: object) -> None:
    description = ROBOTS[robot]
    assert world_from_record(world_record(description, terrain)) == (description, terrain)  # type: ignore[arg-type]


def test_logs_without_base_poses_are_refused_by_their_missing_keys() -> None:
    with pytest.raises(InvalidInputError, match="no base_configuration, mujoco_world"):
        Replay.from_log({"time": np.zeros(3), "joint_positions": np.zeros((3, 2))})
    with pytest.raises(InvalidInputError, match="not a MuJoCo world record"):
        world_from_record('{"robot": {}}')


def footfall(*args: str) -> str:
    done = subprocess.run(
        [sys.executable, "-m", "footfall", *args], capture_output=True, text=True, check=True
    )
    return done.stdout


@pytest.fixture(scope="module")
def walk(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, str]:
    """A 1 s Talos walk with its video (10 frames of 160 × 120) and log."""
    out = tmp_path_factory.mktemp("walk-talos")
    printed = footfall(
        "simulate", "walk", "--robot", "talos", "--duration", "1", "--quiet", "--no-plots",
        "--out", str(out), *VIDEO,
    )  # fmt: skip
    return out, printed


def test_replayed_poses_are_the_simulated_ones(walk: tuple[Path, str]) -> None:
    # The posed MuJoCo model's CoM and soles against what the loop logged from the true
    # state through Pinocchio: an independent reading of the same poses.
    log = load_log(walk[0])
    replay = Replay.from_log(log)
    model, bridge = replay.model(visuals=False)
    data = mujoco.MjData(model)
    for tick in (0, 400, len(replay.time) - 1):
        data.qpos[:] = replay.qpos(bridge, tick)
        mujoco.mj_forward(model, data)
        np.testing.assert_allclose(data.subtree_com[1], log["com"][tick], atol=1e-9)
        for side in ("left", "right"):
            site = sole_frame_name(replay.description, side)
            np.testing.assert_allclose(data.site(site).xpos, log[f"{side}_sole"][tick], atol=1e-9)


def test_the_feet_carry_the_ground_reaction_force(walk: tuple[Path, str]) -> None:
    log = load_log(walk[0])
    feet = log["left_contact_force"] + log["right_contact_force"]
    np.testing.assert_allclose(feet, log["applied_force"], atol=1e-6)
    assert np.all(log["left_contact_force"][log["left_stance"] == 0.0, 2] < 1e-6)


def test_replay_renders_the_frames_of_the_run_and_the_joint_plots(walk: tuple[Path, str]) -> None:
    out, printed = walk
    if not (out / "walk.mp4").is_file():
        reason = next((line for line in printed.splitlines() if "video skipped" in line), "")
        pytest.skip(f"the run recorded no video: {reason.strip() or 'no MP4 written'}")
    printed = footfall("replay", str(out), *VIDEO)
    assert "joint_positions.png" in printed
    assert (out / "joint_torques.png").is_file()
    import imageio.v2 as imageio

    run = np.array(imageio.mimread(out / "walk.mp4"), dtype=float)
    again = np.array(imageio.mimread(out / "replay.mp4"), dtype=float)
    assert run.shape == again.shape == (10, 120, 160, 3)
    assert np.abs(run - again).mean() < 1.0  # [0, 255] levels: the encoder's noise at most
    assert np.abs(run[0] - run[-1]).mean() > 1.0  # the robot moved: frames differ


def test_a_world_record_gives_back_how_the_world_differed() -> None:
    world = WorldDifference(
        mass_scale=1.1,
        body_mass_scales=(("torso_link", 1.2),),
        payload=Payload(4.0, None, (0.0, 0.0, 0.1)),
        friction=0.4,
        contact_solref=(0.01, 1.0),
        torque_delay=2e-3,
    )
    g1 = ROBOTS["g1"]
    assert world_difference_from_record(world_record(g1, None, world)) == world
    nominal = world_record(g1, None)
    assert '"world"' not in nominal  # a nominal run's record is what it was before
    assert world_difference_from_record(nominal) == NOMINAL


def test_a_replay_rebuilds_the_payload_of_the_run(tmp_path: Path) -> None:
    import footfall

    run = footfall.simulate("walk-payload", "g1", duration=0.02)
    model, _ = Replay.from_log(run.log).model(visuals=False)
    body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, PAYLOAD_BODY)
    assert model.body_mass[body] == pytest.approx(4.0)
