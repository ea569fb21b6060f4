"""Leg cross-over avoidance (thesis Sec. 6.4.3, Fig. 6.7).

A swing foot must pass the stance foot on its own side: the left foot on the left of the
right foot and vice versa. Footholds a (before) and c (after) of one foot, with the other
foot's foothold b in between, keep the swing segment a → c on the foot's side of b when
both lie at least a margin beyond b on that side, across the heading at b. A foothold
that violates this is moved to the nearest point that satisfies it: the projection onto a
half-plane, the smallest Euclidean displacement.
"""

from __future__ import annotations

import math

import numpy as np

from footfall._typing import FloatArray
from footfall.footsteps import Side


def keep_side(
    foothold: FloatArray, other: FloatArray, heading: float, side: Side, margin: float
) -> FloatArray:
    """Return ``foothold`` [m] moved onto its side of ``other`` [m] by at least ``margin``.

    ``heading`` [rad] is the direction of travel at ``other``; only x and y change.
    """
    left_x, left_y = -math.sin(heading), math.cos(heading)  # the unit normal left of travel
    sign = side.lateral_sign
    # Scalars: the planner asks several times per preview solve, where 3-vectors cost more.
    lateral = ((foothold[0] - other[0]) * left_x + (foothold[1] - other[1]) * left_y) * sign
    if lateral >= margin:
        return foothold
    shift = (margin - lateral) * sign
    return np.array([foothold[0] + shift * left_x, foothold[1] + shift * left_y, foothold[2]])


def avoid_cross_over(
    footholds: FloatArray,
    sides: list[Side],
    headings: list[float],
    margin: float,
    adjustable: range,
) -> FloatArray:
    """Return the footholds with ``adjustable`` ones kept on their side of their predecessor.

    Parameters
    ----------
    footholds
        Consecutive footholds of alternating feet [m], shape (n, 3).
    sides, headings
        Foot and heading [rad] of each foothold.
    adjustable
        Indices that may move (the thesis moves the 2nd and 3rd of four, not the last).
    """
    result = np.array(footholds, dtype=np.float64)
    for i in adjustable:
        if i >= 1:
            result[i] = keep_side(result[i], result[i - 1], headings[i - 1], sides[i], margin)
    return result
