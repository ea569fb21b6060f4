"""Speed of the point-mass simulators: simulated time per CPU second (× real time).

Runs each built-in point-mass scenario (every variant, full duration, figures off) a few
times in this process and prints, per scenario, the simulated seconds, the least CPU time
of the repeats (``time.process_time``: the other processes on the machine do not count,
but a busy machine still slows a run down, hence the least), the CPU time per 1 ms tick
(all run at 1 kHz) and the ratio of simulated to CPU time, the factor by which the
simulation runs faster than real time on one core. A push envelope or a gain study of
hundreds of runs needs this to be large (the goal: 100×, 10 µs per tick).

The loop and the walker's and runner's ticks between their events are compiled
(``footfall._core``); what is left in Python is planning at the events (phase changes,
touch-downs, take-offs). The last row, ``loop only``, is the loop under a controller
written in Python, one that has no compiled ticks and returns one fixed command every tick
(holding the weight over a foot below the CoM): the floor of such a controller.

Usage: ``make bench`` (or ``python benchmarks/bench_point_mass.py [--repeats N] [NAME ...]``).
"""

# ruff: noqa: E402 (the BLAS thread count must be set before numpy loads)
from __future__ import annotations

import os

for _variable in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS"):  # one core, set before numpy
    os.environ.setdefault(_variable, "1")

import argparse
import time
from collections.abc import Callable

import numpy as np

from footfall.centroidal import GRAVITY, CentroidalCommand, ComState
from footfall.footsteps import FlatTerrain
from footfall.scenarios.registry import load_scenario
from footfall.sim import simulate_point_mass

SCENARIOS = ("crater", "run-perturbed", "stepping-stones", "force-focus", "speed-ramp")
"""The scenarios of the 100× goal: walking over the crater and BID running."""

LOOP_ONLY = "loop only"
"""The row of the loop's floor (see the module docstring)."""

LOOP_DURATION = 10.0
"""Simulated time of the loop-only run [s]."""


def least_cpu_time(run: Callable[[], float], repeats: int) -> tuple[float, float]:
    """Return what ``run`` returns (the simulated time [s]) and its least CPU time [s]."""
    best, simulated = float("inf"), 0.0
    for _ in range(repeats):
        start = time.process_time()
        simulated = run()
        best = min(best, time.process_time() - start)
    return simulated, best


def scenario_run(name: str) -> Callable[[], float]:
    """Return a run of scenario ``name`` that returns its simulated time [s]."""
    scenario = load_scenario(name)

    def run() -> float:
        return sum(float(run.log["time"][-1]) for run in scenario.run().runs)

    return run


def loop_only() -> float:
    """Run the point-mass loop under one fixed command; return the simulated time [s]."""
    mass = 60.0  # [kg]
    command = CentroidalCommand(np.array([0.0, 0.0, mass * GRAVITY]), (0,), np.zeros((1, 3)), 0)
    start = ComState(np.array([0.0, 0.0, 0.8]), np.zeros(3))
    log = simulate_point_mass(lambda t, com, f: command, start, mass, FlatTerrain(), LOOP_DURATION)
    return float(log.time[-1])


def main() -> None:
    """Print the table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("names", nargs="*", default=SCENARIOS, help="scenarios to time")
    parser.add_argument("--repeats", type=int, default=5, help="runs per scenario (the least)")
    args = parser.parse_args()
    header = f"{'scenario':18} {'simulated [s]':>14} {'CPU [s]':>9} {'per tick [µs]':>14}"
    print(f"{header} {'x real time':>12}")
    runs = [(name, scenario_run(name)) for name in args.names] + [(LOOP_ONLY, loop_only)]
    for name, run in runs:
        simulated, cpu = least_cpu_time(run, args.repeats)
        per_tick = cpu / (simulated / 1e-3) * 1e6
        print(
            f"{name:18} {simulated:14.1f} {cpu:9.3f} {per_tick:14.1f} {simulated / cpu:12.1f}",
            flush=True,
        )


if __name__ == "__main__":
    main()
