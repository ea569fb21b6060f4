"""Step adjustment (thesis Sec. 5.3.3) and its point-foot variant (Sec. 5.4.1, Fig. 5.10).

General method: shifting every adjustable eCMP waypoint by the same Δr_ecmp shifts the
initial DCM of phase i by α_i Δr_ecmp (5.64), with α_i from a backward recursion (5.65).
Choosing Δr_ecmp = Δξ/α_FA (5.67) makes the adjusted plan start its first affected phase
FA exactly at the DCM that the current error Δξ = ξ − ξ_ref,1 predicts there (5.66).

Two generalisations of (5.65), both exact for the planner in :mod:`.planner`: a waypoint may
move by a fraction v ∈ [0, 1] of Δr_ecmp (a double-support midpoint between a fixed and a
moved foot moves by half), given separately for the start and end waypoint of each phase;
and the recursion starts from the terminal constraint, α after the last phase = v of its
end waypoint, since the DCM comes to rest on that (moved) waypoint. The thesis's α_{n_c} = 0
and the factor v_{adj,i+1} on α_{i+1} give the same gains when the adjustable contacts are
the trailing ones and the last contact is not moved.

Point feet: only the leg direction is actuated, so the DCM error cannot be corrected
within a stance. The state is predicted to the next touchdown, the constant VRP that would
carry the predicted DCM to the planned end-of-step DCM is found from (5.42), and the foot
goes where the line from the predicted CoM through that VRP's eCMP meets the ground.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from footfall._checks import as_array
from footfall._typing import FloatArray
from footfall.errors import RankDeficientError
from footfall.footsteps import Terrain, TransitionPhase
from footfall.walking.planner import phase_shape


def adjustment_gains(
    phases: tuple[TransitionPhase, ...],
    start_weights: npt.ArrayLike,
    end_weights: npt.ArrayLike,
    b: float,
) -> FloatArray:
    """Return α_i of (5.65) for each phase [-], shape (n,).

    Parameters
    ----------
    phases
        The previewed phases, current first.
    start_weights, end_weights
        v of each phase's start and end eCMP waypoint: the fraction of Δr_ecmp by which
        it moves, shape (n,).
    b
        DCM time constant [s].
    """
    v_start = as_array(start_weights, "start_weights", (len(phases),))
    v_end = as_array(end_weights, "end_weights", (len(phases),))
    alpha = np.empty(len(phases))
    following = v_end[-1]  # terminal constraint: ξ_end of the last phase moves with it
    for i in range(len(phases) - 1, -1, -1):
        eps0, s0 = phase_shape(0.0, phases[i].duration, b)
        alpha[i] = v_start[i] + eps0 * (following - v_start[i]) + s0 * (v_end[i] - v_start[i])
        following = alpha[i]
    return alpha


def step_adjustment(dcm_error: npt.ArrayLike, alpha_first_affected: float) -> FloatArray:
    """Return Δr_ecmp = Δξ/α_FA [m] (5.67) for the current DCM error Δξ [m].

    Raises
    ------
    RankDeficientError
        α_FA is zero: the adjustable waypoints do not influence the affected DCM.
    """
    if abs(alpha_first_affected) < 1e-12:
        raise RankDeficientError("α_FA = 0: the adjustable contacts cannot move the DCM plan")
    return as_array(dcm_error, "dcm_error", (3,)) / alpha_first_affected


def constant_vrp_between(
    initial_dcm: FloatArray, final_dcm: FloatArray, duration: float, b: float
) -> FloatArray:
    """Return the constant VRP [m] that moves the DCM from ``initial_dcm`` to ``final_dcm``.

    (5.42) with r_vrp,ini = r_vrp,end (so s₀ drops out), solved for the VRP.
    """
    eps0 = math.exp(-duration / b)
    return (initial_dcm - eps0 * final_dcm) / (1.0 - eps0)


def point_foot_target(
    predicted_com: FloatArray,
    predicted_dcm: FloatArray,
    final_dcm: FloatArray,
    duration: float,
    b: float,
    dz_vrp: float,
    terrain: Terrain,
    vrp_shift: npt.ArrayLike = (0.0, 0.0, 0.0),
) -> FloatArray:
    """Return the adjusted foothold of Fig. 5.10 [m].

    Parameters
    ----------
    predicted_com, predicted_dcm
        x_ini,est,2 and ξ_ini,est,2 at the coming touchdown [m].
    final_dcm
        ξ_ref,end,2, the planned DCM at the end of the coming step [m].
    duration
        T₂, the duration of the coming step [s].
    vrp_shift
        −(b²/m) F̂ [m] when leaning into an estimated force F̂ (5.78): the DCM aims at the
        shifted final DCM, and the eCMP is the VRP less Δz_vrp and less the shift, since
        the perturbation supplies part of the total force (5.77).

    Raises
    ------
    InvalidInputError
        The line from the CoM through the ideal eCMP does not meet the ground.
    """
    shift = as_array(vrp_shift, "vrp_shift", (3,))
    vrp = constant_vrp_between(predicted_dcm, final_dcm + shift, duration, b)
    ecmp = vrp - np.array([0.0, 0.0, dz_vrp]) - shift
    return terrain.intersect_ray(predicted_com, ecmp)
