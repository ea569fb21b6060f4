"""The toolbox of thesis chapter 3.

Polynomials, pole placement, constraint attractors, quaternions, quaternion splines and
tracking, pseudo-inverses and null spaces. numpy and scipy, and the compiled core for the
scalar polynomial rows and blend weights (:func:`time_vector`, :func:`quintic_blend_weights`)
that the reduced models' compiled ticks use too; everything else in footfall builds on it.
"""

from __future__ import annotations

from footfall._build import require_current_core
from footfall.math.constraint_attractor import (
    AccelerationBounds,
    AttractorPoles,
    MotionLimits,
    acceleration_bounds,
    feasible_acceleration,
)
from footfall.math.null_space import (
    ReducedNullSpace,
    damped_pseudo_inverse,
    null_space_projector,
    reduced_null_space,
    right_pseudo_inverse,
)
from footfall.math.pole_placement import closed_loop_matrix, pole_placement_gains
from footfall.math.polynomial import (
    BoundaryCondition,
    Polynomial,
    TrajectoryPoint,
    quintic_blend,
    quintic_blend_weights,
    time_vector,
)
from footfall.math.quaternion import (
    IDENTITY,
    angular_acceleration,
    angular_velocity,
    arc_length,
    as_quaternion,
    conjugate,
    e_matrix,
    from_axis_angle,
    from_rotation_matrix,
    from_rotation_vector,
    mapping_matrix,
    multiply,
    quaternion_acceleration,
    quaternion_velocity,
    relative,
    rotation_angle,
    skew,
    to_rotation_matrix,
)
from footfall.math.quaternion_spline import (
    QuaternionPoint,
    QuaternionSpline,
    project_to_unit_sphere,
    shortest_path_waypoints,
)
from footfall.math.quaternion_tracking import (
    QuaternionGains,
    angular_acceleration_command,
    closer_antipode,
    regulation_acceleration,
    tracking_acceleration,
)

require_current_core()  # the toolbox computes some of its formulas there

__all__ = [
    "IDENTITY",
    "AccelerationBounds",
    "AttractorPoles",
    "BoundaryCondition",
    "MotionLimits",
    "Polynomial",
    "QuaternionGains",
    "QuaternionPoint",
    "QuaternionSpline",
    "ReducedNullSpace",
    "TrajectoryPoint",
    "acceleration_bounds",
    "angular_acceleration",
    "angular_acceleration_command",
    "angular_velocity",
    "arc_length",
    "as_quaternion",
    "closed_loop_matrix",
    "closer_antipode",
    "conjugate",
    "damped_pseudo_inverse",
    "e_matrix",
    "feasible_acceleration",
    "from_axis_angle",
    "from_rotation_matrix",
    "from_rotation_vector",
    "mapping_matrix",
    "multiply",
    "null_space_projector",
    "pole_placement_gains",
    "project_to_unit_sphere",
    "quaternion_acceleration",
    "quaternion_velocity",
    "quintic_blend",
    "quintic_blend_weights",
    "reduced_null_space",
    "regulation_acceleration",
    "relative",
    "right_pseudo_inverse",
    "rotation_angle",
    "shortest_path_waypoints",
    "skew",
    "time_vector",
    "to_rotation_matrix",
    "tracking_acceleration",
]
