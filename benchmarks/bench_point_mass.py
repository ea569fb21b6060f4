"""Speed of the point-mass simulators: simulated time per CPU second (× real time).

Runs each built-in point-mass scenario (every variant, full duration, figures off) a few
times in this process and prints, per scenario, the simulated seconds, the least CPU time
of the repeats (``time.process_time``: the other processes on the machine do not count,
but a busy machine still slows a run down, hence the least) and their ratio, the factor by
which the simulation runs faster than real time on one core. A push envelope or a gain
study of hundreds of runs needs this to be large (the goal: 100×).

Usage: ``make bench`` (or ``python benchmarks/bench_point_mass.py [--repeats N] [NAME ...]``).
"""

from __future__ import annotations

import argparse
import time

from footfall.scenarios.registry import load_scenario

SCENARIOS = ("crater", "run-perturbed", "stepping-stones", "force-focus", "speed-ramp")
"""The scenarios of the 100× goal: walking over the crater and BID running."""


def cpu_seconds(name: str, repeats: int) -> tuple[float, float]:
    """Return the simulated time [s] of scenario ``name`` and its least CPU time [s]."""
    scenario = load_scenario(name)
    best, simulated = float("inf"), 0.0
    for _ in range(repeats):
        start = time.process_time()
        result = scenario.run()
        best = min(best, time.process_time() - start)
        simulated = sum(float(run.log["time"][-1]) for run in result.runs)
    return simulated, best


def main() -> None:
    """Print the table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("names", nargs="*", default=SCENARIOS, help="scenarios to time")
    parser.add_argument("--repeats", type=int, default=3, help="runs per scenario (the least)")
    args = parser.parse_args()
    print(f"{'scenario':18} {'simulated [s]':>14} {'CPU [s]':>9} {'x real time':>12}")
    for name in args.names:
        simulated, cpu = cpu_seconds(name, args.repeats)
        print(f"{name:18} {simulated:14.1f} {cpu:9.3f} {simulated / cpu:12.1f}", flush=True)


if __name__ == "__main__":
    main()
