"""A hand reaching a sequence of targets while the robot stands (``kind = "stand-reach"``).

The whole-body controller is the standard one plus one task the scenario adds: a
position-only :class:`~footfall.wbc.FrameTask` on the hand's frame. Standing balance
(:class:`~footfall.whole_body.BalanceController`) holds the CoM where it starts and gives
the hand's reference as a frame target: from its start, a quintic blend (3.1)–(3.4) to
each target in turn over ``move_time`` [s], then still for ``hold_time`` [s]. The targets
are offsets [m] from the hand's start position, along the robot's heading, its left and
world z.

Table ``[reach]``: ``frame`` (the hand's frame in the robot's URDF; set it per robot in
``[robots.NAME.reach]``), ``targets`` (a list of [x, y, z] offsets), ``move_time``,
``hold_time``, and the task's ``weight`` (per unit input change) and ``poles`` [1/s]. The
metrics add, per target, the hand's distance from it at the end of its hold
(``reach_errors_m``) and the largest (``reach_error_max_m``).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from footfall._typing import FloatArray
from footfall.errors import ScenarioError
from footfall.math import TrajectoryPoint, quintic_blend
from footfall.report import save_figure
from footfall.robot import RobotModel
from footfall.scenarios.config import Table
from footfall.scenarios.experiment import PLAIN, ExperimentResult, Run, RunOptions, ScenarioFile
from footfall.scenarios.robot_experiment import RobotTables, WholeBodySettings
from footfall.scenarios.stand import StandingExperiment, balance_metrics, simulate_standing
from footfall.sim import Perturbation
from footfall.wbc import FrameAxes, FrameReference, FrameTask, Task
from footfall.whole_body import BalanceReference, BalanceScript, heading

REACH_START = 1.0
"""When the hand starts to move [s]: after the robot has settled on its feet."""


@dataclass(frozen=True)
class Reach:
    """A hand's reaching plan and its task's gains.

    Attributes
    ----------
    frame
        The hand's frame.
    targets
        Offsets [m] from the hand's start (heading, left, up), shape (n, 3).
    move_time, hold_time
        Per target: time to get there and time to stay [s].
    weight
        Of the hand's task, per unit input change.
    poles
        Of its position error [1/s].
    """

    frame: str
    targets: FloatArray
    move_time: float = 1.0
    hold_time: float = 1.0
    # The posture task pulls the arm back to its reference: the hand's steady error falls
    # as 1/weight (README, "Hand reaching").
    weight: float = 1e4
    poles: tuple[float, float] = (-10.0, -10.0)

    @classmethod
    def read(cls, table: Table) -> Reach:
        """Read a ``[reach]`` table."""
        default = cls("", np.zeros((0, 3)))
        targets = table.get("targets", list)
        for i, target in enumerate(targets):
            if not (
                isinstance(target, list)
                and len(target) == 3
                and all(isinstance(v, int | float) and not isinstance(v, bool) for v in target)
            ):
                raise ScenarioError(f"'reach.targets[{i}]' must be 3 numbers, got {target!r}")
        if not targets:
            raise ScenarioError("'reach.targets' must list at least one target")
        reach = cls(
            frame=table.get("frame", str),
            targets=np.array(targets, dtype=float),
            move_time=table.get("move_time", float, default.move_time),
            hold_time=table.get("hold_time", float, default.hold_time),
            weight=table.get("weight", float, default.weight),
            poles=table.vector("poles", 2, default.poles),  # type: ignore[arg-type]
        )
        table.finish()
        if not (reach.move_time > 0.0 and reach.hold_time > 0.0):
            raise ScenarioError("'reach.move_time' and 'reach.hold_time' must be positive")
        return reach

    @property
    def period(self) -> float:
        """Time per target [s]."""
        return self.move_time + self.hold_time

    def hold_ends(self, start: float) -> FloatArray:
        """Return the end of each target's hold [s] for a reach that starts at ``start``."""
        return start + self.period * np.arange(1.0, len(self.targets) + 1.0)

    def script(self, robot: RobotModel, start: float) -> BalanceScript:
        """Return the balance script: the CoM held, the hand moving from ``start`` [s].

        ``robot``'s state is the start: the hand's position, the CoM, the heading.
        """
        com = TrajectoryPoint(robot.com.copy(), np.zeros(3), np.zeros(3))
        hand = robot.frame_placement(self.frame).translation.copy()
        yaw = heading(robot.frame_placement(robot.description.torso_frame).rotation)
        c, s = np.cos(yaw), np.sin(yaw)
        rotation = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
        points = np.vstack((hand, hand + self.targets @ rotation.T))

        def script(t: float) -> BalanceReference:
            tau = t - start
            index = int(np.clip(tau // self.period, 0, len(self.targets) - 1)) if tau > 0 else 0
            local = min(max(tau - index * self.period, 0.0), self.move_time)
            point = quintic_blend(local, self.move_time, points[index], points[index + 1])
            target = FrameReference(point.position, point.velocity, point.acceleration)
            return BalanceReference(com, frame_targets={self.frame: target})

        return script


@dataclass(frozen=True)
class StandReachScenario(StandingExperiment):
    """A robot standing in MuJoCo while one hand reaches targets in turn."""

    kind = "stand-reach"
    robot_tables = frozenset({"reach"})

    settings: WholeBodySettings
    reach: Reach
    perturbations: tuple[Perturbation, ...]

    @classmethod
    def load(cls, file: ScenarioFile, robot: str | None) -> StandReachScenario:
        """Read the robot, the reach and the perturbations."""
        tables = RobotTables.read(file.root, robot, cls.robot_tables)
        name = tables.description.name
        table = tables.table("reach")
        if not table.has("frame"):
            raise ScenarioError(
                f"'reach.frame' is not set for {name}: name its hand's frame in"
                f" [robots.{name}.reach]"
            )
        reach = Reach.read(table)
        model = RobotModel(tables.description)
        if not model.model.existFrame(reach.frame):
            raise ScenarioError(
                f"'reach.frame' = {reach.frame!r} is not a frame of {name}"
                f" (set it in [robots.{name}.reach])"
            )
        return cls(
            *file.header(),
            settings=WholeBodySettings.read(tables, model),
            reach=reach,
            perturbations=tables.perturbations(),
            duration=file.root.get(
                "duration", float, float(reach.hold_ends(REACH_START)[-1]) + 0.5
            ),
        )

    def summary(self) -> str:
        """Return the robot, hand frame, targets and duration."""
        return (
            f"{self.robot} in MuJoCo: {self.reach.frame} reaches {len(self.reach.targets)} "
            f"target(s), {self.duration:g} s at 1000 Hz"
        ) + self.settings.differences()

    def run(self, options: RunOptions = PLAIN) -> ExperimentResult:
        """Simulate the reach and measure each target's error at the end of its hold."""
        reach = self.reach

        def hand_task(robot: RobotModel) -> Sequence[Task]:
            return (FrameTask(reach.frame, reach.weight, reach.poles, FrameAxes.POSITION),)

        run = simulate_standing(
            self.settings.robot,
            self.duration,
            script=lambda robot: reach.script(robot, REACH_START),
            perturbations=self.perturbations,
            gains=self.settings.wbc_gains,
            solver=self.solver(options),
            extra_tasks=hand_task,
            sensing=self.settings.sensing,
            options=options,
            log_frames=(reach.frame,),
            world=self.settings.world,
        )
        log = run.log
        metrics: dict[str, Any] = {"robot": self.robot, **balance_metrics(run)}
        if log:
            hand, reference = log[f"{reach.frame}_position"], log[f"{reach.frame}_reference"]
            errors = []
            for end in reach.hold_ends(REACH_START):
                ticks = np.flatnonzero(log["time"] <= end)
                if ticks.size and log["time"][-1] >= end - 1e-9:
                    k = ticks[-1]
                    errors.append(float(np.linalg.norm(hand[k] - reference[k])))
            metrics["reach_errors_m"] = errors
            metrics["reach_error_max_m"] = max(errors) if errors else None
        return ExperimentResult(self, (Run(self.name, log, metrics),))

    def figures(self, result: ExperimentResult, out_dir: Path) -> list[Path]:
        """Plot the hand against its reference, and the CoM."""
        if not result.log:
            return []
        return [plot_reach(result.log, self.reach.frame, self.name, out_dir)]


def plot_reach(log: Mapping[str, np.ndarray], frame: str, name: str, out_dir: Path) -> Path:
    """Plot a hand's position against its reference, its error, and the CoM's drift."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out_dir.mkdir(parents=True, exist_ok=True)
    t = log["time"]
    hand, reference = log[f"{frame}_position"], log[f"{frame}_reference"]
    fig, (position, error, com) = plt.subplots(3, 1, figsize=(10.0, 8.0), sharex=True)
    for i, axis in enumerate("xyz"):
        (line,) = position.plot(t, hand[:, i], label=f"{axis}")
        position.plot(t, reference[:, i], "--", color=line.get_color())
    position.set_ylabel(f"{frame} [m]\n(dashed: reference)")
    position.legend(ncol=3)
    position.set_title(f"{name}: a hand reaching while standing, whole body in MuJoCo")
    error.semilogy(t, np.maximum(np.linalg.norm(hand - reference, axis=1), 1e-6))
    error.axhline(0.01, color="k", linewidth=0.8, linestyle=":")
    error.set_ylabel("hand error [m]\n(dotted: 1 cm)")
    com.plot(t, 1000 * np.linalg.norm((log["com"] - log["com_ref"])[:, :2], axis=1))
    com.set_ylabel("horizontal CoM error [mm]")
    com.set_xlabel("time [s]")
    for ax in (position, error, com):
        ax.grid(True, alpha=0.3)
    return save_figure(fig, out_dir / "reach.png", 110)
