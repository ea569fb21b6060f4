"""Result files: metrics as JSON, logs as NPZ, and the figures several callers share.

Each experiment kind draws its own figures in its own file (``figures``); what more than
one of them uses is here: :func:`save_figure`, the walking plots (point-mass and
whole-body walking log the same series) and the push envelope's polar plot (any kind).
The plots take logs and the few scenario facts they draw (name, terrain), not scenario
types.
"""

from __future__ import annotations

import json
import platform
import subprocess
import sys
from collections.abc import Mapping, Sequence
from importlib import metadata
from pathlib import Path
from typing import Any

import numpy as np

from footfall.footsteps import Terrain
from footfall.scenarios.bisection import EnvelopeEntry
from footfall.scenarios.orientation import OrientationTrackingResult


def save_figure(fig: Any, path: Path, dpi: int) -> Path:
    """Lay out, write and close the figure; return its path."""
    import matplotlib.pyplot as plt

    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    return path


PACKAGES = (
    "numpy",
    "scipy",
    "mujoco",
    "pin",
    "daqp",  # the Python wrapper (dev extra); the solver footfall runs is daqp_compiled's
    "proxsuite",
    "qpsolvers",
    "example-robot-data",
    "matplotlib",
)
"""The packages whose versions a run's provenance records."""


def git_revision(folder: Path | None = None) -> str | None:
    """Return the git commit of ``folder`` (default: footfall's sources), ``+dirty`` if edited.

    None where there is no git or no repository (a pip-installed package).
    """
    where = folder or Path(__file__).resolve().parent
    try:
        commit = subprocess.run(
            ["git", "-C", str(where), "rev-parse", "HEAD"],
            capture_output=True,
            text=True,
            timeout=5,
            check=True,
        ).stdout.strip()
        changed = subprocess.run(
            ["git", "-C", str(where), "status", "--porcelain", "--untracked-files=no"],
            capture_output=True,
            text=True,
            timeout=5,
            check=True,
        ).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return None
    return f"{commit}+dirty" if changed else commit


def package_versions(names: Sequence[str] = PACKAGES) -> dict[str, str | None]:
    """Return the installed version of each package (None: not installed)."""
    versions: dict[str, str | None] = {}
    for name in names:
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = None
    return versions


def provenance(
    scenario: str,
    tables: Mapping[str, Any],
    robot: str | None,
    seed: int | None,
    wall_time_s: float,
    command: str,
) -> dict[str, Any]:
    """Return what a run's ``metrics.json`` records of how it was made.

    Parameters
    ----------
    scenario
        The scenario's built-in name or file path, as given.
    tables
        Its parsed tables with the overrides applied: the scenario that ran.
    robot
        The robot's name (None: a point mass).
    seed
        The random generator's seed (sensing noise), None where nothing is random.
    wall_time_s
        How long the run took [s].
    command
        The command line or the Python call that ran it.
    """
    from footfall import __version__, _core

    return {
        "scenario": scenario,
        "scenario_tables": _jsonable(tables),
        "robot": robot,
        "seed": seed,
        "wall_time_s": wall_time_s,
        "command": command,
        "footfall_version": __version__,
        "git_revision": git_revision(),
        "python": sys.version.split()[0],
        "platform": platform.platform(),
        "packages": package_versions(),
        "daqp_compiled": _core.daqp_version,  # DAQP's C solver in footfall._core
    }


def _jsonable(value: Any) -> Any:
    """Return TOML data as JSON data (dates and times as ISO text)."""
    if isinstance(value, Mapping):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_jsonable(v) for v in value]
    if isinstance(value, str | int | float | bool) or value is None:
        return value
    return str(value)


def write_metrics(
    metrics: Mapping[str, object], out_dir: Path, provenance: Mapping[str, Any] | None = None
) -> Path:
    """Write ``metrics.json`` into ``out_dir`` (created if needed) and return its path.

    With ``provenance`` (:func:`provenance`), the file holds it under ``"provenance"``
    after the metrics.
    """
    out_dir.mkdir(parents=True, exist_ok=True)
    path = out_dir / "metrics.json"
    content = dict(metrics)
    if provenance is not None:
        content["provenance"] = dict(provenance)
    path.write_text(json.dumps(content, indent=2) + "\n")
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
    return save_figure(fig, out_dir / "orientation_tracking.png", 120)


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

    fig, axes = plt.subplots(2, 1, figsize=(11.0, 7.0), sharex=True)
    for i, axis in enumerate("xyz"):
        axes[0].plot(t, log["dcm"][:, i], color=colours[i], label=f"ξ_{axis}")
        if "dcm_ref" in log:  # the plan, continuous; leaning shifts it by (5.79)
            axes[0].plot(t, log["dcm_ref"][:, i], "k--", linewidth=0.8)
        axes[0].plot(t, log["dcm_target"][:, i], ":", color=colours[i], linewidth=1.0)
        axes[1].plot(t, log["ecmp_realised"][:, i], color=colours[i], label=f"eCMP_{axis}")
        axes[1].plot(t, log["ecmp_ref"][:, i], "k--", linewidth=0.8)
    axes[0].set_ylabel("DCM [m]\n(dashed: plan,\ndotted: leaning target)")
    axes[1].set_ylabel("eCMP [m]\n(dashed: planned foot)")
    axes[1].set_xlabel("time [s]")
    axes[0].set_title(f"{name}: DCM and eCMP tracking (cf. Fig. 5.11)")
    for ax in axes:
        ax.grid(True, alpha=0.3)
        legend_beside(ax)
    paths.append(save_figure(fig, out_dir / "dcm_ecmp.png", 120))

    planned, placed = log["planned_footholds"], log["footholds"]
    n_placed = int(np.sum(log["touchdown_times"] <= t[-1] + 1e-9))
    x_range = (
        min(planned[:, 0].min(), log["com"][:, 0].min()) - 0.5,
        max(planned[:, 0].max(), log["com"][:, 0].max()) + 0.5,
    )
    y_values = np.concatenate((planned[:, 1], placed[:n_placed, 1], log["com"][:, 1]))
    y_range = (float(y_values.min()) - 0.15, float(y_values.max()) + 0.15)
    side_height = 3.5  # [in]; the top view as tall as its data at the side view's scale
    top_height = float(
        np.clip(8.0 * (y_range[1] - y_range[0]) / (x_range[1] - x_range[0]), 1.5, 6.0)
    )
    fig, (side, top) = plt.subplots(
        2,
        1,
        figsize=(11.0, side_height + top_height + 1.0),
        sharex=True,
        gridspec_kw={"height_ratios": (side_height, top_height)},
    )
    xs = np.linspace(*x_range, 400)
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
    legend_beside(side)
    top.set_ylabel("y [m]")
    top.set_xlabel("x [m]")
    top.set_xlim(*x_range)
    top.set_ylim(*y_range)
    paths.append(save_figure(fig, out_dir / "terrain_views.png", 120))

    fig, ax = plt.subplots(figsize=(11.0, 3.5))
    for i, axis in enumerate("xyz"):
        ax.plot(t, log["perturbation"][:, i], color=colours[i], linewidth=0.8, label=f"F_{axis}")
        ax.plot(t, log["force_estimate"][:, i], "--", color=colours[i], label=f"F̂_{axis}")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("force [N]\n(dashed: observer)")
    ax.set_title(f"{name}: unknown force and its estimate (cf. Fig. 5.16)")
    ax.grid(True, alpha=0.3)
    legend_beside(ax)
    paths.append(save_figure(fig, out_dir / "force_estimate.png", 120))
    return paths


def legend_beside(ax: Any, **options: Any) -> None:
    """Put the axes' legend to their right, where it covers no data."""
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0, **options)


def plot_push_envelope(
    entries: Sequence[EnvelopeEntry],
    units: Mapping[str, np.ndarray],
    phases: Sequence[str],
    name: str,
    out_dir: Path,
    label: str = "",
) -> Path:
    """Polar plot of the horizontal push envelope, one curve per moment; return the PNG.

    ``units`` maps each direction's name to its unit vector (x forward, y left, z up);
    the file is ``push_envelope.png``, or ``push_envelope_<label>.png`` with a label.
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
    path = out_dir / (f"push_envelope_{label}.png" if label else "push_envelope.png")
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)
    return path
