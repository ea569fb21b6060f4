"""The metrics glossary: every key a run's metrics hold, with its unit and meaning.

``footfall.METRICS[key]`` is a :class:`Metric`; ``docs/metrics.md`` is
:func:`glossary_markdown` (a test keeps it current and checks that every key a short run
of each kind produces is here). Keys carry their unit as a suffix (``_m``, ``_s``,
``_deg``, ``_n``, ``_mps``); a scenario with variants (running) holds one table of these
per variant, under the variant's name, and ``fell`` = any variant fell. Pure Python.
"""

from __future__ import annotations

from dataclasses import dataclass

WALKING = ("walking", "whole-body-walk")
WHOLE_BODY = ("whole-body-walk", "balance", "stand-reach", "whole-body-run")
STEPS_TEXT = (
    "steps landed, the closing one not counted (a step advances step_length along the plan; "
    "a plan of steps = N has N + 3 footsteps: two to stand on, N steps, one closing); "
    "running and transition: touchdowns"
)


@dataclass(frozen=True)
class Metric:
    """One metric key: its unit ("-" for none), meaning and the kinds that report it."""

    unit: str
    meaning: str
    kinds: tuple[str, ...]


METRICS: dict[str, Metric] = {
    "fell": Metric(
        "-",
        "whether the robot fell (CoM below its fall height, a leg overstretched, or "
        "MuJoCo diverged); with variants, whether any fell",
        ("walking", "running", "transition", *WHOLE_BODY),
    ),
    "fall_reason": Metric(
        "-", "why the point mass fell (None: it did not)", ("running", "transition")
    ),
    "duration_s": Metric(
        "s",
        "simulated time until the end or the fall",
        ("walking", "running", "transition", *WHOLE_BODY),
    ),
    "robot": Metric("-", "the robot's name", WHOLE_BODY),
    "video": Metric("-", "path of the recorded MP4, where one was recorded", WHOLE_BODY),
    "steps_taken": Metric("-", STEPS_TEXT, (*WALKING, "running", "transition")),
    "speed_mps": Metric(
        "m/s",
        "the CoM's net horizontal displacement over the middle half of the walk, per time; "
        "whole-body-run: over the steady window, from the first joystick knot at the top "
        "speed to the last (0: the run did not get there)",
        ("whole-body-walk", "whole-body-run"),
    ),
    "dcm_error_rms_m": Metric(
        "m",
        "RMS of |ξ − ξ_target|, the true DCM (5.20) against its reference (leaning "
        "included); None in running (no DCM)",
        (*WALKING, "running"),
    ),
    "dcm_error_max_m": Metric("m", "largest |ξ − ξ_target|", (*WALKING, "running")),
    "foothold_error_max_m": Metric(
        "m",
        "largest distance of a foothold from its plan: point mass where the foot was "
        "placed, whole body where the sole landed (step adjustment counts as error); "
        "running: horizontal, from the reference's foothold",
        (*WALKING, "running"),
    ),
    "foothold_error_rms_m": Metric(
        "m",
        "RMS of those foothold distances; whole-body-run: of the horizontal distances of "
        "each landed point foot (the ankle) from its BID target at the touch-down",
        (*WALKING, "running", "whole-body-run"),
    ),
    "landing_error_max_m": Metric(
        "m",
        "largest distance of a landed sole from the foothold the controller aimed at "
        "(after step adjustment)",
        ("whole-body-walk",),
    ),
    "foothold_adjustment_max_m": Metric(
        "m", "largest step adjustment: aimed-at foothold against the plan", ("whole-body-walk",)
    ),
    "recovery_steps": Metric(
        "-",
        "steps after the last perturbation until every later foothold is within 2 cm of "
        "its plan (0: none off; None: still off at the end, or fell)",
        (*WALKING, "running"),
    ),
    "stance_slip_max_m": Metric(
        "m",
        "how far a standing sole slid horizontally while it stood, at most",
        ("whole-body-walk",),
    ),
    "stance_twist_max_deg": Metric(
        "deg",
        "how far a standing sole turned about z while it stood, at most",
        ("whole-body-walk",),
    ),
    "max_torque_ratio": Metric(
        "-", "largest |τ| / τ_max over joints and ticks (1: some joint at its limit)", WHOLE_BODY
    ),
    "max_upper_body_torque_ratio": Metric(
        "-",
        "largest |τ| / τ_max over the arms, waist and head (the joints not in a leg)",
        ("whole-body-walk",),
    ),
    "upper_body_torque_limited_share": Metric(
        "-",
        "share of ticks with an arm, waist or head joint at its torque limit (|τ| ≥ 0.99 τ_max)",
        ("whole-body-walk",),
    ),
    "qp_failures": Metric("-", "ticks whose QP found no solution", WHOLE_BODY),
    "tick_ms_median": Metric(
        "ms", "median controller time per 1 ms tick (model update, controller, QP)", WHOLE_BODY
    ),
    "tick_ms_p99": Metric("ms", "99th percentile of the controller time per tick", WHOLE_BODY),
    "force_estimate_final_n": Metric(
        "N", "the disturbance observer's force estimate (x, y, z) at the end", WALKING
    ),
    "force_estimate_error_final": Metric(
        "-",
        "the observer's mean error over the last second relative to the force acting then "
        "(only when a force acts then)",
        ("whole-body-walk",),
    ),
    "com_error_rms_m": Metric(
        "m",
        "RMS of the CoM's distance from its reference; whole-body-run: horizontal, from the "
        "joystick's path x_joystick (Sec. 6.8), over the run",
        ("balance", "stand-reach", "whole-body-run"),
    ),
    "run_start_s": Metric(
        "s",
        "when the run began: 0 from standing, the hand-over after a walk (None: not yet)",
        ("whole-body-run",),
    ),
    "touchdowns": Metric("-", "sensed running touch-downs", ("whole-body-run",)),
    "flight_time_min_s": Metric(
        "s", "shortest flight, take-off to the next sensed touch-down", ("whole-body-run",)
    ),
    "flight_fraction": Metric(
        "-", "flight time over flight and stance time, the run's f_flight", ("whole-body-run",)
    ),
    "stance_time_s": Metric("s", "mean stance time of the run", ("whole-body-run",)),
    "peak_grf_body_weights": Metric(
        "-", "largest vertical ground reaction force over the robot's weight", ("whole-body-run",)
    ),
    "max_joint_speed_ratio": Metric(
        "-",
        "largest |q̇| / q̇_max over joints and ticks (MuJoCo does not enforce the URDF's "
        "velocity limits; the QP's constraint attractors hold them where torques allow)",
        ("whole-body-run",),
    ),
    "landing_tilt_deg_median": Metric(
        "deg",
        "median tilt from level of the landing sole at the sensed running touch-downs (the "
        "QP holds a stance sole as a flat contact; a tilted one lands on an edge)",
        ("whole-body-run",),
    ),
    "landing_tilt_deg_max": Metric(
        "deg", "largest tilt of a landing sole at a running touch-down", ("whole-body-run",)
    ),
    "stance_tilted_share": Metric(
        "-",
        "share of running stance ticks whose stance sole is tilted more than 3° from level "
        "(standing on an edge, where the ground's force departs from the QP's)",
        ("whole-body-run",),
    ),
    "qp_impulse_gap_median_ns": Metric(
        "N s",
        "per running stance, the horizontal impulse of the QP's contact forces against "
        "F_ext,des (6.45)-(6.46); the median over the stances",
        ("whole-body-run",),
    ),
    "ground_impulse_gap_median_ns": Metric(
        "N s",
        "per running stance, the horizontal impulse of the measured ground reaction force "
        "against the QP's contact forces; the median over the stances",
        ("whole-body-run",),
    ),
    "base_angular_speed_rms_radps": Metric(
        "rad/s", "RMS of the base's (pelvis's) angular speed over the run", ("whole-body-run",)
    ),
    "com_error_max_m": Metric(
        "m", "largest distance of the CoM from its reference", ("balance", "stand-reach")
    ),
    "reach_errors_m": Metric(
        "m", "the hand's distance from its target at the end of each hold", ("stand-reach",)
    ),
    "reach_error_max_m": Metric("m", "largest of reach_errors_m", ("stand-reach",)),
    "min_lateral_clearance_m": Metric(
        "m",
        "least sideways distance of a foothold to its own side of the one before, across "
        "the heading (negative: the legs crossed)",
        ("running",),
    ),
    "stones_missed": Metric(
        "-",
        "footholds that landed off the stepping stone they aimed at (None: no stones)",
        ("running",),
    ),
    "intersection_spread_m": Metric(
        "m",
        "force-ray focusing, forces not projected: range (peak to peak, the larger of x "
        "and y) of the rays' floor intersection about its mean, per stance (Fig. 6.12, "
        "docs/force-focusing.md)",
        ("running",),
    ),
    "intersection_spread_m.initial": Metric(
        "m", "largest range of the first two stances", ("running",)
    ),
    "intersection_spread_m.steady_state": Metric(
        "m", "median range of the last five stances", ("running",)
    ),
    "per_step": Metric(
        "-",
        "a table, one entry per touchdown whose flight ended within the run (keys below)",
        ("running",),
    ),
    "per_step.touchdown_time_s": Metric("s", "time of each touchdown", ("running",)),
    "per_step.stance_time_s": Metric("s", "T_s, each stance's duration", ("running",)),
    "per_step.flight_time_s": Metric("s", "T_f, each flight's duration", ("running",)),
    "per_step.apex_height_m": Metric("m", "CoM height at each flight's apex", ("running",)),
    "per_step.touchdown_height_m": Metric(
        "m", "Δz_TD, CoM height above the foothold at touchdown", ("running",)
    ),
    "per_step.touchdown_leg_m": Metric(
        "m", "leg length (CoM to foothold) at touchdown", ("running",)
    ),
    "switch_times_s": Metric(
        "s", "times of the walk-to-run and run-to-walk hand-overs", ("transition",)
    ),
    "max_run_speed_mps": Metric("m/s", "fastest forward CoM speed while running", ("transition",)),
    "final_speed_mps": Metric("m/s", "forward CoM speed at the end", ("transition",)),
    "max_step_m": Metric(
        "m", "longest horizontal distance between successive footholds", ("transition",)
    ),
    "min_lateral_margin_m": Metric(
        "m",
        "least sideways step to the correct side across the whole run (negative: a foot crossed)",
        ("transition",),
    ),
    "run_touchdown_height_m": Metric(
        "m", "the runner's touchdown height Δz_TD (a parameter)", ("transition",)
    ),
    "walk_dz_vrp_m": Metric("m", "the walker's Δz_vrp (a parameter)", ("transition",)),
    "provenance": Metric(
        "-",
        "metrics.json only: how the run was made: scenario and its tables after overrides, "
        "robot, seed, wall time, command, footfall version, git revision, Python, "
        "platform, package versions and the DAQP compiled into footfall._core",
        ("walking", "running", "transition", *WHOLE_BODY),
    ),
}
"""Every metric key of every scenario kind (nested keys dotted: ``per_step.stance_time_s``)."""

COMMAND_METRICS: dict[str, Metric] = {
    "<direction>/<phase>.survived_mps": Metric(
        "m/s",
        "push-envelope: largest velocity change of a push survived (prefixed with the "
        "variant, e.g. step_adjustment_on_)",
        ("push-envelope",),
    ),
    "<direction>/<phase>.impulse_ns": Metric(
        "N s", "push-envelope: that push as an impulse, mass × Δv", ("push-envelope",)
    ),
    "max_down_force_n": Metric(
        "N", "max-down-force: largest permanent downward force survived", ("max-down-force",)
    ),
    "first_failed_n": Metric(
        "N", "max-down-force: smallest force that was not survived", ("max-down-force",)
    ),
    "weight_ratio": Metric("-", "max-down-force: max_down_force_n / (m g)", ("max-down-force",)),
}
"""The keys of the envelope commands' ``metrics.json``."""


def glossary_markdown() -> str:
    """Return the glossary as the Markdown of ``docs/metrics.md``."""
    lines = [
        "# Reading the metrics",
        "",
        "Every run prints its metrics and writes them to `metrics.json` (with its "
        "provenance) in its output folder; in Python they are `footfall.simulate(...)"
        ".metrics`, and this table is `footfall.METRICS` (key → unit, meaning, kinds). "
        "Units are SI and the key's suffix names them. A running scenario with variants "
        "holds one table of these per variant, under the variant's name.",
        "",
        "```sh",
        ".venv/bin/footfall simulate crater --duration 1 --no-plots --out out/docs-metrics",
        "```",
        "",
        "**Steps.** " + STEPS_TEXT.capitalize() + ".",
        "",
        "| key | unit | meaning | kinds |",
        "| --- | --- | --- | --- |",
    ]
    for table in (METRICS, COMMAND_METRICS):
        for key, metric in table.items():
            kinds = ", ".join(metric.kinds)
            lines.append(f"| `{key}` | {metric.unit} | {metric.meaning} | {kinds} |")
    return "\n".join(lines) + "\n"
