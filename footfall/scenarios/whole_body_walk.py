"""Whole-body walking scenarios: a robot walking in MuJoCo (``kind = "whole-body-walk"``).

Beside the tables every whole-body scenario has (:mod:`footfall.scenarios.robot_experiment`),
a file names the terrain (flat or stairs, level at the robot's feet), the plan (``[plan]``
as in point-mass walking; ``step_width`` defaults to the robot's stance width, the plan
starts where the robot stands, and a footstep whose sole would come within
:data:`SOLE_GAP` of the other foot's moves outwards), the gait and the DCM and swing
gains (``[control]``, read by :func:`~footfall.scenarios.common.walking_parameters_from`;
the mass and Δz_vrp are the robot's, the largest step adjustment its description's
reach). ``[robots.NAME]`` may replace the keys of any of these.

The controller reads MuJoCo's state through the bridge; the disturbance observer reads
the ground reaction force MuJoCo's contacts exerted (what force sensors in the feet
measure). The metrics compare the true DCM with its target, where the soles landed with
the plan, and how far standing soles slid.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from footfall._typing import FloatArray
from footfall.errors import ScenarioError
from footfall.footsteps import (
    FlatTerrain,
    Footstep,
    Gait,
    Side,
    StairsTerrain,
    Terrain,
    keep_soles_apart,
)
from footfall.report import plot_walking
from footfall.robot import RobotModel
from footfall.robot.model import sole_frame_name
from footfall.scenarios.common import (
    gait_from,
    plan_from,
    planned_steps,
    recovery_steps,
    steps_landed,
    terrain_from,
    walking_parameters_from,
)
from footfall.scenarios.config import Table
from footfall.scenarios.experiment import PLAIN, ExperimentResult, Run, RunOptions, ScenarioFile
from footfall.scenarios.push_envelope import step_moments
from footfall.scenarios.robot_experiment import RobotTables, WholeBodyExperiment, WholeBodySettings
from footfall.sim import Perturbation
from footfall.sim.loop import run_whole_body
from footfall.sim.perturbations import last_perturbation_time
from footfall.walking import StepAdjustment, WalkingParameters, dcm
from footfall.whole_body import WalkingAdapter, WholeBodyEmbedding, walking_embedding
from footfall.whole_body.walking import SWING_ACCELERATION

SETTLE_TIME = 1.0
"""Simulated time after the last touchdown [s], by default."""

TORQUE_LIMITED = 0.99
"""A joint whose |τ| / τ_max reaches this is at its torque limit [-]."""

SOLE_GAP = 0.01
"""Least gap between the soles of consecutive footsteps [m] (:func:`keep_soles_apart`)."""


def standing_feet(robot: RobotModel) -> tuple[FloatArray, FloatArray]:
    """Return the left and right sole centres [m] of the robot in its reference posture."""
    left, right = (
        robot.frame_placement(sole_frame_name(robot.description, side.value)).translation
        for side in (Side.LEFT, Side.RIGHT)
    )
    return left, right


def robot_walking_parameters(table: Table, model: RobotModel) -> WalkingParameters:
    """Return the DCM walker's parameters of ``table`` for the robot of ``model``.

    The mass is the robot's, Δz_vrp its CoM height standing in its reference posture less
    ``com_lowering`` [m] (default 0), the plan starting at the standing height
    (``initial_dz_vrp``), the largest step adjustment its description's reach; ``table``
    sets the rest (:func:`~footfall.scenarios.common.walking_parameters_from`).

    A lower CoM bends the knees: with Talos's CoM at its standing 0.88 m, 48 cm steps
    stretch the legs to their knee limits in double support (README).

    Raises
    ------
    ScenarioError
        ``com_lowering`` negative, not finite, or not below the standing CoM height.
    """
    standing = float(model.com[2])
    lowering = table.get("com_lowering", float, 0.0)
    if not 0.0 <= lowering < standing:
        raise ScenarioError(
            f"'control.com_lowering' must be >= 0 and below the standing CoM height "
            f"{standing:.3f} m, got {lowering}"
        )
    base = WalkingParameters(
        mass=model.total_mass,
        dz_vrp=standing - lowering,
        max_adjustment=model.description.max_step_adjustment,
        initial_dz_vrp=standing,
    )
    return walking_parameters_from(table, base)


@dataclass(frozen=True)
class WholeBodyWalkScenario(WholeBodyExperiment):
    """A whole-body walking experiment, as read from a scenario file for one robot."""

    kind = "whole-body-walk"
    robot_tables = frozenset({"terrain", "plan", "gait", "control"})

    settings: WholeBodySettings
    terrain: Terrain
    footsteps: tuple[Footstep, ...]
    gait: Gait
    parameters: WalkingParameters
    clearance: float
    swing_acceleration: float
    perturbations: tuple[Perturbation, ...]

    @classmethod
    def load(cls, file: ScenarioFile, robot: str | None) -> WholeBodyWalkScenario:
        """Read the robot's tables of a whole-body walking scenario.

        Raises
        ------
        ScenarioError
            Terrain other than flat or stairs, or not level at the robot's feet.
        """
        tables = RobotTables.read(file.root, robot, cls.robot_tables)
        terrain = terrain_from(tables.table("terrain"), file.folder)
        if not isinstance(terrain, FlatTerrain | StairsTerrain):
            raise ScenarioError(
                f"whole-body scenarios walk on flat or stairs terrain, not {type(terrain).__name__}"
            )
        model = RobotModel(tables.description)  # in its reference posture
        left, right = standing_feet(model)
        middle = 0.5 * (left + right)
        start_level = terrain.height_at(float(middle[0]), float(middle[1]))
        if abs(start_level) > 1e-9:
            raise ScenarioError(
                f"the robot starts standing at z = 0, but the terrain there is at {start_level} m"
            )
        footsteps = plan_from(
            tables.table("plan"),
            terrain,
            step_width=float(left[1] - right[1]),
            start=(float(middle[0]), float(middle[1]), 0.0),
        )
        check_plan_start(footsteps, left, right)
        sole = tables.description.sole.corners()
        footsteps = keep_soles_apart(footsteps, sole, SOLE_GAP, terrain)
        control = tables.table("control")
        parameters = robot_walking_parameters(control, model)
        clearance = control.get("clearance", float, 0.05)
        swing_acceleration = control.get("swing_acceleration", float, SWING_ACCELERATION)
        if not (math.isfinite(swing_acceleration) and swing_acceleration >= 0.0):
            raise ScenarioError(
                f"'control.swing_acceleration' must be finite and >= 0 m/s², "
                f"got {swing_acceleration}"
            )
        control.finish()
        return cls(
            *file.header(),
            settings=WholeBodySettings.read(tables, model),
            terrain=terrain,
            footsteps=footsteps,
            gait=gait_from(tables.table("gait")),
            parameters=parameters,
            clearance=clearance,
            swing_acceleration=swing_acceleration,
            perturbations=tables.perturbations(),
            duration=file.root.get(
                "duration", float, footsteps[-1].touchdown_time + _settle_time(file)
            ),
        )

    def summary(self) -> str:
        """Return the robot, steps, duration and perturbations of the run."""
        return (
            f"{self.robot} in MuJoCo: {planned_steps(self.footsteps)} steps and a closing one, "
            f"{self.duration:g} s at "
            f"1000 Hz, {len(self.perturbations)} perturbation(s)"
        ) + self.settings.differences()

    def push_moments(self, step: int | None, phases: Sequence[str] | None) -> dict[str, float]:
        """Return push times in footstep ``step``'s stance (default: mid-stance of the middle)."""
        return step_moments(
            self.footsteps, step, phases or ("mid-single",), self.gait.double_support
        )

    def envelope_variants(self) -> dict[str, WholeBodyWalkScenario]:
        """Return the walk with step adjustment on and off."""
        return {
            f"step_adjustment_{label}": replace(
                self, parameters=replace(self.parameters, step_adjustment=mode)
            )
            for label, mode in (("on", StepAdjustment.OFFSET), ("off", StepAdjustment.OFF))
        }

    def embedding(self, robot: RobotModel, solver: str) -> WholeBodyEmbedding[WalkingAdapter]:
        """Return the scenario's walker on ``robot`` (its state current)."""
        return walking_embedding(
            robot,
            self.footsteps,
            self.gait,
            self.parameters,
            self.terrain,
            self.clearance,
            self.settings.wbc_gains,
            solver,
            self.swing_acceleration,
        )

    def run(self, options: RunOptions = PLAIN) -> ExperimentResult:
        """Simulate the scenario in MuJoCo and compute its metrics."""
        solver = self.solver(options)
        run = run_whole_body(
            self.settings.robot,
            lambda robot: self.embedding(robot, solver),
            self.duration,
            self.terrain,
            self.perturbations,
            self.settings.sensing,
            options.progress,
            options.viewer,
            options.video,
            world=self.settings.world,
        )
        walking = run.controller.reduced.walking
        log = dict(run.log)
        metrics: dict[str, Any] = {"robot": self.robot}
        if log:
            log["planned_footholds"] = np.array([f.position for f in self.footsteps])
            log["footholds"] = walking.footholds
            log["touchdown_times"] = np.array([f.touchdown_time for f in self.footsteps])
            m, b = self.settings.mass, walking.planner.b
            log["dcm"] = dcm(log["com"], log["com_velocity"], b)  # the true DCM (5.20)
            log["ecmp_realised"] = log["com"] - b**2 / m * log["applied_force"]  # (5.27)
            log["landed_footholds"] = self._landed(log)
            robot = run.controller.robot
            upper_body = ~robot.leg_joints()  # arms, waist, head
            log["upper_body_torque_ratio"] = np.max(
                np.abs(log["joint_torques"][:, upper_body]) / robot.torque_limits[upper_body],
                axis=1,
            )
            metrics.update(self._metrics(log, run.fell))
        else:  # lost at the first tick
            metrics.update({"fell": True, "duration_s": 0.0, "steps_taken": 0})
        if run.video is not None:
            metrics["video"] = str(run.video)
        return ExperimentResult(self, (Run(self.name, log, metrics),))

    def figures(self, result: ExperimentResult, out_dir: Path) -> list[Path]:
        """Draw Fig. 5.9-, 5.11- and 5.16-like plots of the walk (none if it had no tick)."""
        return plot_walking(result.log, self.name, self.terrain, out_dir) if result.log else []

    def _landed(self, log: Mapping[str, FloatArray]) -> FloatArray:
        """Return where each footstep's sole stood at its touchdown time [m] (NaN: not yet).

        The first two are the feet where they stand.
        """
        t = log["time"]
        landed = np.full((len(self.footsteps), 3), np.nan)
        for index, footstep in enumerate(self.footsteps):
            ticks = np.flatnonzero(t >= footstep.touchdown_time)
            if index < 2:
                ticks = np.array([0])
            if ticks.size:
                landed[index] = log[f"{footstep.side.value}_sole"][ticks[0]]
        return landed

    def _metrics(self, log: Mapping[str, FloatArray], fell: bool) -> dict[str, Any]:
        t = log["time"]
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
        speed = 0.0
        if np.count_nonzero(window) > 1:
            com = log["com"][window]
            speed = float(np.linalg.norm(com[-1, :2] - com[0, :2]) / (t[window][-1] - t[window][0]))
        return {
            "fell": fell,
            "duration_s": float(t[-1]),
            "steps_taken": steps_landed(self.footsteps, placed),
            "speed_mps": speed,
            "dcm_error_rms_m": float(np.sqrt(np.mean(error**2))),
            "dcm_error_max_m": float(error.max()),
            "foothold_error_max_m": float(foothold_error.max()),
            "foothold_error_rms_m": float(np.sqrt(np.mean(foothold_error**2))),
            "landing_error_max_m": float(target_error.max()),
            "foothold_adjustment_max_m": float(adjustment.max()),
            "recovery_steps": recovery_steps(
                touchdowns[:placed], adjustment, last_perturbation_time(self.perturbations)
            ),
            **stance_slip(log),
            "max_torque_ratio": float(log["torque_ratio"].max()),
            "max_upper_body_torque_ratio": float(log["upper_body_torque_ratio"].max()),
            "upper_body_torque_limited_share": float(
                np.mean(log["upper_body_torque_ratio"] >= TORQUE_LIMITED)
            ),
            "qp_failures": int(np.sum(log["qp_ok"] == 0.0)),
            "tick_ms_median": 1e3 * float(np.median(log["tick_s"])),
            "tick_ms_p99": 1e3 * float(np.percentile(log["tick_s"], 99)),
            "force_estimate_final_n": [float(v) for v in log["force_estimate"][-1]],
            **_estimate_error(log),
        }


def _settle_time(file: ScenarioFile) -> float:
    """Return the file's ``settle_time`` [s] (default :data:`SETTLE_TIME`), checked >= 0."""
    settle = file.root.get("settle_time", float, SETTLE_TIME)
    if not (np.isfinite(settle) and settle >= 0.0):
        raise ScenarioError(f"'settle_time' must be finite and >= 0 [s], got {settle}")
    return settle


MAX_START_OFFSET = 0.02
"""Farthest the plan's first two footsteps may lie from the soles they stand for [m]."""


def check_plan_start(footsteps: Sequence[Footstep], left: FloatArray, right: FloatArray) -> None:
    """Raise unless the plan starts where the robot stands.

    A walking plan's first two footsteps are the feet as they stand
    (:data:`~footfall.scenarios.common.STEPS`); the plan's ``start`` (x, y, heading) places
    them. Each must lie within
    :data:`MAX_START_OFFSET` of its sole: a heading 90° from the feet's put them 10–20 cm
    off for Talos, and the robot fell at its first step.

    Raises
    ------
    ScenarioError
        A first footstep too far from its sole.
    """
    soles = {Side.LEFT: left, Side.RIGHT: right}
    for footstep in footsteps[:2]:
        sole = soles[footstep.side]
        offset = float(np.linalg.norm(footstep.position[:2] - sole[:2]))
        if offset > MAX_START_OFFSET:
            raise ScenarioError(
                f"'plan.start' puts the {footstep.side.value} foot's first footstep "
                f"{100 * offset:.1f} cm from where that sole stands; the plan must start "
                f"where the robot stands (within {100 * MAX_START_OFFSET:g} cm: feet at "
                f"x = {0.5 * (left[0] + right[0]):.3f} m, y = {0.5 * (left[1] + right[1]):.3f} "
                "m, heading 0)"
            )


def stance_slip(log: Mapping[str, FloatArray]) -> dict[str, float]:
    """Return how far a stance sole slid [m] and twisted [deg] while it stood, at most.

    A sole stands from the tick its foot joins the planned support to the tick it leaves
    it; it should not move meanwhile. A foot that lands late or lifts early counts its
    motion in the air as slip.
    """
    slip, twist = 0.0, 0.0
    for side in (foot.value for foot in Side):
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
