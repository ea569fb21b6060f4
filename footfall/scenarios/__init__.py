"""Named experiments: each runs a closed loop and returns its log and metrics."""

from __future__ import annotations

from footfall.scenarios.orientation import (
    OrientationScenario,
    OrientationTrackingResult,
    run_orientation_tracking,
)

__all__ = ["OrientationScenario", "OrientationTrackingResult", "run_orientation_tracking"]
