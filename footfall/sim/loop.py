"""The one closed loop of every MuJoCo experiment: robot, controller, world, log.

Each 1 ms tick, :func:`run_whole_body`

1. applies the perturbations of the schedule to the root body (pelvis/base), unknown to
   the controller: forces at its CoM, and pushes as impulses m Δv that change the CoM
   velocity by Δv;
2. reads MuJoCo's state through the bridge; with sensing latency or noise
   (:class:`~footfall.sim.sensing.Sensing`), only the controller sees the measured state,
   while the log, the metrics and the fall check read a second model updated with the
   true state;
3. updates the controller's model and asks the controller (any
   :class:`~footfall.whole_body.WholeBodyEmbedding`) for torques, feeding it the ground
   reaction force of the last step (what force sensors in the feet measure), in total
   and per foot, and times the tick;
4. steps MuJoCo and refreshes the viewer;
5. logs one row and stops at a fall (the CoM below ``FALL_HEIGHT_RATIO`` of its standing
   height above the ground) or when MuJoCo diverges.

The video is drawn after the run, from the log (:func:`footfall.sim.replay.render_video`),
as ``footfall replay`` draws it again later.

The log holds, per tick: ``time`` [s], the true ``com`` [m] and ``com_velocity`` [m/s],
``applied_force`` (the measured ground reaction force [N]), ``perturbation`` [N],
``torque_ratio`` (max |τ|/τ_max), ``tick_s`` (controller time [s]), ``qp_ok``, the true
``joint_positions`` [rad] and ``joint_velocities`` [rad/s] and the commanded
``joint_torques`` [N m] (the model's joint order), the true ``base_configuration`` (the
free flyer's q: position [m], quaternion x, y, z, w) and ``base_velocity`` (linear [m/s] and
angular [rad/s], in the base frame), per foot ``{side}_sole`` [m], ``{side}_sole_yaw``
[rad], ``{side}_sole_tilt`` (the angle between the sole's normal and world z [rad]: a sole
the QP holds as a flat contact touches on an edge when tilted), ``{side}_stance`` (1 in
contact) and ``{side}_contact_force`` (the ground's force on the foot in the last step [N],
world), ``qp_contact_force`` (the sum of the contact forces the QP asked for [N], world;
zero without contacts or after a failed solve), and the reduced controller's diagnostics
under their own names. Once, under :data:`~footfall.sim.replay.WORLD_KEY`: the robot description
and terrain (JSON) that a replay rebuilds the MuJoCo world from.
"""

from __future__ import annotations

import math
import os
import time
from collections.abc import Callable, Sequence
from contextlib import ExitStack
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from footfall._typing import FloatArray
from footfall.errors import InvalidInputError, SimulationDivergedError
from footfall.footsteps import Side, Terrain
from footfall.robot import RobotDescription, RobotModel
from footfall.robot.model import sole_frame_name
from footfall.sim.mujoco_sim import MujocoRobot
from footfall.sim.perturbations import Perturbation, perturbation_force, pushes_between
from footfall.sim.replay import WORLD_KEY, render_video, world_record
from footfall.sim.sensing import EXACT as EXACT  # the loop's default, importable here
from footfall.sim.sensing import Sensing as Sensing
from footfall.sim.sensing import Sensor
from footfall.sim.video import VideoSettings, aim
from footfall.sim.world import NOMINAL, WorldDifference
from footfall.wbc import SolveStatus
from footfall.whole_body import BodyTick, WholeBodyEmbedding, heading

FALL_HEIGHT_RATIO = 0.6
"""The robot has fallen when its CoM is below this share of its standing height."""

PROGRESS_PERIOD = 0.5
"""Simulated time between progress reports [s]."""

_UNKNOWN = np.full(3, np.nan)
_UNKNOWN.flags.writeable = False


@dataclass(frozen=True)
class ClosedLoopRun:
    """What a closed-loop run leaves: its log, whether the robot fell, the controller used.

    Attributes
    ----------
    log
        Name → array, one row per tick (see the module docstring).
    fell
        The CoM dropped below the fall height, or MuJoCo diverged (the log ends there).
    controller
        The embedding that drove the robot (its reduced controller holds the plan's state).
    video
        The MP4 written, if any.
    """

    log: dict[str, FloatArray]
    fell: bool
    controller: WholeBodyEmbedding[Any]
    video: Path | None


def open_viewer(sim: MujocoRobot) -> Any:
    """Return MuJoCo's passive viewer on the simulation (a context manager).

    Its camera follows the robot.

    Raises
    ------
    InvalidInputError
        There is no display to open it on.
    """
    if not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        raise InvalidInputError("--viewer needs a display (DISPLAY is not set)")
    import mujoco.viewer

    handle = mujoco.viewer.launch_passive(sim.model, sim.data)
    with handle.lock():
        aim(handle.cam, "follow")
    return handle


def run_whole_body(
    description: RobotDescription,
    controller: Callable[[RobotModel], WholeBodyEmbedding[Any]],
    duration: float,
    terrain: Terrain | None = None,
    perturbations: Sequence[Perturbation] = (),
    sensing: Sensing = EXACT,
    progress: Callable[[float], None] | None = None,
    viewer: bool = False,
    video: Path | None = None,
    frames: Sequence[str] = (),
    video_settings: VideoSettings | None = None,
    world: WorldDifference = NOMINAL,
) -> ClosedLoopRun:
    """Simulate ``description`` in MuJoCo for ``duration`` [s] under ``controller``.

    ``controller`` builds the embedding from the controller's model, whose state is the
    robot's start (its reference posture, standing at z = 0). ``progress`` is told the share
    done about every simulated 0.5 s. ``viewer`` opens MuJoCo's interactive viewer (needs a
    display); ``video`` records an MP4 there when an offscreen renderer exists (see
    :mod:`footfall.sim.video`; ``video_settings``: camera, size, rate), drawn from the log
    after the run. Each of ``frames`` (a hand, say) is logged as
    ``{frame}_position``, its true origin [m], and ``{frame}_reference``, the position its
    frame task tracked (NaN while it had none). ``world`` makes the simulated robot differ
    from the controller's model, which stays the description's
    (:mod:`footfall.sim.world`).

    Raises
    ------
    InvalidInputError
        ``viewer`` without a display, a sensing latency or torque delay that is not a
        whole number of ticks, or a ``world`` body the robot lacks.
    """
    record = world_record(description, terrain, world)
    robot = RobotModel(description)
    sim = MujocoRobot(description, robot, terrain, visuals=viewer, world=world)
    robot.update(*sim.state())
    embedding = controller(robot)
    with ExitStack() as stack:
        handle = stack.enter_context(open_viewer(sim)) if viewer else None
        log, fell = _loop(
            sim,
            robot,
            embedding,
            duration,
            terrain,
            perturbations,
            sensing,
            progress,
            handle,
            frames,
        )
    if log:
        log[WORLD_KEY] = np.array(record)
    recorded = None if video is None or not log else render_video(log, video, video_settings)
    return ClosedLoopRun(log, fell, embedding, recorded)


def _loop(
    sim: MujocoRobot,
    robot: RobotModel,
    embedding: WholeBodyEmbedding[Any],
    duration: float,
    terrain: Terrain | None,
    perturbations: Sequence[Perturbation],
    sensing: Sensing,
    progress: Callable[[float], None] | None,
    viewer: Any,
    frames: Sequence[str],
) -> tuple[dict[str, FloatArray], bool]:
    """Run the ticks; return the log and whether the robot fell."""
    sensor = Sensor(sensing, sim.dt)
    # The controller sees the measured state; logs, metrics and the fall test the true one.
    truth = robot if sensing.exact else RobotModel(robot.description)
    mass, standing_height = robot.total_mass, float(robot.com[2])
    soles = {side.value: sole_frame_name(robot.description, side.value) for side in Side}
    feet = {
        side: sim.body_id(foot.parent_frame)
        for side, foot in (
            ("left", robot.description.left_foot),
            ("right", robot.description.right_foot),
        )
    }
    foot_bodies = tuple(feet.values())
    rows: dict[str, list[FloatArray]] = {}
    fell = False
    measured: FloatArray | None = None  # the ground reaction force of the last step
    measured_feet: dict[Side, FloatArray] | None = None  # and its share on each foot
    steps = round(duration / sim.dt)
    report_every = max(1, round(PROGRESS_PERIOD / sim.dt))
    for k in range(steps):
        t = sim.time
        velocity_change = pushes_between(perturbations, t, t + sim.dt)
        if velocity_change.any():
            sim.impulse(sim.root_body, mass * velocity_change)
        perturbation = perturbation_force(perturbations, t)
        sim.push(sim.root_body, perturbation)
        q, v = sim.state()
        if not sensing.exact:
            truth.update(q, v)
            q, v = sensor(q, v)
        begin = time.perf_counter()
        robot.update(q, v)
        tick = embedding.update(t, measured, measured_feet)
        elapsed = time.perf_counter() - begin
        try:
            sim.step(tick.result.torques)
        except SimulationDivergedError:
            fell = True  # the robot was lost; the log ends here
            break
        if viewer is not None:
            viewer.sync()
        # The feet's force sensors: in total, for the observer, and per foot, for the log.
        measured, per_foot = sim.ground_reaction_forces(foot_bodies)
        measured_feet = {Side(side): force for side, force in zip(feet, per_foot, strict=True)}
        row = _row(t, truth, tick, soles, frames, measured, perturbation, elapsed)
        for side, force in zip(feet, per_foot, strict=True):
            row[f"{side}_contact_force"] = force
        _append(rows, row, len(rows["time"]) if rows else 0)
        ground = 0.0 if terrain is None else terrain.height_at(*map(float, truth.com[:2]))
        if truth.com[2] - ground < FALL_HEIGHT_RATIO * standing_height:
            fell = True
            break
        if progress is not None and k % report_every == 0:
            progress(k / steps)
    return {key: np.array(values) for key, values in rows.items()}, fell


def _append(rows: dict[str, list[FloatArray]], row: dict[str, FloatArray], ticks: int) -> None:
    """Append one tick's row after ``ticks`` logged ones.

    A controller may log different diagnostics in different phases (a walk, then a run):
    a name logged for the first time gets NaN rows for the ticks before, and a name
    missing from this row gets a NaN row.
    """
    for key, value in row.items():
        column = rows.get(key)
        if column is None:
            column = rows[key] = [np.full(np.shape(value), np.nan)] * ticks
        column.append(value)
    for key, column in rows.items():
        if key not in row:
            column.append(np.full(np.shape(column[-1]), np.nan))


def _row(
    t: float,
    truth: RobotModel,
    tick: BodyTick,
    soles: dict[str, str],
    frames: Sequence[str],
    measured: FloatArray,
    perturbation: FloatArray,
    elapsed: float,
) -> dict[str, FloatArray]:
    """Return one tick's log row (see the module docstring)."""
    result = tick.result
    stance = {side.value for side in tick.stance}
    # The model's results are read-only and new at each update, q and v copies, the torques
    # the solver's own: the row may hold them without copying.
    q, v = truth.q, truth.v
    row = dict(tick.command.centroidal.diagnostics)
    row.update(
        {
            "time": np.array(t),
            "com": truth.com,
            "com_velocity": truth.com_velocity,
            "applied_force": measured,
            "perturbation": perturbation,
            "torque_ratio": np.array(np.max(np.abs(result.torques) / truth.torque_limits)),
            "tick_s": np.array(elapsed),
            "qp_ok": np.array(float(result.status is SolveStatus.OPTIMAL)),
            "joint_positions": q[7:],
            "joint_velocities": v[6:],
            "joint_torques": result.torques,
            "base_configuration": q[:7],
            "base_velocity": v[:6],
            "qp_contact_force": result.contact_force,
        }
    )
    for side, frame in soles.items():
        placement = truth.frame_placement(frame)
        row[f"{side}_sole"] = placement.translation
        row[f"{side}_sole_yaw"] = np.array(heading(placement.rotation))
        row[f"{side}_sole_tilt"] = np.array(math.acos(min(1.0, float(placement.rotation[2, 2]))))
        row[f"{side}_stance"] = np.array(float(side in stance))
    for frame in frames:
        reference = tick.references.get(frame)
        row[f"{frame}_position"] = truth.frame_placement(frame).translation
        row[f"{frame}_reference"] = (
            _UNKNOWN if reference is None or reference.position is None else reference.position
        )
    return row
