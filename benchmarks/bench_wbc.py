"""Whole-body control tick of Talos and G1, split into its parts, per QP backend.

Prints, for each robot, the median and 99th percentile [ms] of one control tick: the model
update (Pinocchio: M, h, Jacobians, drifts, CoM, centroidal matrix), the task assembly
(contact maps, input dynamics, tasks, QP matrices) and the QP solve, for DAQP and ProxQP.
The state is the robot standing in MuJoCo, the tick the one the balance scenarios run.
Then the whole walking tick (model update, DCM control, swing, QP) over 3 s of the ``walk``
scenario, beside the spread of one standing tick repeated on a frozen state (the machine's
own jitter, against which to read the walking tick's 99th percentile), the running tick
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
from pathlib import Path

import numpy as np

from footfall._typing import FloatArray
from footfall.robot import G1, TALOS, RobotDescription, RobotModel, get_robot
from footfall.scenarios.whole_body_run import WholeBodyRunScenario
from footfall.scenarios.whole_body_walk import WholeBodyWalkScenario
from footfall.sim.mujoco_sim import MujocoRobot
from footfall.wbc import hold_standing, standard_controller

TICKS = 300


def measure(description: RobotDescription, backend: str) -> dict[str, np.ndarray]:
    robot = RobotModel(description)
    sim = MujocoRobot(description, robot)
    wbc = standard_controller(robot, solver=backend)
    controller, solver = wbc.controller, wbc.controller.solver
    robot.update(*sim.state())
    contacts = hold_standing(wbc)
    parts: dict[str, list[float]] = {"update": [], "assembly": [], "qp": [], "tick": []}
    for _ in range(TICKS):
        q, v = sim.state()
        t0 = time.perf_counter()
        robot.update(q, v)
        t1 = time.perf_counter()
        problem = controller.build(contacts).problem
        t2 = time.perf_counter()
        solution = solver.solve(problem)
        t3 = time.perf_counter()
        parts["update"].append(t1 - t0)
        parts["assembly"].append(t2 - t1)
        parts["qp"].append(t3 - t2)
        parts["tick"].append(t3 - t0)
        if solution.u is None:  # counted; the simulation waits for the next solve
            parts.setdefault("failed", []).append(1.0)
            continue
        sim.step(solution.u[: robot.nv - 6])
    return {name: 1e3 * np.array(values) for name, values in parts.items()}


WALK_TICKS = 3000


def measure_walking(robot_name: str) -> FloatArray:
    """Return the walking tick times [ms]: DCM control, swing, QP, over 3 s of ``walk``."""
    scenario = WholeBodyWalkScenario.from_file("walk", robot_name)
    description = get_robot(robot_name)
    robot = RobotModel(description)
    sim = MujocoRobot(description, robot, scenario.terrain)
    robot.update(*sim.state())
    walker = scenario.embedding(robot, scenario.settings.solver)
    ticks = []
    force = None
    for _ in range(WALK_TICKS):
        q, v = sim.state()
        start = time.perf_counter()
        robot.update(q, v)
        tick = walker.update(sim.time, force)
        ticks.append(time.perf_counter() - start)
        sim.step(tick.result.torques)
        force = sim.ground_reaction_force()
    return 1e3 * np.array(ticks)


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


def measure_frozen(description: RobotDescription) -> FloatArray:
    """Return the times [ms] of one standing tick repeated on a frozen state.

    The work is identical every time, so the spread is the machine's alone (scheduling,
    caches, frequency): the yardstick for the walking tick's 99th percentile.
    """
    robot = RobotModel(description)
    q, v = MujocoRobot(description, robot).state()
    robot.update(q, v)
    wbc = standard_controller(robot)
    contacts = hold_standing(wbc)
    wbc.controller.solve(contacts)  # the first, cold QP solve is not timed
    ticks = []
    for _ in range(WALK_TICKS):
        start = time.perf_counter()
        robot.update(q, v)
        wbc.controller.solve(contacts)
        ticks.append(time.perf_counter() - start)
    return 1e3 * np.array(ticks)


PEERS = Path(__file__).parent / "peers"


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
    ours: dict[str, float] = {}
    for description in (TALOS, G1):
        for backend in ("daqp", "proxqp"):
            parts = measure(description, backend)
            failed = len(parts.pop("failed", []))
            cells = " ".join(
                f"{np.median(v):7.3f} / {np.percentile(v, 99):6.3f}" for v in parts.values()
            )
            print(f"{description.name:6s} {backend:8s} {cells}  {failed:4d}")
            if backend == "daqp":
                ours[description.name] = float(np.median(parts["tick"]))
    print("\nWalking (scenario 'walk', 3 s): model update, DCM control, swing, QP, per tick:")
    for description in (TALOS, G1):
        ticks = measure_walking(description.name)
        frozen = measure_frozen(description)
        print(
            f"  {description.name:6s} {np.median(ticks):7.3f} ms median, "
            f"{np.percentile(ticks, 99):7.3f} ms p99 (p99/median {_spread(ticks):4.2f}); "
            f"one standing tick repeated on a frozen state: p99/median {_spread(frozen):4.2f}"
        )
    print(f"\nRunning (scenario 'run', {RUN_TIME:g} s after a two-step walk): BID, swing, QP:")
    for description in (TALOS, G1):
        ticks = measure_running(description.name)
        print(
            f"  {description.name:6s} {np.median(ticks):7.3f} ms median, "
            f"{np.percentile(ticks, 99):7.3f} ms p99 over {ticks.size} ticks"
        )
    print("\nPeers on the same robot, standing on both feet (benchmarks/peers/README.md):")
    for name, tick in ours.items():
        for library in ("tsid", "placo"):
            peer = peer_tick(library, name)
            if peer is None:
                continue
            theirs = float(peer["tick_ms_median"])  # type: ignore[arg-type]
            print(
                f"  {name:6s} {library:6s} {theirs:7.3f} ms median; footfall (DAQP) "
                f"{tick:7.3f} ms = {tick / theirs:5.2f} × theirs"
            )


if __name__ == "__main__":
    main()
