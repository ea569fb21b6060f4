"""The ``footfall`` command."""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from footfall import __version__
from footfall.errors import FootfallError, ScenarioError

if TYPE_CHECKING:  # numpy must not load before main() sets the BLAS threads
    from footfall.scenarios.push_envelope import EnvelopeEntry, Walk


def _progress(fraction: float) -> None:
    print(f"\r  simulating ... {100 * fraction:3.0f} %", end="", flush=True)


def _print_metrics(metrics: Mapping[str, object], indent: str = "  ") -> None:
    for key, value in metrics.items():
        if key == "per_step":
            continue  # a table: in metrics.json and the gait plot
        if isinstance(value, dict):
            print(f"{indent}{key}:")
            _print_metrics(value, indent + "  ")
            continue
        if value is None:
            shown = "n/a"
        elif isinstance(value, float):
            shown = f"{value:.6g}"
        elif isinstance(value, list):
            shown = "[" + ", ".join(f"{v:.4g}" for v in value) + "]"
        else:
            shown = str(value)
        print(f"{indent}{key:40s} {shown}")


def _print_steps(steps: dict[str, list[float]]) -> None:
    print("  step  t_TD [s]  T_s [s]  T_f [s]  apex [m]  Δz_TD [m]  leg [m]")
    rows = zip(
        *(
            steps[k]
            for k in (
                "touchdown_time_s",
                "stance_time_s",
                "flight_time_s",
                "apex_height_m",
                "touchdown_height_m",
                "touchdown_leg_m",
            )
        ),
        strict=True,
    )
    for i, (t, ts, tf, apex, td, leg) in enumerate(rows):
        print(f"  {i:4d}  {t:8.3f}  {ts:7.3f}  {tf:7.3f}  {apex:8.3f}  {td:9.3f}  {leg:7.3f}")


def _simulate(args: argparse.Namespace) -> int:
    from dataclasses import replace

    from footfall.report import (
        plot_balance,
        plot_running,
        plot_transition,
        plot_walking,
        write_log,
        write_metrics,
    )
    from footfall.scenarios.catalog import load_scenario
    from footfall.scenarios.running import RunningScenario, run_running_scenario
    from footfall.scenarios.stand_push import BalanceScenario, run_balance_scenario
    from footfall.scenarios.transition import TransitionScenario, run_transition_scenario
    from footfall.scenarios.walking import run_walking_scenario
    from footfall.scenarios.whole_body import WholeBodyWalkScenario, run_whole_body_walk

    metrics: dict[str, Any]
    scenario = load_scenario(args.scenario, args.robot)
    if args.duration is not None:
        scenario = replace(scenario, duration=args.duration)
    print(f"footfall simulate {scenario.name}: {scenario.description}")
    progress = None if args.quiet else _progress
    out_dir = Path(args.out or f"out/{scenario.name}")
    if isinstance(scenario, BalanceScenario):
        print(f"  {scenario.robot} in MuJoCo, {scenario.duration:g} s at 1000 Hz", flush=True)
        balance = run_balance_scenario(scenario)
        metrics = dict(balance.metrics)
        series = {
            "time": balance.time,
            "com": balance.com,
            "com_reference": balance.com_reference,
            "sole_heights": balance.sole_heights,
            "joint_positions": balance.joint_positions,
        }
        plots = [] if args.no_plots else [plot_balance(balance, scenario.name, out_dir)]
    elif isinstance(scenario, WholeBodyWalkScenario):
        print(
            f"  {scenario.robot} in MuJoCo: {len(scenario.footsteps) - 2} steps, "
            f"{scenario.duration:g} s at 1000 Hz, {len(scenario.perturbations)} perturbation(s)",
            flush=True,
        )
        video = None if args.no_video else out_dir / "walk.mp4"
        walk = run_whole_body_walk(scenario, progress, args.viewer, video)
        metrics, series = dict(walk.metrics), walk.log
        plots = [] if args.no_plots else plot_walking(walk, out_dir)
    elif isinstance(scenario, TransitionScenario):
        print(f"  walk, run, walk: {scenario.duration:g} s at 1000 Hz", flush=True)
        series, metrics = run_transition_scenario(scenario, progress)
        plots = [] if args.no_plots else [plot_transition(series, scenario.name, out_dir)]
    elif isinstance(scenario, RunningScenario):
        print(
            f"  {len(scenario.variants)} run(s) of {scenario.duration:g} s at "
            f"{1.0 / scenario.dt:g} Hz",
            flush=True,
        )
        running = run_running_scenario(scenario, progress)
        metrics = running.metrics
        series = {f"{r.variant.name}__{k}": v for r in running.runs for k, v in r.log.items()}
        plots = [] if args.no_plots else plot_running(running, out_dir)
    else:
        print(
            f"  {len(scenario.footsteps) - 1} steps, {scenario.duration:g} s at "
            f"{1.0 / scenario.dt:g} Hz, {len(scenario.perturbations)} perturbation(s)",
            flush=True,
        )
        walking = run_walking_scenario(scenario, progress)
        metrics, series = dict(walking.metrics), walking.log
        plots = [] if args.no_plots else plot_walking(walking, out_dir)
    if not args.quiet:
        print("\r  simulating ... done  ")
    written = [write_metrics(metrics, out_dir), write_log(series, out_dir), *plots]
    _print_metrics(metrics)
    if isinstance(metrics.get("per_step"), dict):
        _print_steps(metrics["per_step"])
    for path in written:
        print(f"  wrote {path}")
    return 0


def _standing_envelope(args: argparse.Namespace) -> int:
    from footfall.report import write_metrics
    from footfall.robot import RobotModel, get_robot
    from footfall.scenarios.stand_push import DIRECTIONS, standing_push_envelope

    description = get_robot(args.robot)
    mass = RobotModel(description).total_mass
    directions = args.directions.split(",") if args.directions else list(DIRECTIONS)
    print(
        f"footfall push-envelope --robot {args.robot}: standing, impulses on the pelvis, "
        f"{args.iterations} bisection steps per direction"
    )
    limits = []
    for direction in directions:  # one at a time, printed as it is found
        (limit,) = standing_push_envelope(
            description, iterations=args.iterations, directions=(direction,)
        )
        limits.append(limit)
        more = "+" if limit.failed == float("inf") else ""
        speed = limit.survived / mass
        print(
            f"  {limit.direction:10s} {limit.survived:7.1f}{more} N·s  ({speed:.2f} m/s), "
            f"falls at {limit.failed:.1f} N·s",
            flush=True,
        )
    out_dir = Path(args.out or f"out/{args.robot}-standing-push-envelope")
    path = write_metrics({lim.direction: {"impulse_ns": lim.survived} for lim in limits}, out_dir)
    print(f"  wrote {path}")
    return 0


def _bisected_envelope(
    args: argparse.Namespace,
    scenario: Walk,
    directions: tuple[str, ...] | None,
    phases: tuple[str, ...] | None,
    max_speed: float,
) -> list[EnvelopeEntry]:
    """Run :func:`push_envelope` on ``scenario`` with the command line's settings."""
    from footfall.scenarios.push_envelope import push_envelope

    return push_envelope(
        scenario,
        step=args.step,
        max_speed=max_speed,
        iterations=args.iterations,
        selected_directions=directions,
        selected_phases=phases,
        workers=args.workers,
    )


def _whole_body_envelope(args: argparse.Namespace) -> int:
    from dataclasses import replace

    from footfall.report import write_metrics
    from footfall.scenarios.whole_body import load_whole_body_scenario
    from footfall.walking import StepAdjustment

    scenario = load_whole_body_scenario(args.scenario, args.robot)
    directions = tuple(args.directions.split(",")) if args.directions else WHOLE_BODY_DIRECTIONS
    phases = tuple(args.phases.split(",")) if args.phases else ("mid",)
    max_speed = args.max_speed or 1.0
    mass = scenario.parameters.mass
    print(
        f"footfall push-envelope {scenario.name} --robot {scenario.robot}: pushes on the "
        f"pelvis while walking, bisected up to {max_speed:g} m/s ({mass * max_speed:.0f} N·s) "
        f"in {args.iterations} steps, step adjustment on and off, on "
        f"{args.workers or 'all'} cores ...",
        flush=True,
    )
    table: dict[str, dict[str, float]] = {}
    for mode in (StepAdjustment.OFFSET, StepAdjustment.OFF):
        variant = replace(scenario, parameters=replace(scenario.parameters, step_adjustment=mode))
        entries = _bisected_envelope(args, variant, directions, phases, max_speed)
        label = "on" if mode is StepAdjustment.OFFSET else "off"
        for e in entries:
            more = "+" if e.failed == float("inf") else ""
            print(
                f"  step adjustment {label:3s} {e.direction:8s} {e.phase:5s} "
                f"{mass * e.survived:6.1f}{more:1s} N·s ({e.survived:.3f} m/s)",
                flush=True,
            )
            table.setdefault(f"{e.direction}/{e.phase}", {})[f"step_adjustment_{label}_ns"] = (
                mass * e.survived
            )
    out_dir = Path(args.out or f"out/{scenario.name}-{scenario.robot}-push-envelope")
    print(f"  wrote {write_metrics(table, out_dir)}")
    return 0


WHOLE_BODY_DIRECTIONS = ("forward", "back", "left", "right")
"""Push directions of the whole-body walking envelope (all ten with --directions)."""


def _push_envelope(args: argparse.Namespace) -> int:
    from footfall.report import plot_push_envelope, write_metrics
    from footfall.scenarios.catalog import scenario_kind
    from footfall.scenarios.walking import load_walking_scenario

    if args.scenario is None:
        if args.robot is None:
            raise ScenarioError("push-envelope needs a walking scenario or --robot")
        return _standing_envelope(args)
    if scenario_kind(args.scenario) == "whole-body-walk":
        return _whole_body_envelope(args)
    scenario = load_walking_scenario(args.scenario)
    directions = tuple(args.directions.split(",")) if args.directions else None
    phases = tuple(args.phases.split(",")) if args.phases else None
    max_speed = args.max_speed or 3.0
    print(
        f"footfall push-envelope {scenario.name}: bisecting pushes up to {max_speed:g} m/s "
        f"in {args.iterations} steps, on {args.workers or 'all'} cores ...",
        flush=True,
    )
    entries = _bisected_envelope(args, scenario, directions, phases, max_speed)
    mass = scenario.parameters.mass
    print(f"  {'direction':14s} {'phase':6s} {'survived Δv':>12s} {'impulse':>10s}")
    for e in entries:
        more = "+" if e.failed == float("inf") else ""
        print(
            f"  {e.direction:14s} {e.phase:6s} {e.survived:9.3f}{more:1s} m/s "
            f"{mass * e.survived:7.1f} N·s"
        )
    out_dir = Path(args.out or f"out/{scenario.name}-push-envelope")
    table = {
        f"{e.direction}/{e.phase}": {"survived_mps": e.survived, "impulse_ns": mass * e.survived}
        for e in entries
    }
    written = [write_metrics(table, out_dir), plot_push_envelope(entries, scenario.name, out_dir)]
    for path in written:
        print(f"  wrote {path}")
    return 0


def _max_down_force(args: argparse.Namespace) -> int:
    from footfall.report import write_metrics
    from footfall.scenarios.max_down_force import max_down_force
    from footfall.scenarios.running import load_running_scenario

    scenario = load_running_scenario(args.scenario)
    if args.stance_time is not None:
        from dataclasses import replace

        first = scenario.variants[0]
        parameters = replace(first.parameters, stance_time=args.stance_time)
        scenario = replace(scenario, variants=(replace(first, parameters=parameters),))
    mass = scenario.variants[0].parameters.mass
    print(
        f"footfall max-down-force {scenario.name}: bisecting a permanent downward force "
        f"up to {args.upper:g} N ({args.iterations} steps), T_s = "
        f"{scenario.variants[0].parameters.stance_time:g} s",
        flush=True,
    )

    def report(force: float, survived: bool) -> None:
        print(f"  {force:8.1f} N  {'survived' if survived else 'fell'}", flush=True)

    result = max_down_force(scenario, args.upper, args.iterations, progress=report)
    weight = mass * 9.81
    print(
        f"  largest force survived: {result.survived:.1f} N = {result.survived / weight:.2f} × "
        f"weight (thesis: 750 N = 1.5 × weight for 50 kg)"
    )
    out_dir = Path(args.out or f"out/{scenario.name}-max-down-force")
    path = write_metrics(
        {
            "max_down_force_n": result.survived,
            "first_failed_n": result.failed,
            "weight_ratio": result.survived / weight,
        },
        out_dir,
    )
    print(f"  wrote {path}")
    return 0


def _orientation(args: argparse.Namespace) -> int:
    from footfall.report import plot_orientation, write_metrics, write_orientation_log
    from footfall.scenarios import OrientationScenario, run_orientation_tracking

    scenario = OrientationScenario(duration=args.duration)
    print(
        f"footfall orientation: tracking on SO(3), {scenario.duration:g} s at "
        f"{1.0 / scenario.dt:g} Hz, start {scenario.initial_error_deg:g}° off the plan",
        flush=True,
    )
    result = run_orientation_tracking(scenario)
    out_dir = Path(args.out)
    written = [write_metrics(result.metrics, out_dir), write_orientation_log(result, out_dir)]
    if not args.no_plots:
        written.append(plot_orientation(result, out_dir))
    _print_metrics(dict(result.metrics))
    for path in written:
        print(f"  wrote {path}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    """Return the argument parser of the ``footfall`` command."""
    parser = argparse.ArgumentParser(
        prog="footfall",
        description="Humanoid walking and running after Englsberger (TUM 2016).",
    )
    parser.add_argument("--version", action="version", version=f"footfall {__version__}")
    commands = parser.add_subparsers(dest="command", required=True)

    def add_simulate(name: str, help_text: str) -> argparse.ArgumentParser:
        sub = commands.add_parser(name, help=help_text)
        sub.add_argument("--out", help="output folder (default: out/<scenario>)")
        sub.add_argument("--duration", type=float, help="simulated time [s] (default: the plan's)")
        sub.add_argument("--no-plots", action="store_true", help="skip the figures")
        sub.add_argument("--quiet", action="store_true", help="no progress output")
        sub.add_argument("--robot", help="robot of a whole-body scenario (talos, g1)")
        sub.add_argument(
            "--viewer", action="store_true", help="whole-body: MuJoCo's interactive viewer"
        )
        sub.add_argument("--no-video", action="store_true", help="whole-body: no video")
        sub.set_defaults(handler=_simulate)
        return sub

    simulate = add_simulate("simulate", "run a walking or running scenario: name or TOML file")
    simulate.add_argument("scenario", help="built-in name (e.g. crater) or path to a .toml file")
    demo = add_simulate("demo", "the main job: Talos walks 20 steps in MuJoCo (scenario 'walk')")
    demo.set_defaults(scenario="walk")
    envelope = commands.add_parser(
        "push-envelope", help="largest push survived per direction and step phase"
    )
    envelope.add_argument("scenario", nargs="?", help="walking scenario: name or .toml file")
    envelope.add_argument(
        "--robot", help="robot of a whole-body scenario; alone: the standing envelope"
    )
    envelope.add_argument("--out", help="output folder")
    envelope.add_argument("--step", type=int, help="footstep whose stance is pushed")
    envelope.add_argument(
        "--max-speed", type=float, help="bisection bound [m/s] (3 point mass, 1 whole body)"
    )
    envelope.add_argument("--iterations", type=int, default=6, help="bisection steps")
    envelope.add_argument("--directions", help="comma-separated subset, e.g. left,forward")
    envelope.add_argument("--phases", help="comma-separated subset of early,mid,late")
    envelope.add_argument("--workers", type=int, help="processes (default: all cores)")
    envelope.set_defaults(handler=_push_envelope)
    down = commands.add_parser(
        "max-down-force", help="largest permanent downward force a runner withstands"
    )
    down.add_argument("scenario", nargs="?", default="run-perturbed", help="running scenario")
    down.add_argument("--upper", type=float, default=2000.0, help="bisection bound [N]")
    down.add_argument("--iterations", type=int, default=8, help="bisection steps")
    down.add_argument("--stance-time", type=float, help="override T_s [s]")
    down.add_argument("--out", help="output folder")
    down.set_defaults(handler=_max_down_force)
    listing = commands.add_parser("scenarios", help="list the built-in scenarios")
    listing.set_defaults(handler=_list)
    orientation = commands.add_parser(
        "orientation", help="the chapter-3 toolbox: quaternion tracking on SO(3)"
    )
    orientation.add_argument("--out", default="out/orientation", help="output folder")
    orientation.add_argument("--duration", type=float, default=8.0, help="simulated time [s]")
    orientation.add_argument("--no-plots", action="store_true", help="skip the figures")
    orientation.set_defaults(handler=_orientation)
    return parser


def _list(args: argparse.Namespace) -> int:
    from footfall.scenarios.catalog import load_scenario, scenario_kind
    from footfall.scenarios.common import builtin_scenarios

    for name in builtin_scenarios():
        print(f"  {name:18s} {scenario_kind(name):16s} {load_scenario(name).description}")
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``footfall`` command; return its exit status."""
    # One BLAS thread unless the user says otherwise: the controllers' matrices are at most
    # ~100 × 100, where a second thread costs more than it gains (10× slower ticks seen on
    # two cores). Set before numpy loads; the handlers import it lazily.
    for variable in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(variable, "1")
    if not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        os.environ.setdefault("MUJOCO_GL", "egl")  # offscreen video without a screen
    args = build_parser().parse_args(argv)
    try:
        status: int = args.handler(args)
    except FootfallError as error:
        print(f"footfall: error: {error}", file=sys.stderr)
        return 2
    return status


if __name__ == "__main__":
    sys.exit(main())
