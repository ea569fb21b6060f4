"""Footsteps, contact sequences, terrain and plan generators."""

from __future__ import annotations

from footfall.footsteps.footstep import (
    SIDES,
    ContactSequence,
    FiniteFootGait,
    Footstep,
    Gait,
    PointFootGait,
    Side,
    TransitionPhase,
    finite_foot_sequence,
    point_foot_sequence,
)
from footfall.footsteps.generators import (
    PathSegment,
    keep_soles_apart,
    segmented_walk,
    straight_walk,
    turning_walk,
)
from footfall.footsteps.terrain import (
    CraterTerrain,
    FlatTerrain,
    HeightMapTerrain,
    StairsTerrain,
    SteppingStonesTerrain,
    Terrain,
)

__all__ = [
    "SIDES",
    "ContactSequence",
    "CraterTerrain",
    "FiniteFootGait",
    "FlatTerrain",
    "Footstep",
    "Gait",
    "HeightMapTerrain",
    "PathSegment",
    "PointFootGait",
    "Side",
    "StairsTerrain",
    "SteppingStonesTerrain",
    "Terrain",
    "TransitionPhase",
    "finite_foot_sequence",
    "keep_soles_apart",
    "point_foot_sequence",
    "segmented_walk",
    "straight_walk",
    "turning_walk",
]
