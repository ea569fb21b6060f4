"""What every whole-body experiment shares: a robot in MuJoCo and its scenario tables.

A whole-body scenario file names its ``robot`` (a built-in name or a description file's
path; ``--robot`` replaces it), the whole-body weights and gains (``[wbc]``: any
number-valued field of :class:`~footfall.wbc.WbcGains`, e.g. ``sole_margin``, and
``solver``, a QP backend's name), the sensing noise (``[sensing]``) and the perturbations
(``[[perturbation]]``, on the pelvis/base). A table ``[robots.NAME]`` holds per-robot
replacements of the keys of the kind's tables (say a shorter step for G1) and may replace
the perturbation list (``[[robots.NAME.perturbation]]``). The numbers that belong to a
robot's controller, not to a scenario, are its description's.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, ClassVar

from footfall.errors import InvalidInputError, ScenarioError
from footfall.robot import ROBOTS, RobotDescription, RobotModel, get_robot
from footfall.scenarios.common import perturbations_from
from footfall.scenarios.config import Table
from footfall.scenarios.experiment import PerturbedExperiment, RunOptions
from footfall.sim import Perturbation
from footfall.sim.loop import Sensing
from footfall.wbc import WbcGains, get_solver

DEFAULT_ROBOT = "talos"
"""The robot of a scenario file that names none."""

COMMON_TABLES = frozenset({"wbc", "sensing", "perturbation"})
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
        """Return table ``name`` (empty if absent) with the robot's replacements of its keys."""
        data = dict(self.root.get(name, dict, {}))
        extra = self.overrides.get(name, {})
        if not isinstance(extra, Mapping):
            raise ScenarioError(f"robots override of '{name}' must be a table")
        data.update(extra)
        return Table(data, name)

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
            An unknown or non-numeric key, a sole margin that leaves no sole, or an
            unknown solver.
        """
        table = self.table("wbc")
        solver = table.get("solver", str, "daqp")
        get_solver(solver)  # an unknown name fails here, by name
        gains = table.numbers_into(WbcGains.for_robot(self.description))
        table.finish()
        if gains.sole_margin is not None:
            try:
                self.description.sole.corners(gains.sole_margin)
            except InvalidInputError as error:
                raise ScenarioError(f"[wbc] of {self.description.name}: {error}") from error
        return gains, solver

    def sensing(self) -> Sensing:
        """Return the ``[sensing]`` noise on the measured base state."""
        table = self.table("sensing")
        sensing = Sensing(
            table.get("base_position_noise", float, 0.0),
            table.get("base_velocity_noise", float, 0.0),
            table.get("seed", int, 0),
        )
        table.finish()
        return sensing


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
        Noise on the measured base state.
    """

    robot: RobotDescription
    mass: float
    wbc_gains: WbcGains
    solver: str
    sensing: Sensing

    @classmethod
    def read(cls, tables: RobotTables, model: RobotModel | None = None) -> WholeBodySettings:
        """Read the settings of ``tables``' robot (``model``: its model, if built already)."""
        gains, solver = tables.wbc()
        mass = (model or RobotModel(tables.description)).total_mass
        return cls(tables.description, mass, gains, solver, tables.sensing())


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
