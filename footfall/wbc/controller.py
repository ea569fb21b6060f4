"""The whole-body controller: a list of tasks and a set of contacts in one weighted QP.

Per tick (after ``RobotModel.update``) and for the names of the contacts active now:
contact maps (4.1)–(4.4), the input dynamics (4.5)–(4.7), the active contacts' rows (zero
sole acceleration, footnote 4 of chapter 4) and then each task's rows in list order
(:mod:`footfall.wbc.tasks`: CoM wrench with angular momentum regulation (4.9)–(4.13), frame
tasks (4.14)–(4.25), posture (4.26)–(4.27), or any other kind), stacked; the regularization
(4.28) on the diagonal of H; and the QP (4.31) with torque limits, 0 ≤ ρ ≤ ρ_max and joint
limits by constraint attractors (Sec. 3.3), solved by a backend from
:mod:`footfall.wbc.solvers`. The controller knows no task kind and no foot: adding a task
is adding an object to its list.

The QP is built in :mod:`footfall._core` (``WholeBodyQp``) from the compiled model's
results: the maps, the input dynamics and the rows never pass through Python unless a task
written in Python asks for them (:meth:`~footfall.wbc.Task.add_rows`), or :meth:`build`
copies them out to be looked at.

If the QP is infeasible because the torque limits cannot give the accelerations the
joint-limit attractors ask for (a leg stretching to its knee limit at take-off, in flight,
where no contact force helps), it is solved again without those rows and the result says
so (``joint_limits_relaxed``): a tick that keeps its tasks beats one that repeats old
torques. If it still fails, no NaN or unbounded torque leaves the controller: the last
valid torques, clipped to the limits, are sent again (zero torques before any valid
solution), and the result's status says why.
"""

from __future__ import annotations

import difflib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, fields, replace
from types import MappingProxyType
from typing import Any, NamedTuple

import numpy as np

from footfall import _core
from footfall._typing import FloatArray
from footfall.errors import InvalidInputError, RobotDescriptionError
from footfall.math import AttractorPoles, MotionLimits
from footfall.robot.description import RobotDescription
from footfall.robot.model import RobotModel
from footfall.wbc.contacts import ContactMaps, SoleContact
from footfall.wbc.dynamics import InputDynamics
from footfall.wbc.qp import QpProblem
from footfall.wbc.solvers import QpSolver, SolveStatus, get_solver
from footfall.wbc.tasks.base import Task, TaskContext, TaskRows


@dataclass(frozen=True)
class WbcGains:
    """Weights, gains and limits of the whole-body controller and its standard tasks.

    Weights are per task row; the thesis balances them by hand, these work for Talos and G1.
    The controller itself reads the regularization, ``max_contact_force``,
    ``torque_limits`` and ``joint_limit_poles``; :func:`~footfall.wbc.standard_controller`
    the rest.
    """

    com_force_weight: float = 1.0  # [1/N²]
    com_torque_weight: float = 0.1  # [1/(N m)²]
    angular_momentum_gain: float = 5.0  # k_h,l [1/s] of (4.10)
    stance_weight: float = 1e5  # per unit input change (see tasks.acceleration_rows)
    # Footnote 4 lowers the swing weight about 100 times; 10 times here: at 100 the swing
    # foot lagged its reference by up to 9 cm on stairs (torque-limited legs).
    swing_weight: float = 1e4
    foot_poles: tuple[float, float] = (-25.0, -25.0)  # [1/s]
    torso_weight: float = 10.0
    torso_poles: tuple[float, float] = (-10.0, -10.0)
    posture_weight: float = 1e-2  # legs, per (rad/s²)² of joint acceleration error
    # Arms, waist and head; None: the robot's (RobotDescription.upper_body_posture_weight).
    upper_body_posture_weight: float | None = None
    posture_poles: tuple[float, float] = (-6.0, -6.0)
    # Regularization keeps H well conditioned (cond < 1e12) for the active-set solver.
    torque_regularization: float = 1e-4
    force_regularization: float = 1e-5
    # μ of the QP's friction pyramids: the ground's friction as the controller knows it,
    # times 0.7 for what it does not (0.7 against MuJoCo's 1.0; walk-slippery: 0.7 × 0.4).
    friction: float = 0.7
    # Contact corners this far inside the sole's edges [m]; None: the robot's
    # (RobotDescription.sole_margin).
    sole_margin: float | None = None
    max_contact_force: float = 3000.0  # ρ_max [N]
    # False: no torque bounds in the QP, as the thesis simulated Toro (Sec. 6.8).
    torque_limits: bool = True
    joint_limit_poles: AttractorPoles = field(
        default_factory=lambda: AttractorPoles((-30.0, -30.0), -50.0)
    )

    @classmethod
    def number_fields(cls) -> tuple[str, ...]:
        """Return the fields that take one number (those a ``[wbc]`` table may set)."""
        default = cls()
        return tuple(
            f.name
            for f in fields(cls)
            if isinstance(getattr(default, f.name), float) or getattr(default, f.name) is None
        )

    @classmethod
    def for_robot(cls, description: RobotDescription) -> WbcGains:
        """Return the defaults with the robot's own gains (``description.wbc_gains``).

        Raises
        ------
        RobotDescriptionError
            A name that is no number field (named, with the nearest one).
        """
        known = cls.number_fields()
        for name in description.wbc_gains:
            if name not in known:
                nearest = difflib.get_close_matches(name, known, n=1)
                hint = f" (did you mean '{nearest[0]}'?)" if nearest else ""
                raise RobotDescriptionError(
                    f"robot {description.name}: unknown key 'wbc.{name}'{hint}; the number "
                    f"fields of WbcGains are {', '.join(known)}"
                )
        gains: dict[str, Any] = dict(description.wbc_gains)
        return replace(cls(), **gains)


@dataclass(frozen=True)
class WbcResult:
    """One tick's output.

    Attributes
    ----------
    torques
        τ_act [N m] in the model's joint order, always finite and within limits.
    forces
        ρ [N]; zeros after a failure.
    wrenches
        Per active contact, by its frame's name, the contact wrench [force; moment about
        the sole origin] (world axes) [N, N m]; empty after a failure.
    contact_force
        The sum of the contact forces [N] (world), shape (3,); zero after a failure.
    accelerations
        q̈ (4.7) of the solution (q̈_MB after a failure).
    solve_time
        QP solve time [s] (DAQP's includes forming H and f in the core).
    status
        ``SolveStatus.OPTIMAL``, or how the solve failed (the fallback torques were sent).
    message
        Why it failed; empty when optimal.
    joint_limits_relaxed
        The joint-limit rows were dropped to make the QP feasible.
    """

    torques: FloatArray
    forces: FloatArray
    wrenches: dict[str, FloatArray]
    contact_force: FloatArray
    accelerations: FloatArray
    solve_time: float
    status: SolveStatus
    message: str = ""
    joint_limits_relaxed: bool = False


class WbcProblem(NamedTuple):
    """One tick's task rows, QP and the maps they were built from."""

    tasks: list[TaskRows]
    problem: QpProblem
    maps: ContactMaps
    dynamics: InputDynamics


class WholeBodyController:
    """The weighted-QP whole-body controller of chapter 4 for one robot.

    Parameters
    ----------
    robot
        The controller's model; its state must be current at each :meth:`solve`.
    tasks
        The tasks, stacked in this order after the active contacts' rows.
    contacts
        Every contact that may become active, named by frame.
    gains
        Regularization, ρ_max and the joint-limit attractor poles are read from it.
    solver
        A registry name (:func:`~footfall.wbc.solvers.get_solver`) or a backend.

    The contacts, gains and limits go into the compiled QP once, here: they are read-only
    afterwards. The task list and the solver may be changed between ticks.

    Raises
    ------
    InvalidInputError
        Two contacts on one frame, or a task that is no :class:`~footfall.wbc.Task`.
    SolverNotFoundError
        An unknown solver name.
    """

    def __init__(
        self,
        robot: RobotModel,
        tasks: Sequence[Task],
        contacts: Sequence[SoleContact],
        gains: WbcGains | None = None,
        solver: str | QpSolver = "daqp",
    ) -> None:
        self.robot = robot
        self.tasks = list(tasks)
        strangers = [task for task in self.tasks if not isinstance(task, Task)]
        if strangers:
            raise InvalidInputError(
                f"tasks must be footfall.wbc.Task instances (rows and add_rows), got {strangers}"
            )
        by_frame = {contact.frame: contact for contact in contacts}
        if len(by_frame) != len(contacts):
            raise InvalidInputError("two contacts on one frame")
        self._contacts = MappingProxyType(by_frame)
        self._gains = g = gains or WbcGains()
        self.solver = get_solver(solver) if isinstance(solver, str) else solver
        m = robot.model
        self._limits = MotionLimits.symmetric_velocity(
            m.lowerPositionLimit[7:], m.upperPositionLimit[7:], m.velocityLimit[6:]
        )
        n_act = robot.nv - 6
        self._last_torques = np.zeros(n_act)
        limits = np.array(robot.torque_limits if g.torque_limits else np.full(n_act, np.inf))
        limits.flags.writeable = False
        self._torque_limits: FloatArray = limits
        self._contact_indices = {name: i for i, name in enumerate(by_frame)}
        self._qp = _core.WholeBodyQp(
            robot.compiled,
            [robot.frame_id(contact.frame) for contact in contacts],
            [contact.basis for contact in contacts],
            [contact.weight for contact in contacts],
            g.torque_regularization,
            g.force_regularization,
            limits,
            g.max_contact_force,
            self._limits.rows,
            g.joint_limit_poles.gains,
        )

    @property
    def contacts(self) -> Mapping[str, SoleContact]:
        """Every contact that may become active, by frame name (read-only)."""
        return self._contacts

    @property
    def gains(self) -> WbcGains:
        """The gains the QP was built with."""
        return self._gains

    @property
    def limits(self) -> MotionLimits:
        """The joints' position and velocity limits (the model's), bounded by attractors."""
        return self._limits

    @property
    def torque_limits(self) -> FloatArray:
        """τ_max [N m] of the QP (infinite with ``gains.torque_limits`` false), read-only."""
        return self._torque_limits

    def _begin(
        self, active: Sequence[str], com_force: FloatArray | None
    ) -> tuple[list[str], TaskContext]:
        """Start the tick's QP in the core and add every row.

        Return the row blocks' names and the tasks' context (which holds the dynamics and
        maps once a task or :meth:`build` has read them).
        """
        try:
            indices = [self._contact_indices[name] for name in active]
        except KeyError as error:
            raise InvalidInputError(
                f"no contact on frame {error.args[0]!r}; contacts: {', '.join(self.contacts)}"
            ) from None
        qp = self._qp
        qp.begin(indices, com_force)
        context = TaskContext(self.robot, qp=qp)
        names = list(active)  # the contacts' stance rows come first
        for task in self.tasks:
            if task.add_rows(context, qp):
                names.append(task.name)
            if qp.row_blocks != len(names):
                raise InvalidInputError(
                    f"task {task.name!r}: add_rows must add one block of rows when it returns "
                    f"True, none when False (the QP has {qp.row_blocks} blocks for {len(names)})"
                )
        return names, context

    def build(self, active: Sequence[str], com_force: FloatArray | None = None) -> WbcProblem:
        """Return this tick's rows and QP for the contacts named ``active`` (by frame).

        Call ``robot.update`` first. ``com_force`` [N] is a known force on the CoM besides
        the contacts, added to the equations of motion (:func:`~footfall.wbc.input_dynamics`):
        the estimate of a disturbance the contacts need not carry. The rows and maps are
        copied out of the compiled QP (:meth:`solve` does without them).

        Raises
        ------
        InvalidInputError
            ``active`` names a frame without a contact.
        """
        names, context = self._begin(active, com_force)
        problem = QpProblem(*self._qp.problem(True))  # joint limits by (3.9)–(3.12)
        rows = [TaskRows(name, *self._qp.rows(block)) for block, name in enumerate(names)]
        return WbcProblem(rows, problem, context.maps, context.dynamics)

    def solve(self, active: Sequence[str], com_force: FloatArray | None = None) -> WbcResult:
        """Return the torques for the robot's current state and the ``active`` contacts.

        Call ``robot.update`` and set the tasks' references first. ``com_force``: see
        :meth:`build`.
        """
        self._begin(active, com_force)
        qp = self._qp
        n_act, n_rho = qp.n_act, qp.n_u - qp.n_act
        solution = self.solver.solve_compiled(qp, True)  # joint limits by (3.9)–(3.12)
        relaxed = solution.u is None and n_act > 0  # the joint-limit rows are the only rows
        if relaxed:
            solution = self.solver.solve_compiled(qp, False)
        if solution.u is None:
            limit = self._torque_limits
            return WbcResult(
                np.clip(self._last_torques, -limit, limit),
                np.zeros(n_rho),
                {},
                np.zeros(3),
                qp.dynamics()[1],
                solution.solve_time,
                solution.status,
                f"fallback: {solution.message}",
            )
        u = solution.u
        self._last_torques = u[:n_act].copy()
        accelerations, wrenches, contact_force = qp.outcome(u)
        return WbcResult(
            u[:n_act],
            u[n_act:],
            dict(zip(active, wrenches, strict=True)),
            contact_force,
            accelerations,
            solution.solve_time,
            solution.status,
            "",
            relaxed,
        )
