"""Result files: metrics as JSON, logs as NPZ, and figures.

The plots take logs and the few scenario facts they draw (name, terrain), not scenario
types: each experiment kind calls the ones it needs from its ``figures``.
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from footfall.footsteps import SteppingStonesTerrain, Terrain
from footfall.running import FootholdReference, Joystick
from footfall.scenarios.bisection import EnvelopeEntry
from footfall.scenarios.experiment import Run
from footfall.scenarios.orientation import OrientationTrackingResult


def _save(fig: Any, path: Path, dpi: int) -> Path:
    """Lay out, write and close the figure; return its path."""
    import matplotlib.pyplot as plt

    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    return path


def write_metrics(metrics: Mapping[str, object], out_dir: Path) -> Path:
    """Write ``metrics.json`` into ``out_dir`` (created if needed) and return its path."""
    out_dir.mkdir(parents=True, exist_ok=True)
    path = out_dir / "metrics.json"
    path.write_text(json.dumps(dict(metrics), indent=2) + "\n")
    return path


def write_orientation_log(result: OrientationTrackingResult, out_dir: Path) -> Path:
    """Write the time series of an orientation run as ``log.npz``."""
    return write_log(
        {
            "time": result.time,
            "error_rad": result.error_rad,
            "omega": result.omega,
            "omega_ref": result.omega_ref,
            "zeta": result.zeta,
            "zeta_ref": result.zeta_ref,
        },
        out_dir,
    )


def plot_orientation(result: OrientationTrackingResult, out_dir: Path) -> Path:
    """Plot tracking error, quaternion components and angular velocity to a PNG."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out_dir.mkdir(parents=True, exist_ok=True)
    fig, axes = plt.subplots(3, 1, figsize=(8.0, 9.0), sharex=True)
    t = result.time
    axes[0].semilogy(t, np.rad2deg(np.maximum(result.error_rad, 1e-12)))
    axes[0].set_ylabel("tracking error [deg]")
    axes[0].set_title("Quaternion spline tracking from a 170° initial error (Sec. 3.4)")
    for i, name in enumerate(("η", "ε₁", "ε₂", "ε₃")):
        (line,) = axes[1].plot(t, result.zeta[:, i], label=f"{name}")
        axes[1].plot(t, result.zeta_ref[:, i], "--", color=line.get_color())
    axes[1].set_ylabel("quaternion [-]\n(solid: body, dashed: ref)")
    axes[1].legend(ncol=4, loc="lower right")
    limit = result.metrics["angular_speed_limit_rad_s"]
    for i, name in enumerate("xyz"):
        (line,) = axes[2].plot(t, result.omega[:, i], label=f"ω_{name}")
        axes[2].plot(t, result.omega_ref[:, i], "--", color=line.get_color())
    if limit is not None:
        for bound in (-limit, limit):
            axes[2].axhline(bound, color="k", linewidth=0.8, linestyle=":")
    axes[2].set_ylabel("ω, world frame [rad/s]\n(dotted: attractor limit)")
    axes[2].set_xlabel("time [s]")
    axes[2].legend(ncol=3, loc="lower right")
    for ax in axes:
        ax.grid(True, alpha=0.3)
    return _save(fig, out_dir / "orientation_tracking.png", 120)


def write_log(series: Mapping[str, np.ndarray], out_dir: Path) -> Path:
    """Write named time series as ``log.npz``."""
    out_dir.mkdir(parents=True, exist_ok=True)
    path = out_dir / "log.npz"
    # numpy's stub types **kwds as if they could be its allow_pickle flag
    np.savez_compressed(path, **dict(series))  # type: ignore[arg-type]
    return path


def plot_walking(
    log: Mapping[str, np.ndarray], name: str, terrain: Terrain, out_dir: Path
) -> list[Path]:
    """Plot a walking run like Fig. 5.9, 5.11/5.13 and 5.16; return the PNG paths.

    Point-mass and whole-body runs log the same series (the whole-body log adds the
    landed footholds, drawn in the top view).
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out_dir.mkdir(parents=True, exist_ok=True)
    t = log["time"]
    colours = ("tab:red", "tab:green", "tab:blue")
    paths = []

    fig, axes = plt.subplots(2, 1, figsize=(10.0, 7.0), sharex=True)
    for i, axis in enumerate("xyz"):
        axes[0].plot(t, log["dcm"][:, i], color=colours[i], label=f"ξ_{axis}")
        axes[0].plot(t, log["dcm_target"][:, i], "k--", linewidth=0.8)
        axes[1].plot(t, log["ecmp_realised"][:, i], color=colours[i], label=f"eCMP_{axis}")
        axes[1].plot(t, log["ecmp_ref"][:, i], "k--", linewidth=0.8)
    axes[0].set_ylabel("DCM [m]\n(dashed: reference,\nleaning included)")
    axes[1].set_ylabel("eCMP [m]\n(dashed: planned foot)")
    axes[1].set_xlabel("time [s]")
    axes[0].set_title(f"{name}: DCM and eCMP tracking (cf. Fig. 5.11)")
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(ncol=3, loc="upper left")
    paths.append(_save(fig, out_dir / "dcm_ecmp.png", 120))

    planned, placed = log["planned_footholds"], log["footholds"]
    n_placed = int(np.sum(log["touchdown_times"] <= t[-1] + 1e-9))
    fig, (side, top) = plt.subplots(2, 1, figsize=(10.0, 8.0), sharex=True)
    xs = np.linspace(
        min(planned[:, 0].min(), log["com"][:, 0].min()) - 0.5,
        max(planned[:, 0].max(), log["com"][:, 0].max()) + 0.5,
        400,
    )
    side.fill_between(
        xs,
        terrain.height(xs, 0.0 * xs),
        xs * 0 - 0.3,
        color="0.85",
        label="ground at y = 0",
    )
    for ax, j in ((side, 2), (top, 1)):
        ax.plot(log["com"][:, 0], log["com"][:, j], color="tab:blue", label="CoM")
        ax.plot(log["dcm"][:, 0], log["dcm"][:, j], color="tab:orange", linewidth=0.8, label="DCM")
        ax.plot(planned[:, 0], planned[:, j], "ko", markersize=4, label="planned footholds")
        ax.plot(
            placed[:n_placed, 0], placed[:n_placed, j], "rx", markersize=6, label="placed footholds"
        )
        if "landed_footholds" in log:  # where the soles actually landed (whole body)
            landed = log["landed_footholds"]
            ax.plot(landed[:, 0], landed[:, j], "g+", markersize=8, label="landed soles")
        ax.grid(True, alpha=0.3)
    side.set_ylabel("z [m]")
    side.set_title(f"{name}: side and top view (cf. Fig. 5.9)")
    side.legend(loc="upper left", ncol=3)
    top.set_ylabel("y [m]")
    top.set_xlabel("x [m]")
    top.set_aspect("equal", adjustable="datalim")
    paths.append(_save(fig, out_dir / "terrain_views.png", 120))

    fig, ax = plt.subplots(figsize=(10.0, 3.5))
    for i, axis in enumerate("xyz"):
        ax.plot(t, log["perturbation"][:, i], color=colours[i], linewidth=0.8, label=f"F_{axis}")
        ax.plot(t, log["force_estimate"][:, i], "--", color=colours[i], label=f"F̂_{axis}")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("force [N]\n(dashed: observer)")
    ax.set_title(f"{name}: unknown force and its estimate (cf. Fig. 5.16)")
    ax.grid(True, alpha=0.3)
    ax.legend(ncol=6, loc="upper right")
    paths.append(_save(fig, out_dir / "force_estimate.png", 120))
    return paths


def plot_push_envelope(
    entries: Sequence[EnvelopeEntry],
    units: Mapping[str, np.ndarray],
    phases: Sequence[str],
    name: str,
    out_dir: Path,
) -> Path:
    """Polar plot of the horizontal push envelope, one curve per step phase; return the PNG.

    ``units`` maps each direction's name to its unit vector (x forward, y left, z up).
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out_dir.mkdir(parents=True, exist_ok=True)
    fig = plt.figure(figsize=(6.5, 6.0))
    ax = fig.add_subplot(projection="polar")
    for phase in phases:
        horizontal = [e for e in entries if e.phase == phase and units[e.direction][2] == 0.0]
        if not horizontal:
            continue
        horizontal.sort(
            key=lambda e: float(np.arctan2(units[e.direction][1], units[e.direction][0]))
        )
        angles = [
            float(np.arctan2(units[e.direction][1], units[e.direction][0])) for e in horizontal
        ]
        speeds = [e.survived for e in horizontal]
        ax.plot([*angles, angles[0]], [*speeds, speeds[0]], marker="o", label=phase)
    ax.set_title(f"{name}: largest push survived [m/s]\n(0° = forward, 90° = left)")
    ax.legend(loc="lower left", bbox_to_anchor=(-0.1, -0.1))
    path = out_dir / "push_envelope.png"
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)
    return path


def plot_running(
    runs: Sequence[Run],
    name: str,
    terrain: Terrain,
    reference: FootholdReference,
    dt: float,
    out_dir: Path,
) -> list[Path]:
    """Plot point-mass running runs like Fig. 6.10–6.12; return the PNG paths.

    ``reference`` is the runs' footstep reference (a joystick's path is drawn against the
    CoM), ``dt`` [s] their tick.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Rectangle

    out_dir.mkdir(parents=True, exist_ok=True)
    paths: list[Path] = []
    joystick = reference if isinstance(reference, Joystick) else None

    fig, axes = plt.subplots(len(runs), 3, figsize=(12.0, 3.2 * len(runs)), squeeze=False)
    for row, run in zip(axes, runs, strict=True):
        log = run.log
        t, com, vel = log["time"], log["com"], log["com_velocity"]
        path = np.zeros((len(t), 2))  # the joystick's nominal CoM path, if any
        if joystick is not None:
            path = np.array([joystick.pose(float(ti))[:2] for ti in t])
        stance = log["in_stance"][:, 0] > 0.5
        perturbed = np.linalg.norm(log["perturbation"], axis=1) > 0.0
        coords = [
            (com[:, 0] - path[:, 0], vel[:, 0], "Δx [m]", "ẋ [m/s]"),
            (com[:, 1] - path[:, 1], vel[:, 1], "Δy [m]", "ẏ [m/s]"),
            (com[:, 2], vel[:, 2], "z [m]", "ż [m/s]"),
        ]
        for ax, (a, b, xl, yl) in zip(row, coords, strict=True):
            for mask, colour, label in (
                (~stance, "tab:blue", "flight"),
                (stance & ~perturbed, "tab:green", "stance"),
                (stance & perturbed, "tab:red", "stance, force on"),
            ):
                ax.plot(a[mask], b[mask], ".", markersize=1.0, color=colour, label=label)
            ax.plot(a[0], b[0], "k*", markersize=9)
            ax.set_xlabel(xl)
            ax.set_ylabel(yl)
            ax.grid(True, alpha=0.3)
        row[0].set_title(run.name, loc="left")
    axes[0, 2].legend(loc="upper right", markerscale=8)
    fig.suptitle(f"{name}: phase plots (cf. Fig. 6.10; star: start)")
    paths.append(_save(fig, out_dir / "running_phase.png", 110))

    fig, (top, errors) = plt.subplots(2, 1, figsize=(11.0, 7.5))
    if isinstance(terrain, SteppingStonesTerrain):
        for cx, cy, _, half in terrain.stones:
            top.add_patch(Rectangle((cx - half, cy - half), 2 * half, 2 * half, color="0.85"))
    for run in runs:
        log = run.log
        (line,) = top.plot(
            log["com"][:, 0], log["com"][:, 1], linewidth=0.8, label=f"CoM ({run.name})"
        )
        top.plot(log["footholds"][:, 0], log["footholds"][:, 1], "x", color=line.get_color())
        error = np.linalg.norm((log["footholds"] - log["desired_footholds"])[:, :2], axis=1)
        errors.plot(
            np.arange(error.size), 100 * error, "o-", color=line.get_color(), label=run.name
        )
    desired = runs[0].log["desired_footholds"]
    top.plot(desired[:, 0], desired[:, 1], "ko", markersize=3, label="desired footholds")
    top.set_aspect("equal", adjustable="datalim")
    top.set_xlabel("x [m]")
    top.set_ylabel("y [m]")
    top.legend(loc="best", fontsize=8)
    top.set_title(f"{name}: CoM and footholds (x: placed)")
    errors.set_xlabel("step")
    errors.set_ylabel("foothold error [cm]")
    errors.grid(True, alpha=0.3)
    errors.legend()
    paths.append(_save(fig, out_dir / "running_footholds.png", 110))

    steps = runs[0].metrics["per_step"]
    fig, axes = plt.subplots(5, 1, figsize=(9.0, 9.0), sharex=True)
    rows = [
        ("stance_time_s", "T_s [s]"),
        ("flight_time_s", "T_f [s]"),
        ("apex_height_m", "apex [m]"),
        ("touchdown_height_m", "Δz_TD [m]"),
        ("touchdown_leg_m", "leg at TD [m]"),
    ]
    for ax, (key, label) in zip(axes, rows, strict=True):
        ax.plot(steps["touchdown_time_s"], steps[key], "o-", markersize=3)
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    axes[-1].set_xlabel("touch-down time [s]")
    axes[0].set_title(f"{name} ({runs[0].name}): gait per step")
    paths.append(_save(fig, out_dir / "running_steps.png", 110))

    deviation = runs[0].log.get("intersection_deviation")
    if deviation is not None and len(deviation):
        fig, ax = plt.subplots(figsize=(10.0, 3.5))
        pieced = np.arange(len(deviation)) * dt  # stance phases pieced together
        ax.plot(pieced, 1000 * deviation[:, 1], label="x_int − mean")
        ax.plot(pieced, 1000 * deviation[:, 2], label="y_int − mean")
        ax.set_xlabel("time in stance, stances pieced together [s]")
        ax.set_ylabel("deviation [mm]")
        ax.set_title(f"{name}: force-ray intersection about its mean (cf. Fig. 6.12)")
        ax.grid(True, alpha=0.3)
        ax.legend()
        paths.append(_save(fig, out_dir / "force_focus.png", 110))
    return paths


def plot_transition(log: Mapping[str, np.ndarray], name: str, out_dir: Path) -> Path:
    """Plot speed, height and footholds of a walk-run-walk run; return the PNG path."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out_dir.mkdir(parents=True, exist_ok=True)
    t, mode = log["time"], log["mode"][:, 0]
    fig, (speed, height, top) = plt.subplots(3, 1, figsize=(10.0, 8.0))
    for value, colour, label in (
        (0, "tab:green", "walk"),
        (1, "tab:red", "run"),
        (2, "tab:blue", "walk again"),
    ):
        mask = mode == value
        speed.plot(
            t[mask], log["com_velocity"][mask, 0], ".", markersize=1.5, color=colour, label=label
        )
        height.plot(t[mask], log["com"][mask, 2], ".", markersize=1.5, color=colour)
    speed.set_ylabel("ẋ [m/s]")
    speed.legend(markerscale=8)
    height.set_ylabel("CoM height [m]")
    height.set_xlabel("time [s]")
    top.plot(log["com"][:, 0], log["com"][:, 1], linewidth=0.8, label="CoM")
    top.plot(log["footholds"][:, 0], log["footholds"][:, 1], "kx", label="footholds")
    top.set_xlabel("x [m]")
    top.set_ylabel("y [m]")
    top.legend()
    for ax in (speed, height, top):
        ax.grid(True, alpha=0.3)
    speed.set_title(f"{name}: DCM walking → BID running → DCM walking")
    return _save(fig, out_dir / "transition.png", 110)


def plot_balance(log: Mapping[str, np.ndarray], name: str, out_dir: Path) -> Path:
    """Plot the CoM against its reference and the sole heights of a balance run.

    The log's ``time`` [s], ``com`` and ``com_ref`` [m] and ``left_sole`` and
    ``right_sole`` positions [m] are drawn.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out_dir.mkdir(parents=True, exist_ok=True)
    t = log["time"]
    fig, (com, feet) = plt.subplots(2, 1, figsize=(10.0, 6.0), sharex=True)
    for i, axis in enumerate("xyz"):
        (line,) = com.plot(t, log["com"][:, i] - log["com"][0, i], label=f"c_{axis}")
        com.plot(t, log["com_ref"][:, i] - log["com"][0, i], "--", color=line.get_color())
    com.set_ylabel("CoM − start [m]\n(dashed: reference)")
    com.legend(ncol=3)
    com.set_title(f"{name}: whole-body balance in MuJoCo")
    for side in ("left", "right"):
        feet.plot(t, log[f"{side}_sole"][:, 2], label=f"{side} sole")
    feet.set_ylabel("sole height [m]")
    feet.set_xlabel("time [s]")
    feet.legend()
    for ax in (com, feet):
        ax.grid(True, alpha=0.3)
    return _save(fig, out_dir / "balance.png", 110)


def plot_reach(log: Mapping[str, np.ndarray], frame: str, name: str, out_dir: Path) -> Path:
    """Plot a hand's position against its reference, its error, and the CoM's drift."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out_dir.mkdir(parents=True, exist_ok=True)
    t = log["time"]
    hand, reference = log[f"{frame}_position"], log[f"{frame}_reference"]
    fig, (position, error, com) = plt.subplots(3, 1, figsize=(10.0, 8.0), sharex=True)
    for i, axis in enumerate("xyz"):
        (line,) = position.plot(t, hand[:, i], label=f"{axis}")
        position.plot(t, reference[:, i], "--", color=line.get_color())
    position.set_ylabel(f"{frame} [m]\n(dashed: reference)")
    position.legend(ncol=3)
    position.set_title(f"{name}: a hand reaching while standing, whole body in MuJoCo")
    error.semilogy(t, np.maximum(np.linalg.norm(hand - reference, axis=1), 1e-6))
    error.axhline(0.01, color="k", linewidth=0.8, linestyle=":")
    error.set_ylabel("hand error [m]\n(dotted: 1 cm)")
    com.plot(t, 1000 * np.linalg.norm((log["com"] - log["com_ref"])[:, :2], axis=1))
    com.set_ylabel("horizontal CoM error [mm]")
    com.set_xlabel("time [s]")
    for ax in (position, error, com):
        ax.grid(True, alpha=0.3)
    return _save(fig, out_dir / "reach.png", 110)
