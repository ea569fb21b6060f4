"""Result files: metrics as JSON, logs as NPZ, and figures."""

from __future__ import annotations

import json
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from footfall.scenarios.orientation import OrientationTrackingResult


def write_metrics(metrics: Mapping[str, float | None], out_dir: Path) -> Path:
    """Write ``metrics.json`` into ``out_dir`` (created if needed) and return its path."""
    out_dir.mkdir(parents=True, exist_ok=True)
    path = out_dir / "metrics.json"
    path.write_text(json.dumps(dict(metrics), indent=2) + "\n")
    return path


def write_orientation_log(result: OrientationTrackingResult, out_dir: Path) -> Path:
    """Write the time series of an orientation run as ``log.npz``."""
    out_dir.mkdir(parents=True, exist_ok=True)
    path = out_dir / "log.npz"
    np.savez_compressed(
        path,
        time=result.time,
        error_rad=result.error_rad,
        omega=result.omega,
        omega_ref=result.omega_ref,
        zeta=result.zeta,
        zeta_ref=result.zeta_ref,
    )
    return path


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
    fig.tight_layout()
    path = out_dir / "orientation_tracking.png"
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
