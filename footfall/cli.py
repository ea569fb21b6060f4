"""The ``footfall`` command."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

from footfall import __version__
from footfall.errors import FootfallError


def _demo(args: argparse.Namespace) -> int:
    from footfall.report import plot_orientation, write_metrics, write_orientation_log
    from footfall.scenarios import OrientationScenario, run_orientation_tracking

    scenario = OrientationScenario(duration=args.duration)
    print(
        f"footfall demo: orientation tracking on SO(3), {scenario.duration:g} s at "
        f"{1.0 / scenario.dt:g} Hz, start {scenario.initial_error_deg:g}° off the plan",
        flush=True,
    )
    result = run_orientation_tracking(scenario)
    out_dir = Path(args.out)
    written = [write_metrics(result.metrics, out_dir), write_orientation_log(result, out_dir)]
    if not args.no_plots:
        written.append(plot_orientation(result, out_dir))
    for key, value in result.metrics.items():
        shown = "never" if value is None else f"{value:.6g}"
        print(f"  {key:40s} {shown}")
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
    demo = commands.add_parser(
        "demo",
        help="run the main demo (until walking lands: quaternion tracking on SO(3))",
    )
    demo.add_argument("--out", default="out/demo", help="output folder (default: out/demo)")
    demo.add_argument("--duration", type=float, default=8.0, help="simulated time [s]")
    demo.add_argument("--no-plots", action="store_true", help="skip the figures")
    demo.set_defaults(handler=_demo)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``footfall`` command; return its exit status."""
    args = build_parser().parse_args(argv)
    try:
        status: int = args.handler(args)
    except FootfallError as error:
        print(f"footfall: error: {error}", file=sys.stderr)
        return 2
    return status


if __name__ == "__main__":
    sys.exit(main())
