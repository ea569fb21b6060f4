"""Biologically Inspired Deadbeat (BID) running on the reduced model (thesis chapter 6)."""

from __future__ import annotations

from footfall.running.controller import RunningController, RunningParameters, RunningPhase
from footfall.running.crossover import avoid_cross_over, keep_side
from footfall.running.flight import (
    CartesianState,
    apex_height,
    ballistic_state,
    relative_touchdown_height,
    time_to_apex,
    time_to_touchdown,
    touchdown_state,
)
from footfall.running.gait import (
    GaitDesign,
    GaitParameters,
    adjusted_touchdown_height,
    design_gait,
)
from footfall.running.horizontal import (
    StanceMaps,
    boundary_matrix,
    intersection_map,
    mean_intersection_map,
    spread_matrix,
    stance_maps,
)
from footfall.running.reference import DesiredFoothold, FootholdList, FootholdReference, Joystick
from footfall.running.targeting import (
    PreviewedStance,
    TerminalVelocityMap,
    first_foothold,
    horizontal_parameters,
    terminal_velocity_map,
    vertical_preview,
)
from footfall.running.vertical import (
    VerticalPlan,
    apex_null_space_parameter,
    rest_null_space_parameter,
)

__all__ = [
    "CartesianState",
    "DesiredFoothold",
    "FootholdList",
    "FootholdReference",
    "GaitDesign",
    "GaitParameters",
    "Joystick",
    "PreviewedStance",
    "RunningController",
    "RunningParameters",
    "RunningPhase",
    "StanceMaps",
    "TerminalVelocityMap",
    "VerticalPlan",
    "adjusted_touchdown_height",
    "apex_height",
    "apex_null_space_parameter",
    "avoid_cross_over",
    "ballistic_state",
    "boundary_matrix",
    "design_gait",
    "first_foothold",
    "horizontal_parameters",
    "intersection_map",
    "keep_side",
    "mean_intersection_map",
    "relative_touchdown_height",
    "rest_null_space_parameter",
    "spread_matrix",
    "stance_maps",
    "terminal_velocity_map",
    "time_to_apex",
    "time_to_touchdown",
    "touchdown_state",
    "vertical_preview",
]
