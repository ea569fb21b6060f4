"""The ``footfall`` command."""

from __future__ import annotations

import argparse
import contextlib
import os
import shlex
import sys
import tempfile
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from footfall import __version__
from footfall.errors import FootfallError, OutputError, ScenarioError

if TYPE_CHECKING:
    from footfall.scenarios.engine import Engine
    from footfall.sim.video import VideoSettings


def _print_metrics(metrics: Mapping[str, object], indent: str = "  ") -> None:
    for key, value in metrics.items():
        if key in ("per_step", "provenance"):
            continue  # a table, and how the run was made: in metrics.json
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
    from footfall.api import load, run
    from footfall.progress import RunProgress
    from footfall.scenarios.experiment import RunOptions

    loaded = load(args.scenario, args.robot, duration=args.duration)
    scenario = loaded.experiment
    if not scenario.takes_robot and (args.solver or args.viewer):
        raise ScenarioError(
            f"--solver and --viewer are for whole-body scenarios; {scenario.name} is a "
            f"{scenario.kind} one"
        )
    if args.solver:
        from footfall.wbc import get_solver

        get_solver(args.solver)  # an unknown name fails here, by name, not after the header
    out_dir = writable_folder(Path(args.out or f"out/{scenario.label}"), "--out")
    video = not args.no_video and scenario.takes_robot
    settings = _video_settings(args) if video else None
    print(f"footfall simulate {scenario.name}: {scenario.description}")
    print(f"  {scenario.summary()}", flush=True)
    progress = None if args.quiet else RunProgress(scenario.duration)
    options = RunOptions(
        progress=progress,
        viewer=args.viewer,
        solver=args.solver,
    )
    result = run(loaded, options, shlex.join(["footfall", *sys.argv[1:]]))
    if progress is not None:
        progress.done()
    written = result.save(out_dir, plots=not args.no_plots)
    if settings is not None:  # drawn from the log, as replay does
        written += _video(result.log, out_dir / f"{scenario.name}.mp4", settings, args.quiet)
    metrics = result.metrics
    _print_metrics(metrics)
    if isinstance(metrics.get("per_step"), dict):
        _print_steps(metrics["per_step"])
    for path in written:
        print(f"  wrote {path}")
    return 0


def _video_settings(args: argparse.Namespace) -> VideoSettings:
    """Return the command's camera options as video settings (checked before any run)."""
    from footfall.sim.video import VideoSettings, parse_resolution

    width, height = parse_resolution(args.resolution)
    return VideoSettings(args.camera, width, height, args.fps, args.video_quality)


def _video(
    log: Mapping[str, Any], path: Path, settings: VideoSettings, quiet: bool = False
) -> list[Path]:
    """Render a whole-body run's video from its log with the command's camera options."""
    from footfall.progress import RunProgress
    from footfall.sim.replay import WORLD_KEY, render_video

    if WORLD_KEY not in log:  # lost at the first tick: nothing to show
        return []
    progress = None if quiet else RunProgress(float(log["time"][-1]), action="rendering video")
    video = render_video(log, path, settings, progress)
    if progress is not None and video is not None:
        progress.done()
    return [] if video is None else [video]


def writable_folder(folder: Path, option: str) -> Path:
    """Return ``folder`` after checking that the outputs can be written into it.

    A probe file is written and removed, and the folders made for it are removed again:
    an error later leaves nothing behind.

    Raises
    ------
    OutputError
        A file stands where the folder or one above it would be, or the folder cannot be
        made or written to; the message names ``option``.
    """
    made = [parent for parent in (folder, *folder.parents) if not parent.exists()]
    try:
        folder.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=folder):
            pass
    except OSError as error:
        raise OutputError(
            f"{option} {folder}: cannot write there ({error.strerror or error}); give a folder "
            "that exists or can be made, and that you may write to"
        ) from None
    finally:
        for parent in made:  # innermost first
            with contextlib.suppress(OSError):
                parent.rmdir()
    return folder


def _replay(args: argparse.Namespace) -> int:
    from footfall.sim.replay import load_log, plot_joints, view

    out_dir = Path(args.out_dir)
    log = load_log(out_dir)
    settings = None if args.viewer else _video_settings(args)
    output = Path(args.output or out_dir / "replay.mp4")
    if not (args.no_plots and args.viewer):
        writable_folder(out_dir if settings is None else output.parent, "--output")
    print(f"footfall replay {out_dir}: {log['time'][-1]:.3f} s logged", flush=True)
    written = [] if args.no_plots else plot_joints(log, out_dir)
    if settings is None:
        view(log, args.speed)
    else:
        written += _video(log, output, settings)
    for path in written:
        print(f"  wrote {path}")
    return 0


def _add_video_options(sub: argparse.ArgumentParser) -> None:
    from footfall.sim.video import CAMERAS, QUALITIES

    sub.add_argument(
        "--camera",
        choices=sorted(CAMERAS),
        default="follow",
        help="video view (default: %(default)s)",
    )
    sub.add_argument(
        "--resolution",
        default="640x480",
        help="video frame size WxH [pixels] (default: %(default)s)",
    )
    sub.add_argument(
        "--fps",
        type=float,
        default=30.0,
        help="video frames per simulated second (default: %(default)s)",
    )
    sub.add_argument(
        "--video-quality",
        choices=QUALITIES,
        default="auto",
        help="video shadows, reflections and antialiasing: full, fast (none) or auto (fast "
        "where OpenGL draws in software, without a GPU; default)",
    )


def _push_envelope(args: argparse.Namespace) -> int:
    from footfall.scenarios.engine import open_engine

    with open_engine(args.workers, args.scheduler) as engine:  # one for every variant
        return _envelope_on(engine, args)


def _envelope_on(engine: Engine, args: argparse.Namespace) -> int:
    from footfall.report import plot_push_envelope, write_metrics
    from footfall.scenarios.bisection import EnvelopeEntry, check_bounds
    from footfall.scenarios.experiment import PerturbedExperiment
    from footfall.scenarios.push_envelope import (
        PHASES,
        check_directions,
        directions,
        horizontal_directions,
        push_envelope,
    )
    from footfall.scenarios.registry import load_scenario

    if args.scenario is None and args.robot is None:
        raise ScenarioError("push-envelope needs a scenario or --robot (alone: standing)")
    scenario = load_scenario(args.scenario or STANDING_SCENARIO, args.robot)
    if not isinstance(scenario, PerturbedExperiment):
        raise ScenarioError(f"{scenario.name} is a {scenario.kind} scenario, which takes no pushes")
    phases = None
    if args.phases:
        phases = tuple(PHASES) if args.phases == "all" else tuple(args.phases.split(","))
    moments = scenario.push_moments(args.step, phases)
    chosen = scenario.push_directions
    if args.directions:
        chosen = (
            horizontal_directions()
            if args.directions == "horizontal"
            else tuple(args.directions.split(","))
        )
    check_directions(chosen)
    max_speed = args.max_speed or scenario.max_push_speed
    check_bounds(max_speed, args.iterations)
    mass = scenario.mass
    out_dir = writable_folder(Path(args.out or f"out/{scenario.label}-push-envelope"), "--out")
    variants = scenario.envelope_variants()
    clean = scenario.perturbed((), scenario.duration)  # what each trial adds its push to
    print(
        f"footfall push-envelope {scenario.name}: {clean.summary()}; pushes bisected up to "
        f"{max_speed:.3g} m/s ({mass * max_speed:.0f} N·s) in {args.iterations} steps"
        f"{', ' + ' and '.join(variants) if len(variants) > 1 else ''}, on "
        f"{engine.description} ...",
        flush=True,
    )
    print(f"  {'variant':24s} {'direction':14s} {'phase':9s} {'Δv survived':>12s} {'impulse':>9s}")
    table: dict[str, dict[str, float]] = {}
    plots = []
    start = time.perf_counter()
    for label, variant in variants.items():

        def report(e: EnvelopeEntry, label: str = label) -> None:  # as each bisection ends
            more = "+" if e.failed == float("inf") else ""
            print(
                f"  {label:24s} {e.direction:14s} {e.phase:9s} {e.survived:9.3f}{more:1s} m/s "
                f"{mass * e.survived:6.1f} N·s  ({time.perf_counter() - start:.0f} s)",
                flush=True,
            )

        found = push_envelope(
            variant,
            moments,
            max_speed,
            args.iterations,
            3.0,
            chosen,
            engine=engine,
            finished=report,
        )
        for e in found:
            row = table.setdefault(f"{e.direction}/{e.phase}", {})
            prefix = f"{label}_" if label else ""
            row[f"{prefix}survived_mps"] = e.survived
            row[f"{prefix}impulse_ns"] = mass * e.survived
        title = f"{scenario.label}, {label.replace('_', ' ')}" if label else scenario.label
        plots.append(plot_push_envelope(found, directions(), tuple(moments), title, out_dir, label))
    for path in (write_metrics(table, out_dir), *plots):
        print(f"  wrote {path}")
    return 0


def _sweep(args: argparse.Namespace) -> int:
    from footfall.scenarios.engine import open_engine
    from footfall.scenarios.sweep import CaseResult, load_sweep, run_sweep

    sweep = load_sweep(args.file)  # every case loaded, and refused by name, before any runs
    metric = args.metric or sweep.metric
    out_dir = writable_folder(Path(args.out or f"out/{sweep.name}"), "--out")
    width = len(str(len(sweep.cases)))

    def report(case: CaseResult, done: int, total: int) -> None:
        print(
            f"  [{done:{width}d}/{total}] case {case.case.index:{width}d} {case.case.label}: "
            f"{case.summary(metric)} ({case.wall_s:.1f} s)",
            flush=True,
        )

    with open_engine(args.workers, args.scheduler) as engine:
        print(
            f"footfall sweep {sweep.name}" + (f": {sweep.description}" if sweep.description else "")
        )
        print(f"  {len(sweep.cases)} cases of {sweep.scenario} on {engine.description}", flush=True)
        result = run_sweep(sweep, engine, report)
    written = result.write(out_dir)
    if not args.no_plots:
        written.append(result.plot(out_dir, args.metric))
    for path in written:
        print(f"  wrote {path}")
    return 0


STANDING_SCENARIO = "stand-push"
"""The scenario whose standing robot ``push-envelope --robot NAME`` pushes."""


def _max_down_force(args: argparse.Namespace) -> int:
    from footfall.report import write_metrics
    from footfall.scenarios.max_down_force import max_down_force
    from footfall.scenarios.running import RunningScenario

    scenario = RunningScenario.from_file(args.scenario)
    if args.stance_time is not None:
        from dataclasses import replace

        first = scenario.variants[0]
        parameters = replace(first.parameters, stance_time=args.stance_time)
        scenario = replace(scenario, variants=(replace(first, parameters=parameters),))
    mass = scenario.variants[0].parameters.mass
    out_dir = writable_folder(Path(args.out or f"out/{scenario.name}-max-down-force"), "--out")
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
    out_dir = writable_folder(Path(args.out), "--out")
    print(
        f"footfall orientation: tracking on SO(3), {scenario.duration:g} s at "
        f"{1.0 / scenario.dt:g} Hz, start {scenario.initial_error_deg:g}° off the plan",
        flush=True,
    )
    result = run_orientation_tracking(scenario)
    written = [write_metrics(result.metrics, out_dir), write_orientation_log(result, out_dir)]
    if not args.no_plots:
        written.append(plot_orientation(result, out_dir))
    _print_metrics(dict(result.metrics))
    for path in written:
        print(f"  wrote {path}")
    return 0


class _HelpFormatter(argparse.ArgumentDefaultsHelpFormatter):
    """Show each option's default, except where there is none or its help says it."""

    def _get_help_string(self, action: argparse.Action) -> str | None:
        text = action.help or ""
        if action.default in (None, False, argparse.SUPPRESS) or "default" in text:
            return text
        return super()._get_help_string(action)


class _Parser(argparse.ArgumentParser):
    """An argument parser whose help shows the defaults; its subcommands' parsers too."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        kwargs.setdefault("formatter_class", _HelpFormatter)
        super().__init__(*args, **kwargs)


def build_parser() -> argparse.ArgumentParser:
    """Return the argument parser of the ``footfall`` command (help shows the defaults)."""
    parser = _Parser(
        prog="footfall",
        description="Humanoid walking and running after Englsberger (TUM 2016).",
    )
    parser.add_argument("--version", action="version", version=f"footfall {__version__}")
    commands = parser.add_subparsers(dest="command", required=True)

    def add_simulate(name: str, help_text: str) -> argparse.ArgumentParser:
        sub = commands.add_parser(name, help=help_text)
        sub.add_argument(
            "--out",
            help="output folder (default: out/<scenario>, whole body out/<scenario>-<robot>)",
        )
        sub.add_argument("--duration", type=float, help="simulated time [s] (default: the plan's)")
        sub.add_argument("--no-plots", action="store_true", help="skip the figures")
        sub.add_argument("--quiet", action="store_true", help="no progress output")
        sub.add_argument(
            "--robot",
            help="whole-body: a built-in robot (footfall robots) or a description file's path "
            "(default: the scenario's)",
        )
        sub.add_argument(
            "--viewer", action="store_true", help="whole-body: MuJoCo's interactive viewer"
        )
        sub.add_argument("--no-video", action="store_true", help="whole-body: no video")
        _add_video_options(sub)
        sub.add_argument(
            "--solver",
            help="whole-body: QP backend: daqp, proxqp or qpsolvers:NAME (default: the "
            "scenario's [wbc] solver, else daqp)",
        )
        sub.set_defaults(handler=_simulate)
        return sub

    simulate = add_simulate("simulate", "run a scenario of any kind: built-in name or TOML file")
    simulate.add_argument("scenario", help="built-in name (e.g. crater) or path to a .toml file")
    demo = add_simulate("demo", "the main job: Talos walks 19 steps in MuJoCo (scenario 'walk')")
    demo.set_defaults(scenario="walk")
    envelope = commands.add_parser(
        "push-envelope", help="largest push survived per direction and step phase"
    )
    envelope.add_argument(
        "scenario", nargs="?", help="walking or standing scenario: name or .toml file"
    )
    envelope.add_argument(
        "--robot",
        help="whole-body: built-in robot or description file; alone: standing (stand-push)",
    )
    envelope.add_argument(
        "--out", help="output folder (default: out/<scenario>[-<robot>]-push-envelope)"
    )
    envelope.add_argument(
        "--step",
        type=int,
        help="walking: footstep whose stance is pushed, 0 first (default: the middle one)",
    )
    envelope.add_argument(
        "--max-speed",
        type=float,
        help="bisection bound [m/s] (default: the scenario's; 3 point mass, 1 whole body)",
    )
    envelope.add_argument("--iterations", type=int, default=6, help="bisection steps")
    envelope.add_argument(
        "--directions",
        help="comma-separated subset, e.g. left,forward, or horizontal for the eight compass "
        "directions (default: whole body forward, back, left, right; point mass all ten)",
    )
    envelope.add_argument(
        "--phases",
        help="walking: comma-separated subset of double-support,early-single,mid-single,"
        "late-single,pre-touchdown, or all (default: whole body mid-single, point mass all)",
    )
    envelope.add_argument("--workers", type=int, help="processes (default: all cores)")
    envelope.add_argument(
        "--scheduler", help="a Dask scheduler's address (tcp://host:8786) to run on, not --workers"
    )
    envelope.set_defaults(handler=_push_envelope)
    sweep = commands.add_parser(
        "sweep", help="run a scenario over a grid or list of overrides: one table, one figure"
    )
    sweep.add_argument("file", help="sweep file (.toml) or a built-in one (e.g. dcm-gain)")
    sweep.add_argument("--out", help="output folder (default: out/<sweep name>)")
    sweep.add_argument("--workers", type=int, help="processes (default: all cores; 1: serial)")
    sweep.add_argument(
        "--scheduler", help="a Dask scheduler's address (tcp://host:8786) to run on, not --workers"
    )
    sweep.add_argument("--metric", help="metric the figure plots (default: the sweep file's)")
    sweep.add_argument("--no-plots", action="store_true", help="skip the figure")
    sweep.set_defaults(handler=_sweep)
    down = commands.add_parser(
        "max-down-force", help="largest permanent downward force a runner withstands"
    )
    down.add_argument("scenario", nargs="?", default="run-perturbed", help="running scenario")
    down.add_argument("--upper", type=float, default=2000.0, help="bisection bound [N]")
    down.add_argument("--iterations", type=int, default=8, help="bisection steps")
    down.add_argument(
        "--stance-time", type=float, help="stance time T_s [s] (default: the scenario's)"
    )
    down.add_argument("--out", help="output folder (default: out/<scenario>-max-down-force)")
    down.set_defaults(handler=_max_down_force)
    listing = commands.add_parser(
        "scenarios", help="list the built-in scenarios, or print one's TOML to copy and edit"
    )
    listing.add_argument(
        "--show", metavar="NAME", help="print the built-in scenario NAME's TOML file"
    )
    listing.set_defaults(handler=_list)
    robots = commands.add_parser(
        "robots", help="list the built-in robots (--robot takes these or a description file)"
    )
    robots.set_defaults(handler=_robots)
    orientation = commands.add_parser(
        "orientation", help="the chapter-3 toolbox: quaternion tracking on SO(3)"
    )
    orientation.add_argument("--out", default="out/orientation", help="output folder")
    orientation.add_argument("--duration", type=float, default=8.0, help="simulated time [s]")
    orientation.add_argument("--no-plots", action="store_true", help="skip the figures")
    orientation.set_defaults(handler=_orientation)
    replay = commands.add_parser(
        "replay", help="a whole-body run again from its log: video, viewer, joint plots"
    )
    replay.add_argument("out_dir", help="the run's output folder (holding log.npz)")
    replay.add_argument("--viewer", action="store_true", help="MuJoCo's viewer instead of video")
    replay.add_argument(
        "--speed", type=float, default=1.0, help="viewer: × real time (default: %(default)s)"
    )
    replay.add_argument("--output", help="video file (default: OUT_DIR/replay.mp4)")
    replay.add_argument("--no-plots", action="store_true", help="skip the joint plots")
    _add_video_options(replay)
    replay.set_defaults(handler=_replay)
    return parser


def _list(args: argparse.Namespace) -> int:
    from footfall.scenarios.common import builtin_scenario_text, builtin_scenarios
    from footfall.scenarios.registry import load_scenario

    if args.show:
        print(builtin_scenario_text(args.show), end="")
        return 0
    for name in builtin_scenarios():
        scenario = load_scenario(name)
        print(f"  {name:18s} {scenario.kind:16s} {scenario.description}")
    return 0


def _robots(args: argparse.Namespace) -> int:
    from footfall.robot import robot_summaries

    header = (
        f"{'name':8s} {'mass':>9s}  {'sole l × w':15s}  URDF (below example-robot-data's robots/)"
    )
    print(f"  {header}")
    for summary in robot_summaries():
        print(f"  {summary}")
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
