"""Leg cross-over avoidance (thesis Sec. 6.4.3, Fig. 6.7).

A swing foot must pass the stance foot on its own side: the left foot on the left of the
right foot and vice versa. Footholds a (before) and c (after) of one foot, with the other
foot's foothold b in between, keep the swing segment a → c on the foot's side of b when
both lie at least a margin beyond b on that side, across the heading at b. A foothold
that violates this is moved to the nearest point that satisfies it: the projection onto a
half-plane, the smallest Euclidean displacement.
"""

from __future__ import annotations

from footfall import _core
from footfall._checks import as_array
from footfall._typing import FloatArray
from footfall.errors import InvalidInputError
from footfall.footsteps import Side


def keep_side(
    foothold: FloatArray, other: FloatArray, heading: float, side: Side, margin: float
) -> FloatArray:
    """Return ``foothold`` [m] moved onto its side of ``other`` [m] by at least ``margin``.

    ``heading`` [rad] is the direction of travel at ``other``; only x and y change. The
    compiled core's, as the BID preview uses it.
    """
    kept, moved = _core.keep_side(
        as_array(foothold, "foothold", (3,)),
        as_array(other, "other", (3,)),
        float(heading),
        float(side.lateral_sign),
        float(margin),
    )
    return kept if moved else foothold


def avoid_cross_over(
    footholds: FloatArray,
    sides: list[Side],
    headings: list[float],
    margin: float,
    end: int,
) -> FloatArray:
    """Return the footholds with those before ``end`` kept on their side of their predecessor.

    Parameters
    ----------
    footholds
        Consecutive footholds of alternating feet [m], shape (n, 3).
    sides, headings
        Foot and heading [rad] of each foothold.
    end
        Footholds 1 … end − 1 may move, in order (the thesis moves the 2nd and 3rd of four,
        not the last; the first is the targeting's).
    """
    feet = as_array(footholds, "footholds", (None, 3))
    if not 0 < end <= len(feet):
        raise InvalidInputError(f"end must lie in 1 … {len(feet)}, got {end}")
    signs = [float(side.lateral_sign) for side in sides]
    result: FloatArray = _core.avoid_cross_over(feet, list(headings), signs, float(margin), end)
    return result
