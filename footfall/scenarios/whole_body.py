"""Whole-body walking scenarios: Talos or G1 walking in MuJoCo (``kind = "whole-body-walk"``).

A scenario file names the robot, the terrain, the plan (``[plan]`` as in point-mass walking;
``step_width`` defaults to the robot's stance width and the plan starts where the robot
stands), the gait, the DCM and swing gains (``[control]``), whole-body weights and gains
(``[wbc]``: any number-valued field of :class:`~footfall.wbc.WbcGains`, e.g.
``sole_margin``), the sensing noise (``[sensing]``) and the perturbations
(``[[perturbation]]``, on the pelvis/base). The table ``[robots.NAME]`` holds per-robot
replacements of any of these tables' keys, e.g. a shorter step for G1, and may replace
the perturbation list (``[[robots.NAME.perturbation]]``).

The controller reads MuJoCo's ground-truth state through the bridge, optionally with
Gaussian noise on the measured base position and velocity; the disturbance observer reads
the ground reaction force MuJoCo's contacts exerted (what force sensors in the feet
measure).
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable, Mapping
from contextlib import ExitStack
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from footfall._typing import FloatArray
from footfall.errors import InvalidInputError, ScenarioError, SimulationDivergedError
from footfall.footsteps import FlatTerrain, Footstep, Gait, StairsTerrain, Terrain
from footfall.robot import RobotModel, get_robot
from footfall.robot.description import ROBOTS, RobotDescription
from footfall.robot.model import sole_frame_name
from footfall.scenarios.common import (
    gait_from,
    open_scenario,
    perturbations_from,
    plan_from,
    recovery_steps,
    scenario_errors,
    terrain_from,
)
from footfall.scenarios.config import Table
from footfall.sim.mujoco_sim import MujocoRobot
from footfall.sim.perturbations import (
    Perturbation,
    last_perturbation_time,
    perturbation_force,
    pushes_between,
)
from footfall.sim.video import VideoRecorder, follow_robot, open_video
from footfall.walking import StepAdjustment, WalkingParameters, dcm
from footfall.wbc import SolveStatus, WbcGains
from footfall.whole_body import WalkingAdapter, WholeBodyEmbedding, heading, walking_embedding

FALL_HEIGHT_RATIO = 0.6
"""The robot has fallen when its CoM is below this share of its standing height."""

OVERRIDABLE = {"terrain", "plan", "gait", "control", "wbc", "sensing", "perturbation"}
"""What a ``[robots.NAME]`` table may replace."""

MAX_ADJUSTMENT = 0.2
"""Default largest step adjustment [m]: a robot's reach, less than the point mass's 0.6."""

SETTLE_TIME = 1.0
"""Simulated time after the last touchdown [s], by default."""


@dataclass(frozen=True)
class Sensing:
    """Noise on the measured base state (standard deviations, Gaussian, per axis).

    Only the controller sees the noise; the log, the metrics and the fall check read
    MuJoCo's true state.

    Attributes
    ----------
    base_position
        [m] on the base position.
    base_velocity
        [m/s, rad/s] on the base's linear and angular velocity.
    seed
        Of the random generator.
    """

    base_position: float = 0.0
    base_velocity: float = 0.0
    seed: int = 0


@dataclass(frozen=True)
class WholeBodyWalkScenario:
    """A whole-body walking experiment, as read from a scenario file for one robot."""

    name: str
    description: str
    robot: str
    terrain: Terrain
    footsteps: tuple[Footstep, ...]
    gait: Gait
    parameters: WalkingParameters
    clearance: float
    wbc_gains: WbcGains
    sensing: Sensing
    perturbations: tuple[Perturbation, ...]
    duration: float


@dataclass(frozen=True)
class WholeBodyWalkResult:
    """Log (name → array, one row per 1 ms tick) and metrics of one run."""

    scenario: WholeBodyWalkScenario
    log: dict[str, FloatArray]
    metrics: dict[str, Any]


def _wbc_gains(table: Table, description: RobotDescription) -> WbcGains:
    """Return the default gains with the table's number-valued fields replaced.

    Raises
    ------
    ScenarioError
        An unknown or non-numeric key, or a sole margin that leaves no sole.
    """
    gains = table.numbers_into(WbcGains())
    table.finish()
    if gains.sole_margin is not None:
        try:
            description.sole.corners(gains.sole_margin)
        except InvalidInputError as error:
            raise ScenarioError(f"[wbc] of {description.name}: {error}") from error
    return gains


def _merged(root: Table, name: str, overrides: Mapping[str, Any]) -> Table:
    """Return table ``name`` with the robot's replacements of its keys."""
    data = dict(root.get(name, dict, {}))
    extra = overrides.get(name, {})
    if not isinstance(extra, Mapping):
        raise ScenarioError(f"robots override of '{name}' must be a table")
    data.update(extra)
    return Table(data, name)


def standing_feet(robot: RobotModel) -> tuple[FloatArray, FloatArray]:
    """Return the left and right sole centres [m] of the robot in its reference posture."""
    left, right = (
        robot.frame_placement(sole_frame_name(robot.description, side)).translation
        for side in ("left", "right")
    )
    return left, right


def load_whole_body_scenario(source: str | Path, robot: str | None = None) -> WholeBodyWalkScenario:
    """Read a whole-body walking scenario for ``robot`` (default: the file's).

    Raises
    ------
    ScenarioError
        The file is missing or malformed (the message names the key), or names an
        unknown robot.
    """
    root, folder = open_scenario(source, "whole-body-walk")
    with scenario_errors(source):
        file_robot = root.get("robot", str, "talos")
        name = robot or file_robot
        description = get_robot(name)
        robots = root.get("robots", dict, {})
        unknown = sorted(set(robots) - set(ROBOTS))
        if unknown:
            raise ScenarioError(f"'robots' has tables for unknown robots {unknown}")
        overrides = robots.get(name, {})
        unknown = sorted(set(overrides) - OVERRIDABLE)
        if unknown:
            raise ScenarioError(f"'robots.{name}' may replace {sorted(OVERRIDABLE)}, not {unknown}")
        terrain = terrain_from(_merged(root, "terrain", overrides), folder)
        if not isinstance(terrain, FlatTerrain | StairsTerrain):
            raise ScenarioError(
                f"whole-body scenarios walk on flat or stairs terrain, not {type(terrain).__name__}"
            )
        model = RobotModel(description)  # in its reference posture
        left, right = standing_feet(model)
        middle = 0.5 * (left + right)
        start_level = terrain.height_at(float(middle[0]), float(middle[1]))
        if abs(start_level) > 1e-9:
            raise ScenarioError(
                f"the robot starts standing at z = 0, but the terrain there is at {start_level} m"
            )
        footsteps = plan_from(
            _merged(root, "plan", overrides),
            terrain,
            step_width=float(left[1] - right[1]),
            start=(float(middle[0]), float(middle[1]), 0.0),
        )
        gait = gait_from(_merged(root, "gait", overrides))
        control = _merged(root, "control", overrides)
        default = WalkingParameters(mass=model.total_mass, dz_vrp=float(model.com[2]))
        parameters = replace(
            default,
            dcm_gain=control.get("dcm_gain", float, default.dcm_gain),
            observer_gain=control.get("observer_gain", float, default.observer_gain),
            observer_force_limit=control.get(
                "observer_force_limit", float, default.observer_force_limit
            ),
            leaning=control.get("leaning", bool, default.leaning),
            step_adjustment=StepAdjustment(
                control.choice("step_adjustment", ("off", "offset"), "off")
            ),
            max_adjustment=control.get("max_adjustment", float, MAX_ADJUSTMENT),
        )
        clearance = control.get("clearance", float, 0.05)
        control.finish()
        wbc_gains = _wbc_gains(_merged(root, "wbc", overrides), description)
        sensing_table = _merged(root, "sensing", overrides)
        sensing = Sensing(
            sensing_table.get("base_position_noise", float, 0.0),
            sensing_table.get("base_velocity_noise", float, 0.0),
            sensing_table.get("seed", int, 0),
        )
        sensing_table.finish()
        listed = root.get("perturbation", list, [])
        if "perturbation" in overrides:  # a robot's own list replaces the file's
            listed = overrides["perturbation"]
        perturbations = perturbations_from(listed)
        settle = root.get("settle_time", float, SETTLE_TIME)
        scenario = WholeBodyWalkScenario(
            name=root.get("name", str, Path(str(source)).stem),
            description=root.get("description", str, ""),
            robot=name,
            terrain=terrain,
            footsteps=footsteps,
            gait=gait,
            parameters=parameters,
            clearance=clearance,
            wbc_gains=wbc_gains,
            sensing=sensing,
            perturbations=perturbations,
            duration=root.get("duration", float, footsteps[-1].touchdown_time + settle),
        )
        root.finish()
    return scenario


def run_whole_body_walk(
    scenario: WholeBodyWalkScenario,
    progress: Callable[[float], None] | None = None,
    viewer: bool = False,
    video: Path | None = None,
) -> WholeBodyWalkResult:
    """Simulate the scenario in MuJoCo and compute its metrics.

    ``progress`` is called about every simulated 0.5 s with the share done. ``viewer``
    opens MuJoCo's interactive viewer (needs a display); ``video`` records an MP4 there
    when an offscreen renderer exists (see :mod:`footfall.sim.video`).

    Raises
    ------
    InvalidInputError
        ``viewer`` without a display.
    """
    description = get_robot(scenario.robot)
    robot = RobotModel(description)
    sim = MujocoRobot(description, robot, scenario.terrain)
    robot.update(*sim.state())
    with ExitStack() as stack:
        handle = stack.enter_context(open_viewer(sim)) if viewer else None
        recorder = open_video(sim.model, sim.data, video) if video is not None else None
        if recorder is not None:
            stack.callback(recorder.close)
        result = _walk(scenario, robot, sim, progress, handle, recorder)
    if recorder is not None:
        result.metrics["video"] = str(recorder.path)
    return result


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
        follow_robot(handle.cam)
    return handle


def build_walker(
    scenario: WholeBodyWalkScenario, robot: RobotModel
) -> WholeBodyEmbedding[WalkingAdapter]:
    """Return the scenario's walker on ``robot`` (its state current)."""
    return walking_embedding(
        robot,
        scenario.footsteps,
        scenario.gait,
        scenario.parameters,
        scenario.terrain,
        scenario.clearance,
        scenario.wbc_gains,
    )


def _walk(
    scenario: WholeBodyWalkScenario,
    robot: RobotModel,
    sim: MujocoRobot,
    progress: Callable[[float], None] | None,
    viewer: Any,
    recorder: VideoRecorder | None,
) -> WholeBodyWalkResult:
    description = robot.description
    walker = build_walker(scenario, robot)
    rng = np.random.default_rng(scenario.sensing.seed)
    noisy = bool(scenario.sensing.base_position or scenario.sensing.base_velocity)
    # The controller sees the noisy state; logs, metrics and the fall test the true one.
    truth = RobotModel(description) if noisy else robot
    m, b = robot.total_mass, walker.reduced.walking.planner.b
    standing_height = float(robot.com[2])
    frames = {side: sole_frame_name(description, side) for side in ("left", "right")}
    touchdowns = np.array([f.touchdown_time for f in scenario.footsteps])
    landed = np.full((len(scenario.footsteps), 3), np.nan)
    landed[:2] = [
        robot.frame_placement(frames[f.side.value]).translation for f in scenario.footsteps[:2]
    ]
    rows: dict[str, list[FloatArray]] = {
        key: []
        for key in (
            "time",
            "com",
            "dcm",
            "dcm_target",
            "ecmp_ref",
            "ecmp_realised",
            "applied_force",
            "force_estimate",
            "perturbation",
            "torque_ratio",
            "tick_s",
            "qp_ok",
            "left_sole",
            "right_sole",
            "left_sole_yaw",
            "right_sole_yaw",
            "left_stance",
            "right_stance",
        )
    }
    fell = False
    measured: FloatArray | None = None  # the ground reaction force of the last step
    steps = round(scenario.duration / sim.dt)
    report_every = max(1, round(0.5 / sim.dt))
    for k in range(steps):
        t = sim.time
        velocity_change = pushes_between(scenario.perturbations, t, t + sim.dt)
        if velocity_change.any():
            sim.impulse(sim.root_body, m * velocity_change)
        perturbation = perturbation_force(scenario.perturbations, t)
        sim.push(sim.root_body, perturbation)
        q, v = sim.state()
        if noisy:
            truth.update(q, v)
            q[:3] += rng.normal(scale=scenario.sensing.base_position, size=3)
            v[:6] += rng.normal(scale=scenario.sensing.base_velocity, size=6)
        begin = time.perf_counter()
        robot.update(q, v)
        tick = walker.update(t, measured)
        elapsed = time.perf_counter() - begin
        try:
            sim.step(tick.result.torques)
        except SimulationDivergedError:
            fell = True  # the robot was lost; the log ends here
            break
        if viewer is not None:
            viewer.sync()
        if recorder is not None:
            recorder.capture()
        diagnostics = tick.command.centroidal.diagnostics
        measured = applied = sim.ground_reaction_force()  # the feet's force sensors
        placements = {s: truth.frame_placement(f) for s, f in frames.items()}
        soles = {s: placement.translation for s, placement in placements.items()}
        for index in np.nonzero((touchdowns <= t) & np.isnan(landed[:, 0]))[0]:
            landed[index] = soles[scenario.footsteps[index].side.value]
        values = {
            "time": np.array(t),
            "com": truth.com.copy(),
            "dcm": dcm(truth.com, truth.com_velocity, b),
            "dcm_target": diagnostics["dcm_target"],
            "ecmp_ref": diagnostics["ecmp_ref"],
            "ecmp_realised": truth.com - b**2 / m * applied,  # (5.27)
            "applied_force": applied,
            "force_estimate": diagnostics["force_estimate"],
            "perturbation": perturbation,
            "torque_ratio": np.array(np.max(np.abs(tick.result.torques) / robot.torque_limits)),
            "tick_s": np.array(elapsed),
            "qp_ok": np.array(float(tick.result.status is SolveStatus.OPTIMAL)),
            "left_sole": soles["left"],
            "right_sole": soles["right"],
            **{f"{s}_sole_yaw": np.array(heading(p.rotation)) for s, p in placements.items()},
            **{f"{s}_stance": np.array(float(s in tick.stance)) for s in frames},
        }
        for key, value in values.items():
            rows[key].append(value)
        ground = scenario.terrain.height_at(float(truth.com[0]), float(truth.com[1]))
        if truth.com[2] - ground < FALL_HEIGHT_RATIO * standing_height:
            fell = True
            break
        if progress is not None and k % report_every == 0:
            progress(k / steps)
    log = {key: np.array(values) for key, values in rows.items()}
    log["planned_footholds"] = np.array([f.position for f in scenario.footsteps])
    log["footholds"] = walker.reduced.walking.footholds
    log["landed_footholds"] = landed
    log["touchdown_times"] = touchdowns
    return WholeBodyWalkResult(scenario, log, _metrics(scenario, log, fell))


def _metrics(
    scenario: WholeBodyWalkScenario, log: Mapping[str, FloatArray], fell: bool
) -> dict[str, Any]:
    t = log["time"]
    if t.size == 0:  # lost at the first tick
        return {"robot": scenario.robot, "fell": True, "duration_s": 0.0, "steps_taken": 0}
    error = np.linalg.norm(log["dcm"] - log["dcm_target"], axis=1)
    planned, landed = log["planned_footholds"], log["landed_footholds"]
    placed = int(np.sum(~np.isnan(landed[:, 0])))
    foothold_error = np.linalg.norm(landed[:placed] - planned[:placed], axis=1)
    target_error = np.linalg.norm(landed[:placed] - log["footholds"][:placed], axis=1)
    adjustment = np.linalg.norm(log["footholds"][:placed] - planned[:placed], axis=1)
    touchdowns = log["touchdown_times"]
    # Speed: the CoM's net horizontal displacement over the middle half of the walk per
    # time (on a curve, less than the distance walked).
    start, end = touchdowns[1], touchdowns[-1]
    window = (t >= start + 0.25 * (end - start)) & (t <= start + 0.75 * (end - start))
    if np.count_nonzero(window) > 1:
        com = log["com"][window]
        speed = float(np.linalg.norm(com[-1, :2] - com[0, :2]) / (t[window][-1] - t[window][0]))
    else:
        speed = 0.0
    return {
        "robot": scenario.robot,
        "fell": fell,
        "duration_s": float(t[-1]),
        "steps_taken": max(placed - 2, 0),
        "speed_mps": speed,
        "dcm_error_rms_m": float(np.sqrt(np.mean(error**2))),
        "dcm_error_max_m": float(error.max()),
        "foothold_error_max_m": float(foothold_error.max()),
        "foothold_error_rms_m": float(np.sqrt(np.mean(foothold_error**2))),
        "landing_error_max_m": float(target_error.max()),
        "foothold_adjustment_max_m": float(adjustment.max()),
        "recovery_steps": recovery_steps(
            touchdowns[:placed], adjustment, last_perturbation_time(scenario.perturbations)
        ),
        **_stance_slip(log),
        "max_torque_ratio": float(log["torque_ratio"].max()),
        "qp_failures": int(np.sum(log["qp_ok"] == 0.0)),
        "tick_ms_median": 1e3 * float(np.median(log["tick_s"])),
        "tick_ms_p99": 1e3 * float(np.percentile(log["tick_s"], 99)),
        "force_estimate_final_n": [float(v) for v in log["force_estimate"][-1]],
        **_estimate_error(log),
    }


def _stance_slip(log: Mapping[str, FloatArray]) -> dict[str, float]:
    """Return how far a stance sole slid [m] and twisted [deg] while it stood, at most.

    A sole stands from the tick its foot joins the planned support to the tick it leaves
    it; it should not move meanwhile. A foot that lands late or lifts early counts its
    motion in the air as slip.
    """
    slip, twist = 0.0, 0.0
    for side in ("left", "right"):
        stance = log[f"{side}_stance"] > 0.5
        starts = np.flatnonzero(stance & ~np.concatenate(([False], stance[:-1])))
        ends = np.flatnonzero(stance & ~np.concatenate((stance[1:], [False])))
        for start, end in zip(starts, ends, strict=True):
            position = log[f"{side}_sole"][start : end + 1, :2]
            yaw = np.unwrap(log[f"{side}_sole_yaw"][start : end + 1])
            slip = max(slip, float(np.linalg.norm(position - position[0], axis=1).max()))
            twist = max(twist, float(np.abs(yaw - yaw[0]).max()))
    return {"stance_slip_max_m": slip, "stance_twist_max_deg": float(np.degrees(twist))}


def _estimate_error(log: Mapping[str, FloatArray]) -> dict[str, Any]:
    """Return the observer's relative error over the last second, if a force acted then."""
    last = log["time"] >= log["time"][-1] - 1.0
    force = log["perturbation"][last]
    if not np.any(force):
        return {}
    error = np.linalg.norm(log["force_estimate"][last] - force, axis=1)
    return {
        "force_estimate_error_final": float(np.mean(error) / np.mean(np.linalg.norm(force, axis=1)))
    }
