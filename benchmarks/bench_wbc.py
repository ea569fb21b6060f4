"""Whole-body control tick of Talos and G1, split into its parts, per QP backend.

Prints, for each robot, the median and 99th percentile [ms] of one control tick: the model
update (Pinocchio: M, h, Jacobians, drifts, CoM, centroidal matrix), the task assembly
(contact maps, input dynamics, tasks; for ProxQP also H and f, which DAQP forms where it is
compiled, in its part) and the QP solve, for DAQP and ProxQP.
The state is the robot standing in MuJoCo, the tick the one the balance scenarios run.
Then the standing tick with the torso task's rows written in Python (a user's task, beside
the compiled rows of the built-in ones), and the whole walking tick (model update, DCM control,
swing, QP) over 3 s of the ``walk`` scenario, in three runs, each against its floor measured
in the same run: for the same states and QPs, Pinocchio's algorithms of the tick
(computeAllTerms, computeMinverse, the soles' and torso's Jacobians and drifts) plus one
warm-started DAQP solve, both timed in C++ (``footfall._core``). Beside it the
spread of one standing tick repeated on a frozen state (the machine's own jitter, against
which to read the walking tick's 99th percentile); the first walk's first QPs solved again by
DAQP, ProxQP and quadprog side by side, and by DAQP over the contact forces alone, the
torques eliminated (:func:`eliminate_torques`); the running tick
(model update, BID control, swing, QP) over the first second of the ``run`` scenario's
run after a two-step walk, and TSID's and
PlaCo's standing ticks on the same robots, run in their own virtual environments
(``benchmarks/peers``), with our tick as a ratio to theirs.
One BLAS thread throughout: the tick must run on one core.
"""

# ruff: noqa: E402 (the BLAS thread count must be set before numpy loads)
from __future__ import annotations

import os

for _variable in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS"):  # one core, set before numpy
    os.environ.setdefault(_variable, "1")

import dataclasses
import json
import subprocess
import time
from collections.abc import Iterator
from pathlib import Path
from typing import NamedTuple

import numpy as np

from footfall import _core
from footfall._typing import FloatArray
from footfall.math import QuaternionGains, angular_acceleration_command, from_rotation_matrix
from footfall.robot import G1, TALOS, RobotDescription, RobotModel, get_robot
from footfall.robot.model import compiled_dynamics, sole_frame_name
from footfall.scenarios.whole_body_run import WholeBodyRunScenario
from footfall.scenarios.whole_body_walk import WholeBodyWalkScenario
from footfall.sim.mujoco_sim import MujocoRobot
from footfall.wbc import (
    QpProblem,
    QpSolution,
    StandardWbc,
    Task,
    TaskContext,
    TaskRows,
    get_solver,
    hold_standing,
    standard_controller,
)
from footfall.wbc.solvers import DaqpSolver, SolveStatus

TICKS = 300


def measure(description: RobotDescription, backend: str) -> dict[str, np.ndarray]:
    """Return the standing tick's parts [ms], tick by tick: update, assembly, QP, tick.

    The controller's own path (``solve``): the QP part is the backend's solve time (DAQP's
    includes forming H and f in the core), the assembly (contact maps, input dynamics, rows)
    the rest of ``solve``.
    """
    robot = RobotModel(description)
    sim = MujocoRobot(description, robot)
    wbc = standard_controller(robot, solver=backend)
    controller = wbc.controller
    robot.update(*sim.state())
    contacts = hold_standing(wbc)
    parts: dict[str, list[float]] = {"update": [], "assembly": [], "qp": [], "tick": []}
    for _ in range(TICKS):
        q, v = sim.state()
        t0 = time.perf_counter()
        robot.update(q, v)
        t1 = time.perf_counter()
        result = controller.solve(contacts)
        t2 = time.perf_counter()
        parts["update"].append(t1 - t0)
        parts["assembly"].append(t2 - t1 - result.solve_time)
        parts["qp"].append(result.solve_time)
        parts["tick"].append(t2 - t0)
        if result.status is not SolveStatus.OPTIMAL:  # counted; the fallback torques are sent
            parts.setdefault("failed", []).append(1.0)
        sim.step(result.torques)
    return {name: 1e3 * np.array(values) for name, values in parts.items()}


WALK_TICKS = 3000
WALK_RUNS = 3


class RecordingDaqp(DaqpSolver):
    """The DAQP backend, keeping where its last problem is (for the floor's replay)."""

    def __init__(self) -> None:
        super().__init__()
        self._last: tuple[_core.WholeBodyQp, bool] | None = None

    def solve_compiled(self, qp: _core.WholeBodyQp, joint_limits: bool) -> QpSolution:
        self._last = qp, joint_limits  # after a relaxed retry: the retry's
        return super().solve_compiled(qp, joint_limits)

    def last_problem(self) -> QpProblem:
        """Return the last problem solved, copied out of the core (before the next tick)."""
        assert self._last is not None
        qp, joint_limits = self._last
        return QpProblem(*qp.problem(joint_limits))


class WalkRun(NamedTuple):
    """One run of ``walk``: tick and floor times [ms], tick by tick, and the QPs solved."""

    ticks: FloatArray
    floor: FloatArray
    problems: list[QpProblem]


def measure_walking(robot_name: str) -> WalkRun:
    """Return the walking tick times [ms] over 3 s of ``walk``, their floor's and the QPs.

    The tick: model update, DCM control, swing, QP. The floor, tick by tick on the same
    states and QPs: :func:`pinocchio_times` plus DAQP's warm update and solve timed in C++.
    The states and QPs are recorded in a second pass of the same walk (the simulation and
    the controller are deterministic), untimed: a QP copied out of the core after each
    tick would cool the next tick's caches (about 50 µs a tick more, measured).
    """
    ticks = [tick for tick, _, _ in _walk(robot_name, record=False)]
    recorded = list(_walk(robot_name, record=True))
    states = [state for _, state, _ in recorded]
    problems = [problem for _, _, problem in recorded if problem is not None]
    workspace = _core.DaqpWorkspace()
    qp = [workspace.solve(*problem)[3] for problem in problems]
    floor = pinocchio_times(RobotModel(get_robot(robot_name)), states) + np.array(qp)
    return WalkRun(1e3 * np.array(ticks), 1e3 * floor, problems)


def _walk(
    robot_name: str, record: bool
) -> Iterator[tuple[float, tuple[FloatArray, FloatArray], QpProblem | None]]:
    """Yield, tick by tick of ``walk``: the tick's time [s], its state and (``record``) QP."""
    scenario = WholeBodyWalkScenario.from_file("walk", robot_name)
    description = get_robot(robot_name)
    robot = RobotModel(description)
    sim = MujocoRobot(description, robot, scenario.terrain)
    robot.update(*sim.state())
    walker = scenario.embedding(robot, scenario.settings.solver)
    recorder = RecordingDaqp()
    walker.wbc.controller.solver = recorder
    force = None
    for _ in range(WALK_TICKS):
        q, v = sim.state()
        start = time.perf_counter()
        robot.update(q, v)
        tick = walker.update(sim.time, force)
        elapsed = time.perf_counter() - start
        yield elapsed, (q, v), recorder.last_problem() if record else None
        sim.step(tick.result.torques)
        force = sim.ground_reaction_force()


QP_BACKENDS = ("daqp", "proxqp", "qpsolvers:quadprog")
QP_COMPARED = 500
"""QPs of a walk solved by every backend: its first 0.5 s (ProxQP takes tens of ms each)."""


def compare_solvers(problems: list[QpProblem]) -> dict[str, tuple[FloatArray, float]]:
    """Return, per backend, its solve times [ms] over a walk's QPs and its largest deviation.

    Each backend solves the sequence in order (DAQP and ProxQP warm-started, quadprog cold);
    the deviation is max |u − u_DAQP| over the walk, relative to max |u_DAQP|.
    """
    solutions: dict[str, list[FloatArray]] = {}
    times: dict[str, FloatArray] = {}
    for name in QP_BACKENDS:
        solver = get_solver(name)
        results = [solver.solve(problem) for problem in problems]
        times[name] = 1e3 * np.array([result.solve_time for result in results])
        solutions[name] = [
            np.full(problem.H.shape[0], np.nan) if result.u is None else result.u
            for problem, result in zip(problems, results, strict=True)
        ]
    reference = solutions["daqp"]
    deviation = {
        name: max(
            float(np.abs(u - u_ref).max() / np.abs(u_ref).max())
            for u, u_ref in zip(solutions[name], reference, strict=True)
        )
        for name in QP_BACKENDS
    }
    return {name: (times[name], deviation[name]) for name in QP_BACKENDS}


class TorqueElimination(NamedTuple):
    """The walk's QPs with the torques eliminated, against the QPs as they are (DAQP, C++ times)."""

    exact: int  # QPs where no row with the torques binds at the reduced solution
    full_ms: FloatArray  # DAQP on (τ, ρ), those QPs
    reduced_ms: FloatArray  # DAQP on ρ alone, those QPs
    torque_deviation: float  # max |τ − τ_full| / max |τ_full| over them


def eliminate_torques(problems: list[QpProblem], n_act: int) -> TorqueElimination:
    """Solve each QP (4.30)–(4.31) again over the contact forces alone, the torques eliminated.

    Without a bound on them, the torques minimising the cost for given forces ρ are
    τ = K ρ + k (H_ττ τ + H_τρ ρ = f_τ); put in, the QP over ρ has the Schur complement
    H_ρρ + H_ρτ K as its Hessian, and the torque bounds and joint-limit rows become rows on
    ρ. Its solution is the full QP's wherever none of those rows binds (then τ is
    unconstrained at the optimum); where one binds, the full QP must decide. Issue 13 asks
    whether the τ + ρ structure lets the tick solve a smaller QP: this counts how often the
    smaller one would do and times both solves in C++ (the Schur complement, in NumPy here,
    is not timed).
    """
    full, reduced = _core.DaqpWorkspace(), _core.DaqpWorkspace()
    full_ms, reduced_ms, deviation = [], [], 0.0
    t, r = slice(0, n_act), slice(n_act, None)  # torques, contact forces
    for problem in problems:
        H, f, lower, upper, A = problem.H, problem.f, problem.lower, problem.upper, problem.A
        flag, u, _, full_s = full.solve(H, f, lower, upper, A, problem.a_lower, problem.a_upper)
        if flag < 1:
            continue
        solved = np.linalg.solve(H[t, t], np.column_stack((H[t, r], f[t])))
        K, k = -solved[:, :-1], solved[:, -1]
        H_rho = H[r, r] + H[r, t] @ K
        rows = np.vstack((K, A[:, t] @ K + A[:, r]))  # torques, then the joint-limit rows
        offset = np.concatenate((k, A[:, t] @ k))
        low = np.concatenate((lower[t], problem.a_lower)) - offset
        high = np.concatenate((upper[t], problem.a_upper)) - offset
        flag, rho, _, reduced_s = reduced.solve(
            0.5 * (H_rho + H_rho.T), f[r] - H[r, t] @ k, lower[r], upper[r], rows, low, high
        )
        if flag < 1:
            continue
        value = rows @ rho
        if np.any((value <= low + 1e-9) | (value >= high - 1e-9)):
            continue  # a torque bound or joint limit binds: the full QP decides
        full_ms.append(1e3 * full_s)
        reduced_ms.append(1e3 * reduced_s)
        tau = K @ rho + k
        deviation = max(deviation, float(np.abs(tau - u[t]).max() / np.abs(u[t]).max()))
    return TorqueElimination(len(full_ms), np.array(full_ms), np.array(reduced_ms), deviation)


def pinocchio_times(robot: RobotModel, states: list[tuple[FloatArray, FloatArray]]) -> FloatArray:
    """Return the times [s] of the Pinocchio algorithms a tick runs, state by state.

    computeAllTerms, computeMinverse, the frame placements, and the hybrid Jacobian and
    classical acceleration of both soles and the torso: the compiled model's update
    (``footfall._core.RigidBodyDynamics``), timed in C++ on a model of its own.
    """
    dynamics = compiled_dynamics(robot.model)
    description = robot.description
    names = [sole_frame_name(description, side) for side in ("left", "right")]
    frames = [robot.frame_id(name) for name in (*names, description.torso_frame)]
    return np.array([dynamics.timed_update(q, v, frames) for q, v in states])


RUN_TIME = 1.0
"""Running time measured [s] (today's runner falls within about two seconds)."""


def measure_running(robot_name: str) -> FloatArray:
    """Return the running tick times [ms]: BID control, swing, QP, after a two-step walk."""
    scenario = WholeBodyRunScenario.from_file("run", robot_name)
    assert scenario.walk is not None
    short = dataclasses.replace(scenario, walk=dataclasses.replace(scenario.walk, steps=2))
    start = 3 * scenario.walk.step_duration  # footstep 3 lands: the run begins
    run = short.with_duration(start + RUN_TIME).run().runs[0]
    running = run.log["time"] >= run.metrics["run_start_s"]
    return 1e3 * run.log["tick_s"][running]


def measure_frozen(
    description: RobotDescription, python_torso: bool = False, ticks: int = WALK_TICKS
) -> FloatArray:
    """Return the times [ms] of one standing tick repeated on a frozen state.

    The work is identical every time, so the spread is the machine's alone (scheduling,
    caches, frequency): the yardstick for the walking tick's 99th percentile. With
    ``python_torso`` the torso task is :class:`PythonTorso`.
    """
    robot = RobotModel(description)
    q, v = MujocoRobot(description, robot).state()
    robot.update(q, v)
    wbc = standard_controller(robot)
    if python_torso:
        tasks = wbc.controller.tasks
        tasks[tasks.index(wbc.torso)] = PythonTorso(wbc)
    contacts = hold_standing(wbc)
    wbc.controller.solve(contacts)  # the first, cold QP solve is not timed
    times = []
    for _ in range(ticks):
        start = time.perf_counter()
        robot.update(q, v)
        wbc.controller.solve(contacts)
        times.append(time.perf_counter() - start)
    return 1e3 * np.array(times)


class PythonTorso(Task):
    """The torso's orientation task (4.22)–(4.25) as a user would write it: rows in NumPy.

    The same rows as the built-in :class:`~footfall.wbc.FrameTask`, whose D = J Q,
    d and weights come from ``footfall._core``.
    """

    def __init__(self, wbc: StandardWbc) -> None:
        self.name = "torso"
        self.task = wbc.torso
        self.gains = QuaternionGains.from_poles(*wbc.controller.gains.torso_poles)

    def rows(self, context: TaskContext) -> TaskRows | None:
        reference = self.task.reference
        if reference is None or reference.orientation is None:
            return None
        robot, dynamics, frame = context.robot, context.dynamics, self.task.frame
        J = robot.frame_jacobian(frame)[3:]
        zeta = from_rotation_matrix(robot.frame_placement(frame).rotation, check=False)
        desired = angular_acceleration_command(zeta, J @ robot.v, reference.orientation, self.gains)
        D = J @ dynamics.Q
        d = desired - robot.frame_drift(frame)[3:] - J @ dynamics.multibody_acceleration
        weights = np.asarray(self.task.weight, dtype=np.float64) / np.maximum(
            np.einsum("ij,ij->i", D, D), 1e-12
        )
        return TaskRows(self.name, D, d, np.broadcast_to(weights, (3,)).copy())


def python_task_cost(description: RobotDescription) -> tuple[float, float]:
    """Return the standing tick's medians [ms], built-in torso task then :class:`PythonTorso`.

    Alternated over five rounds of 600 ticks, so that the machine's drifts hit both alike.
    """
    built_in, python = [], []
    for _ in range(5):
        built_in.append(measure_frozen(description, ticks=600))
        python.append(measure_frozen(description, python_torso=True, ticks=600))
    return float(np.median(built_in)), float(np.median(python))


PEERS = Path(__file__).parent / "peers"


PEER_ROUNDS = 5
"""Rounds of theirs-then-ours standing ticks, so that the machine's drifts hit both alike."""


def peer_tick(library: str, robot: str) -> dict[str, object] | None:
    """Run a peer's tick script in its own venv; None (said why) when it cannot run."""
    python = PEERS / f".venv-{library}" / "bin" / "python"
    if not python.exists():
        print(f"  {library}: no {python.parent.parent} (run: bash {PEERS / 'setup.sh'})")
        return None
    command = [str(python), str(PEERS / f"{library}_tick.py"), "--robot", robot]
    done = subprocess.run(command, capture_output=True, text=True, check=False)
    if done.returncode != 0:
        print(f"  {library}: failed ({done.stderr.strip().splitlines()[-1:]})")
        return None
    result: dict[str, object] = json.loads(done.stdout.strip().splitlines()[-1])
    return result


def _runs(values: list[float], spec: str = ".3f") -> str:
    """Return the median over runs with the runs' range: 'median (min–max)'."""
    low, mid, high = min(values), float(np.median(values)), max(values)
    return f"{mid:{spec}} ({low:{spec}}–{high:{spec}})"


def _spread(times: FloatArray) -> float:
    return float(np.percentile(times, 99) / np.median(times))


def main() -> None:
    """Print the table, then our tick against TSID's and PlaCo's."""
    print(
        f"{'robot':6s} {'backend':8s} "
        + " ".join(f"{p:>17s}" for p in ("update", "assembly", "qp", "tick"))
        + "  QP failures"
    )
    print(f"{'':15s} " + " ".join(f"{'median / p99 ms':>17s}" for _ in range(4)))
    for description in (TALOS, G1):
        for backend in ("daqp", "proxqp"):
            parts = measure(description, backend)
            failed = len(parts.pop("failed", []))
            cells = " ".join(
                f"{np.median(v):7.3f} / {np.percentile(v, 99):6.3f}" for v in parts.values()
            )
            print(f"{description.name:6s} {backend:8s} {cells}  {failed:4d}")
    print("\nStanding tick with the torso task's rows written in Python (NumPy) instead:")
    for description in (TALOS, G1):
        built_in, python = python_task_cost(description)
        print(
            f"  {description.name:6s} {built_in:7.3f} ms built-in, {python:7.3f} ms with the Python"
            f" torso task ({1e3 * (python - built_in):+5.1f} µs, {python / built_in:4.2f} ×)"
        )
    print(
        f"\nWalking (scenario 'walk', 3 s, {WALK_RUNS} runs): model update, DCM control, swing,"
        " QP, per tick, against its floor (Pinocchio's algorithms + one warm DAQP solve):"
    )
    walks = {}
    for description in (TALOS, G1):
        runs = walks[description.name] = [
            measure_walking(description.name) for _ in range(WALK_RUNS)
        ]
        medians = [float(np.median(run.ticks)) for run in runs]
        p99s = [float(np.percentile(run.ticks, 99)) for run in runs]
        floors = [float(np.median(run.floor)) for run in runs]
        ratios = [tick / floor for tick, floor in zip(medians, floors, strict=True)]
        frozen = measure_frozen(description)
        print(
            f"  {description.name:6s} tick {_runs(medians)} ms median, {_runs(p99s)} ms p99; "
            f"floor {_runs(floors)} ms; tick/floor {_runs(ratios, '.2f')}"
        )
        print(
            f"  {'':6s} one standing tick repeated on a frozen state: p99/median "
            f"{_spread(frozen):4.2f}"
        )
    print(
        f"\nThe first walk's first {QP_COMPARED} QPs solved again by each backend (the solve"
        " call from Python):"
    )
    for name, runs in walks.items():
        problems = runs[0].problems[:QP_COMPARED]
        for backend, (times, deviation) in compare_solvers(problems).items():
            print(
                f"  {name:6s} {backend:18s} {np.median(times):7.3f} ms median, "
                f"{np.percentile(times, 99):7.3f} ms p99; max |u − u_DAQP| / max |u_DAQP| "
                f"{deviation:8.1e}"
            )
    print(
        "\nThe same QPs over the contact forces alone, the torques eliminated (DAQP, timed"
        " in C++, on the QPs where no torque bound or joint-limit row binds):"
    )
    for name, runs in walks.items():
        problems = runs[0].problems[:QP_COMPARED]
        n_act = RobotModel(get_robot(name)).nv - 6
        elimination = eliminate_torques(problems, n_act)
        print(
            f"  {name:6s} exact in {elimination.exact} of {len(problems)} QPs; DAQP "
            f"{np.median(elimination.full_ms):6.3f} ms median on (τ, ρ), "
            f"{np.median(elimination.reduced_ms):6.3f} ms on ρ alone; max |τ − τ_full| / "
            f"max |τ_full| {elimination.torque_deviation:8.1e}"
        )
    print(f"\nRunning (scenario 'run', {RUN_TIME:g} s after a two-step walk): BID, swing, QP:")
    for description in (TALOS, G1):
        ticks = measure_running(description.name)
        print(
            f"  {description.name:6s} {np.median(ticks):7.3f} ms median, "
            f"{np.percentile(ticks, 99):7.3f} ms p99 over {ticks.size} ticks"
        )
    print(
        "\nPeers on the same robot, standing on both feet (benchmarks/peers/README.md), "
        f"{PEER_ROUNDS} rounds of theirs then ours; ratio = ours / theirs, per round:"
    )
    for description in (TALOS, G1):
        name = description.name
        for library in ("tsid", "placo"):
            ours_ms, theirs_ms = [], []
            for _ in range(PEER_ROUNDS):
                peer = peer_tick(library, name)
                if peer is None:
                    break
                ours_ms.append(float(np.median(measure(description, "daqp")["tick"])))
                theirs_ms.append(float(peer["tick_ms_median"]))  # type: ignore[arg-type]
            if not ours_ms:
                continue
            ratios = [a / b for a, b in zip(ours_ms, theirs_ms, strict=True)]
            print(
                f"  {name:6s} {library:6s} {_runs(theirs_ms)} ms median; footfall (DAQP) "
                f"{_runs(ours_ms)} ms; ratio {_runs(ratios, '.2f')}"
            )


if __name__ == "__main__":
    main()
