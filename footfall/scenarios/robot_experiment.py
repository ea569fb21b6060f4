"""What every whole-body experiment shares: a robot in MuJoCo and its scenario tables.

A whole-body scenario file names its ``robot`` (a built-in name or a description file's
path; ``--robot`` replaces it), the whole-body weights and gains (``[wbc]``: any
number-valued field of :class:`~footfall.wbc.WbcGains`, e.g. ``sole_margin``, and
``solver``, a QP backend's name), what the controller measures (``[sensing]``: latency and
noise, :class:`~footfall.sim.sensing.Sensing`), how the simulated world differs from the
controller's model (``[world]``: mass, payload, friction, contact softness, joints,
motors, :class:`~footfall.sim.world.WorldDifference`) and the perturbations
(``[[perturbation]]``, on the pelvis/base). A table ``[robots.NAME]`` holds per-robot
replacements of the keys of the kind's tables (say a shorter step for G1; a sub-table's
keys one by one, say ``[robots.g1.world.payload] mass``) and may replace the perturbation
list (``[[robots.NAME.perturbation]]``). The numbers that belong to a robot's controller,
not to a scenario, are its description's.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Any, ClassVar

import pinocchio as pin

from footfall.errors import InvalidInputError, ScenarioError
from footfall.robot import ROBOTS, RobotDescription, RobotModel, get_robot
from footfall.scenarios.common import perturbations_from
from footfall.scenarios.config import Table, merged_tables
from footfall.scenarios.experiment import PerturbedExperiment, RunOptions
from footfall.sim import Perturbation
from footfall.sim.mujoco_world import TIMESTEP
from footfall.sim.sensing import Sensing
from footfall.sim.signals import whole_ticks
from footfall.sim.world import NOMINAL, Payload, WorldDifference, check_world_bodies
from footfall.wbc import WbcGains, get_solver

DEFAULT_ROBOT = "talos"
"""The robot of a scenario file that names none."""

COMMON_TABLES = frozenset({"wbc", "sensing", "world", "perturbation"})
"""What every ``[robots.NAME]`` table may replace, beside its kind's own tables."""


@dataclass(frozen=True)
class RobotTables:
    """A scenario's root table read for one robot: its tables with the robot's replacements.

    Attributes
    ----------
    root
        The file's root table.
    description
        The robot's description.
    overrides
        The robot's ``[robots.NAME]`` table (empty if none).
    """

    root: Table
    description: RobotDescription
    overrides: Mapping[str, Any]

    @classmethod
    def read(cls, root: Table, robot: str | None, tables: frozenset[str]) -> RobotTables:
        """Return the tables for ``robot`` (default: the file's); ``tables`` may be replaced.

        Raises
        ------
        ScenarioError
            An unknown robot, a ``[robots.NAME]`` table for a robot that is neither built
            in nor the one loaded, or one that replaces a table it may not.
        """
        file_robot = root.get("robot", str, DEFAULT_ROBOT)
        description = get_robot(robot or file_robot)
        robots = root.get("robots", dict, {})
        unknown = sorted(set(robots) - set(ROBOTS) - {description.name})
        if unknown:
            raise ScenarioError(f"'robots' has tables for unknown robots {unknown}")
        overrides = robots.get(description.name, {})
        allowed = tables | COMMON_TABLES
        refused = sorted(set(overrides) - allowed)
        if refused:
            raise ScenarioError(
                f"'robots.{description.name}' may replace {sorted(allowed)}, not {refused}"
            )
        return cls(root, description, overrides)

    def table(self, name: str) -> Table:
        """Return table ``name`` (empty if absent) with the robot's replacements of its keys.

        A sub-table in both has its keys replaced one by one.
        """
        extra = self.overrides.get(name, {})
        if not isinstance(extra, Mapping):
            raise ScenarioError(f"robots override of '{name}' must be a table")
        return Table(merged_tables(self.root.get(name, dict, {}), extra), name)

    def perturbations(self) -> tuple[Perturbation, ...]:
        """Return the perturbations: the robot's own list if it has one, else the file's."""
        listed = self.root.get("perturbation", list, [])
        if "perturbation" in self.overrides:
            listed = self.overrides["perturbation"]
        return perturbations_from(listed)

    def wbc(self) -> tuple[WbcGains, str]:
        """Return the ``[wbc]`` gains over the robot's own, and the QP solver's name (DAQP).

        Raises
        ------
        ScenarioError
            An unknown, non-numeric, negative or non-finite key, a sole margin that leaves
            no sole, or an unknown solver.
        """
        table = self.table("wbc")
        solver = table.get("solver", str, "daqp")
        get_solver(solver)  # an unknown name fails here, by name
        torque_limits = table.get("torque_limits", bool, True)
        gains = replace(
            table.numbers_into(WbcGains.for_robot(self.description)), torque_limits=torque_limits
        )
        table.finish()
        for name in WbcGains.number_fields():  # weights, gains, limits: none negative
            value = getattr(gains, name)
            if value is not None and not (math.isfinite(value) and value >= 0.0):
                raise ScenarioError(
                    f"'wbc.{name}' of {self.description.name} must be finite and >= 0, got {value}"
                )
        if gains.sole_margin is not None:
            try:
                self.description.sole.corners(gains.sole_margin)
            except InvalidInputError as error:
                raise ScenarioError(f"[wbc] of {self.description.name}: {error}") from error
        return gains, solver

    def sensing(self) -> Sensing:
        """Return the ``[sensing]`` latency and noise of the measured state.

        Keys (standard deviations, per axis): ``base_position_noise`` [m],
        ``base_orientation_noise`` [rad], ``base_velocity_noise`` [m/s and rad/s],
        ``joint_position_noise`` [rad], ``joint_velocity_noise`` [rad/s]; ``latency_ms``
        (whole milliseconds) and ``seed``.

        Raises
        ------
        ScenarioError
            An unknown key, or a negative, non-finite or fractional-tick value (named).
        """
        table = self.table("sensing")
        values = {
            field: table.get(f"{field}_noise", float, 0.0)
            for field in (
                "base_position",
                "base_velocity",
                "base_orientation",
                "joint_position",
                "joint_velocity",
            )
        }
        latency_ms = table.get("latency_ms", float, 0.0)
        seed = table.get("seed", int, 0)
        table.finish()
        for field, value in (
            *((f"{k}_noise", v) for k, v in values.items()),
            ("latency_ms", latency_ms),
        ):
            if not (math.isfinite(value) and value >= 0.0):
                raise ScenarioError(f"'sensing.{field}' must be finite and >= 0, got {value}")
        if seed < 0:
            raise ScenarioError(f"'sensing.seed' must be >= 0, got {seed}")
        try:
            whole_ticks(1e-3 * latency_ms, TIMESTEP, "'sensing.latency_ms'")
        except InvalidInputError as error:
            raise ScenarioError(str(error)) from None
        return Sensing(seed=seed, latency=1e-3 * latency_ms, **values)

    def world(self) -> WorldDifference:
        """Return the ``[world]`` difference of the simulated robot from the controller's model.

        Keys (all optional; none: the world is the model): ``mass_scale``, a table
        ``body_mass_scale`` (body → factor), a table ``payload`` (``mass`` [kg], ``body``,
        default the torso frame, ``offset`` [m]), ``friction`` (μ), ``contact_solref``
        (2 numbers), ``contact_solimp`` (5), ``joint_damping`` [N m s/rad],
        ``joint_friction`` [N m], ``joint_armature`` [kg m²], ``torque_delay_ms`` (whole
        milliseconds) and ``torque_time_constant_ms``.

        Raises
        ------
        ScenarioError
            An unknown key (named), a bad value, or a body the robot lacks.
        """
        table = self.table("world")
        try:
            world = _world_from(table)
            table.finish()
            whole_ticks(world.torque_delay, TIMESTEP, "'world.torque_delay_ms'")
        except InvalidInputError as error:
            if isinstance(error, ScenarioError):
                raise
            raise ScenarioError(f"[world] of {self.description.name}: {error}") from None
        return world


def _world_from(table: Table) -> WorldDifference:
    """Read the keys of a ``[world]`` table (see :meth:`RobotTables.world`)."""
    scales: tuple[tuple[str, float], ...] = ()
    if table.has("body_mass_scale"):
        bodies = table.table("body_mass_scale")
        scales = tuple(
            (name, bodies.get(name, float)) for name in sorted(table.get("body_mass_scale", dict))
        )
        bodies.finish()
    payload = None
    if table.has("payload"):
        given = table.table("payload")
        payload = Payload(
            given.get("mass", float),
            given.get("body", str) if given.has("body") else None,
            given.vector("offset", 3, (0.0, 0.0, 0.0)),  # type: ignore[arg-type]
        )
        given.finish()
    friction = table.get("friction", float) if table.has("friction") else None
    solref = table.vector("contact_solref", 2) if table.has("contact_solref") else None
    solimp = table.vector("contact_solimp", 5) if table.has("contact_solimp") else None
    return WorldDifference(
        mass_scale=table.get("mass_scale", float, 1.0),
        body_mass_scales=scales,
        payload=payload,
        friction=friction,
        contact_solref=solref,  # type: ignore[arg-type]
        contact_solimp=solimp,  # type: ignore[arg-type]
        joint_damping=table.get("joint_damping", float, 0.0),
        joint_friction=table.get("joint_friction", float, 0.0),
        joint_armature=table.get("joint_armature", float, 0.0),
        torque_delay=1e-3 * table.get("torque_delay_ms", float, 0.0),
        torque_time_constant=1e-3 * table.get("torque_time_constant_ms", float, 0.0),
    )


@dataclass(frozen=True)
class WholeBodySettings:
    """The settings every whole-body experiment reads alike (see the module docstring).

    Attributes
    ----------
    robot
        Its description.
    mass
        Its total mass [kg], the controller model's.
    wbc_gains, solver
        Whole-body weights and gains, and the QP backend's name.
    sensing
        Latency and noise of the measured state.
    world
        How the simulated robot differs from the controller's model.
    """

    robot: RobotDescription
    mass: float
    wbc_gains: WbcGains
    solver: str
    sensing: Sensing
    world: WorldDifference = NOMINAL

    def differences(self) -> str:
        """Return ``"; world: ..."`` and ``"; sensing: ..."`` where they differ (else "")."""
        world = self.world.summary(self.robot)
        sensing = self.sensing.summary()
        return (f"; world: {world}" if world else "") + (f"; sensing: {sensing}" if sensing else "")

    @classmethod
    def read(cls, tables: RobotTables, model: RobotModel | None = None) -> WholeBodySettings:
        """Read the settings of ``tables``' robot (``model``: its model, if built already)."""
        gains, solver = tables.wbc()
        model = model or RobotModel(tables.description)
        world = tables.world()
        if not gains.torque_limits:  # a robot without them: its motors have none either
            world = replace(world, motor_limits=False)
        try:
            links = {f.name for f in model.model.frames if f.type == pin.FrameType.BODY}
            check_world_bodies(world, tables.description, links)
        except InvalidInputError as error:
            raise ScenarioError(f"[world]: {error}") from None
        return cls(tables.description, model.total_mass, gains, solver, tables.sensing(), world)


class WholeBodyExperiment(PerturbedExperiment):
    """A robot in MuJoCo, run by the one closed loop (:func:`footfall.sim.loop.run_whole_body`).

    Subclasses are frozen dataclasses with the fields of
    :class:`~footfall.scenarios.experiment.PerturbedExperiment` and ``settings``; they list
    the tables a ``[robots.NAME]`` table may replace in ``robot_tables``.
    """

    takes_robot: ClassVar[bool] = True
    robot_tables: ClassVar[frozenset[str]] = frozenset()
    push_directions: ClassVar[tuple[str, ...] | None] = ("forward", "back", "left", "right")
    max_push_speed: ClassVar[float] = 1.0
    settings: WholeBodySettings

    @property
    def dt(self) -> float:
        """Return the time step [s]: MuJoCo's, at which the controller ticks too."""
        return TIMESTEP

    @property
    def robot(self) -> str:
        """Return the robot's name."""
        return self.settings.robot.name

    @property
    def mass(self) -> float:
        """Return the robot's mass [kg]."""
        return self.settings.mass

    @property
    def label(self) -> str:
        """Return ``<scenario>-<robot>``: runs on other robots write elsewhere."""
        return f"{self.name}-{self.robot}"

    def solver(self, options: RunOptions) -> str:
        """Return the QP backend's name: the run's, else the scenario's."""
        return options.solver or self.settings.solver
