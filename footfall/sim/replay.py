"""A MuJoCo run seen again from its log alone: video, viewer and joint plots.

The closed loop (:func:`footfall.sim.loop.run_whole_body`) logs, each tick, the true base
pose ``base_configuration`` (Pinocchio's free-flyer q: position [m], quaternion x, y, z,
w) and the ``joint_positions`` [rad], and once the world it ran in under
:data:`WORLD_KEY` (the robot's description and the terrain, as JSON: :func:`world_record`).
From these, :class:`Replay` rebuilds the MuJoCo model and poses it tick by tick
(``qpos`` from the logged q, ``mj_forward``; no controller, no physics): the video of a
run and of its replay are drawn by the same renderer from the same poses
(:func:`render_video`), the viewer plays the run in real time (:func:`view`), and
:func:`plot_joints` draws the joints' positions and torques against their limits.
"""

from __future__ import annotations

import json
import os
import time
import zipfile
from collections.abc import Callable, Mapping
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from footfall._typing import FloatArray
from footfall.errors import InvalidInputError
from footfall.footsteps import FlatTerrain, StairsTerrain, Terrain
from footfall.robot import RobotDescription, RobotModel
from footfall.robot.description import FootDescription, SoleRectangle
from footfall.sim.bridge import MIN_QUATERNION_NORM, StateBridge
from footfall.sim.mujoco_world import build_mujoco_model
from footfall.sim.video import VideoSettings, aim, open_video
from footfall.sim.world import NOMINAL, Payload, WorldDifference

WORLD_KEY = "mujoco_world"
"""Log key of the world a run was simulated in (a JSON string, see :func:`world_record`)."""

REPLAY_KEYS = ("time", "base_configuration", "joint_positions", WORLD_KEY)
"""What a log needs to be replayed."""


def world_record(
    description: RobotDescription, terrain: Terrain | None, world: WorldDifference = NOMINAL
) -> str:
    """Return the robot description and terrain as JSON, to rebuild the MuJoCo world.

    A ``world`` other than the nominal one (a payload, say) is recorded too; a nominal
    run's record is what it was before worlds could differ.

    Raises
    ------
    InvalidInputError
        A terrain MuJoCo worlds do not show (only flat and stairs are).
    """
    terrain = terrain or FlatTerrain()
    if isinstance(terrain, FlatTerrain):
        ground: dict[str, Any] = {"type": "flat", "elevation": terrain.elevation}
    elif isinstance(terrain, StairsTerrain):
        ground = {"type": "stairs", "edges": terrain.edges, "levels": terrain.levels}
    else:
        raise InvalidInputError(f"a MuJoCo world has no {type(terrain).__name__}")
    record = {"robot": asdict(description), "terrain": ground}
    if world != NOMINAL:
        record["world"] = asdict(world)
    return json.dumps(record)


def world_from_record(record: str) -> tuple[RobotDescription, Terrain]:
    """Return the description and terrain that :func:`world_record` wrote.

    Raises
    ------
    InvalidInputError
        Not such a record.
    """
    try:
        data = json.loads(record)
        robot = dict(data["robot"])
        for side in ("left_foot", "right_foot"):
            foot = dict(robot[side])
            foot["sole_offset"] = tuple(foot["sole_offset"])
            robot[side] = FootDescription(**foot)
        robot["sole"] = SoleRectangle(**robot["sole"])
        ground = data["terrain"]
        terrain: Terrain = (
            FlatTerrain(ground["elevation"])
            if ground["type"] == "flat"
            else StairsTerrain(tuple(ground["edges"]), tuple(ground["levels"]))
        )
        return RobotDescription(**robot), terrain
    except (ValueError, KeyError, TypeError) as error:
        raise InvalidInputError(f"not a MuJoCo world record ({error})") from error


def world_difference_from_record(record: str) -> WorldDifference:
    """Return the world difference that :func:`world_record` wrote (nominal if none).

    Raises
    ------
    InvalidInputError
        Not such a record.
    """
    try:
        world = json.loads(record).get("world")
        if world is None:
            return NOMINAL
        payload = world["payload"]
        solref, solimp = world["contact_solref"], world["contact_solimp"]
        return WorldDifference(
            mass_scale=world["mass_scale"],
            body_mass_scales=tuple((name, factor) for name, factor in world["body_mass_scales"]),
            payload=None
            if payload is None
            else Payload(payload["mass"], payload["body"], tuple(payload["offset"])),
            friction=world["friction"],
            contact_solref=None if solref is None else tuple(solref),
            contact_solimp=None if solimp is None else tuple(solimp),
            joint_damping=world["joint_damping"],
            joint_friction=world["joint_friction"],
            joint_armature=world["joint_armature"],
            torque_delay=world["torque_delay"],
            torque_time_constant=world["torque_time_constant"],
        )
    except (AttributeError, ValueError, KeyError, TypeError) as error:
        raise InvalidInputError(f"not a MuJoCo world record ({error})") from error


def load_log(source: Path) -> dict[str, FloatArray]:
    """Return the log of a run: ``source`` is its ``log.npz`` or the folder holding it.

    Raises
    ------
    InvalidInputError
        No such file, or one cut short or not an ``.npz`` archive of arrays.
    """
    path = source / "log.npz" if source.is_dir() else source
    if not path.is_file():
        raise InvalidInputError(f"no run log at {path} (footfall simulate writes log.npz)")
    try:
        with np.load(path, allow_pickle=False) as data:
            return {key: data[key] for key in data.files}
    except (OSError, ValueError, EOFError, AttributeError, zipfile.BadZipFile) as error:
        raise InvalidInputError(
            f"{path} is not a readable run log ({error.__class__.__name__}: cut short, or not "
            "an .npz archive of arrays); footfall simulate writes log.npz"
        ) from None


@dataclass(frozen=True)
class Replay:
    """A logged run, ready to be posed tick by tick in its rebuilt MuJoCo world.

    Attributes
    ----------
    description, terrain, world
        The world the run was simulated in (``world``: how it differed from the
        controller's model, a payload say).
    time
        [s], one per logged tick.
    q
        Pinocchio configurations, one row per tick (base pose, then joints).
    log
        The whole log.
    """

    description: RobotDescription
    terrain: Terrain
    time: FloatArray
    q: FloatArray
    log: Mapping[str, FloatArray]
    world: WorldDifference = NOMINAL

    @classmethod
    def from_log(cls, log: Mapping[str, FloatArray]) -> Replay:
        """Read the replay from a whole-body run's log.

        Raises
        ------
        InvalidInputError
            The log lacks what a replay needs (a point-mass run's, or one from before
            base poses were logged): the message names the missing keys; or a base
            quaternion is zero.
        """
        missing = [key for key in REPLAY_KEYS if key not in log]
        if missing:
            raise InvalidInputError(
                f"the log cannot be replayed: it has no {', '.join(missing)} (only whole-body "
                "runs in MuJoCo are logged with their base pose and world)"
            )
        description, terrain = world_from_record(str(log[WORLD_KEY]))
        q = np.hstack([log["base_configuration"], log["joint_positions"]])
        norms = np.linalg.norm(q[:, 3:7], axis=1)
        if np.any(norms < MIN_QUATERNION_NORM):
            tick = int(np.argmax(norms < MIN_QUATERNION_NORM))
            raise InvalidInputError(
                f"the log's base_configuration has a zero quaternion at tick {tick}: a base "
                "orientation needs a unit quaternion (x, y, z, w)"
            )
        world = world_difference_from_record(str(log[WORLD_KEY]))
        return cls(description, terrain, np.asarray(log["time"]), q, log, world)

    def model(self, visuals: bool = True) -> tuple[mujoco.MjModel, StateBridge]:
        """Return the rebuilt MuJoCo model and its bridge from the controller's q."""
        model = build_mujoco_model(
            self.description, self.terrain, visuals=visuals, world=self.world
        )
        return model, StateBridge(RobotModel(self.description).model, model)

    def qpos(self, bridge: StateBridge, tick: int) -> FloatArray:
        """Return MuJoCo's ``qpos`` at logged ``tick``."""
        return bridge.to_mujoco(self.q[tick], np.zeros(bridge.nv))[0]


def render_video(
    log: Mapping[str, FloatArray],
    path: Path,
    settings: VideoSettings | None = None,
    progress: Callable[[float], None] | None = None,
) -> Path | None:
    """Write the video of a logged run to ``path``; return the file (None: no renderer).

    Frame n shows the first logged tick at or after n / fps
    (:meth:`~footfall.sim.video.VideoRecorder.capture`). ``progress`` is told the share of
    the log drawn after each frame.

    Raises
    ------
    InvalidInputError
        The log cannot be replayed (see :meth:`Replay.from_log`).
    """
    replay = Replay.from_log(log)
    model, bridge = replay.model()
    recorder = open_video(model, path, settings)
    if recorder is None:
        return None
    ticks = len(replay.time)
    try:
        for tick, t in enumerate(replay.time):
            if recorder.capture(float(t), replay.qpos(bridge, tick)) and progress is not None:
                progress((tick + 1) / ticks)
    finally:
        recorder.close()
    return recorder.path


def view(log: Mapping[str, FloatArray], speed: float = 1.0) -> None:
    """Play a logged run in MuJoCo's viewer, paced at ``speed`` × real time; space pauses.

    Returns when the run has played or the viewer window is closed.

    Raises
    ------
    InvalidInputError
        No display, a speed that is not positive, or a log that cannot be replayed.
    """
    if not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        raise InvalidInputError("--viewer needs a display (DISPLAY is not set)")
    if not speed > 0:
        raise InvalidInputError(f"a replay speed must be positive, not {speed}")
    import mujoco.viewer

    replay = Replay.from_log(log)
    model, bridge = replay.model()
    data = mujoco.MjData(model)
    paused = [False]

    def key(keycode: int) -> None:
        if keycode == ord(" "):
            paused[0] = not paused[0]

    with mujoco.viewer.launch_passive(model, data, key_callback=key) as handle:
        with handle.lock():
            aim(handle.cam, "follow")
        tick, clock = 0, 0.0  # clock: replayed time [s] since the start
        last = time.perf_counter()
        while handle.is_running() and tick < len(replay.time):
            now = time.perf_counter()
            if not paused[0]:
                clock += speed * (now - last)
            last = now
            while tick + 1 < len(replay.time) and replay.time[tick + 1] - replay.time[0] <= clock:
                tick += 1
            with handle.lock():
                data.qpos[:] = replay.qpos(bridge, tick)
                data.time = float(replay.time[tick])
                mujoco.mj_forward(model, data)
            handle.sync()
            if tick + 1 == len(replay.time):
                break
            time.sleep(1.0 / 60.0)


def plot_joints(log: Mapping[str, FloatArray], out_dir: Path) -> list[Path]:
    """Plot each joint's position and torque over time against its limits; return the PNGs.

    ``joint_positions.png``: q [rad] with the URDF's position limits (dashed);
    ``joint_torques.png``: the commanded τ [N m] with the effort limits (dashed). One panel
    per joint, in the controller model's joint order.

    Raises
    ------
    InvalidInputError
        The log cannot be replayed (see :meth:`Replay.from_log`).
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    replay = Replay.from_log(log)
    robot = RobotModel(replay.description)
    model = robot.model
    names = robot.joint_names
    t = replay.time
    series = {
        "joint_positions": (
            replay.q[:, 7:],
            np.asarray(model.lowerPositionLimit[7:]),
            np.asarray(model.upperPositionLimit[7:]),
            "q [rad]",
        ),
        "joint_torques": (
            np.asarray(log["joint_torques"]),
            -robot.torque_limits,
            robot.torque_limits,
            "τ [N m]",
        ),
    }
    columns = 6
    rows = -(-len(names) // columns)
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = []
    for key, (values, lower, upper, unit) in series.items():
        figure, axes = plt.subplots(
            rows, columns, figsize=(3.0 * columns, 1.9 * rows), sharex=True, squeeze=False
        )
        for j, axis in enumerate(axes.flat):
            if j >= len(names):
                axis.set_visible(False)
                continue
            axis.plot(t, values[:, j], color="tab:blue", linewidth=0.9)
            for bound in (lower[j], upper[j]):
                if abs(bound) < 1e3:  # unlimited joints have huge or infinite bounds
                    axis.axhline(bound, color="tab:red", linestyle="--", linewidth=0.8)
            axis.set_title(names[j], fontsize=8)
            axis.tick_params(labelsize=7)
        figure.supxlabel("t [s]")
        figure.supylabel(unit)
        figure.suptitle(f"{replay.description.name}: {key.replace('_', ' ')} and limits (dashed)")
        figure.tight_layout()
        path = out_dir / f"{key}.png"
        figure.savefig(path, dpi=90)
        plt.close(figure)
        paths.append(path)
    return paths
