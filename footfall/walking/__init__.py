"""3D DCM walking on the reduced model (thesis chapter 5), robot-free."""

from __future__ import annotations

from footfall.walking.capture_point import (
    CapturePointPlan,
    CapturePointSample,
    capture_point_zmp,
    lip_frequency,
)
from footfall.walking.controller import StepAdjustment, WalkingController, WalkingParameters
from footfall.walking.dcm import (
    com_force_from_vrp,
    com_velocity,
    dcm,
    ecmp_from_external_force,
    ecmp_from_vrp,
    external_force_from_ecmp,
    external_force_from_vrp,
    gravity_force,
    time_constant,
    vrp_from_ecmp,
)
from footfall.walking.observer import DisturbanceObserver
from footfall.walking.planner import DcmPlanner, DcmReference, phase_shape
from footfall.walking.step_adjustment import (
    adjustment_gains,
    constant_vrp_between,
    point_foot_target,
    step_adjustment,
)
from footfall.walking.tracking import DcmCommand, DcmTracker, DcmTrackingGains, lean_offset

__all__ = [
    "CapturePointPlan",
    "CapturePointSample",
    "DcmCommand",
    "DcmPlanner",
    "DcmReference",
    "DcmTracker",
    "DcmTrackingGains",
    "DisturbanceObserver",
    "StepAdjustment",
    "WalkingController",
    "WalkingParameters",
    "adjustment_gains",
    "capture_point_zmp",
    "com_force_from_vrp",
    "com_velocity",
    "constant_vrp_between",
    "dcm",
    "ecmp_from_external_force",
    "ecmp_from_vrp",
    "external_force_from_ecmp",
    "external_force_from_vrp",
    "gravity_force",
    "lean_offset",
    "lip_frequency",
    "phase_shape",
    "point_foot_target",
    "step_adjustment",
    "time_constant",
    "vrp_from_ecmp",
]
