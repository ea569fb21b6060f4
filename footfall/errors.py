"""Exceptions raised by footfall.

Every error footfall raises on purpose derives from :class:`FootfallError`, so a caller can
catch them all in one place. The subclasses that describe bad input also derive from
:class:`ValueError`, the exception Python users expect for a bad argument.
"""

from __future__ import annotations


class FootfallError(Exception):
    """Root of all footfall exceptions."""


class InvalidInputError(FootfallError, ValueError):
    """An argument has the wrong type, shape or value."""


class ShapeMismatchError(InvalidInputError):
    """An array does not have the shape a function needs."""


class NonFiniteValueError(InvalidInputError):
    """An array holds NaN or infinity where finite numbers are needed."""


class InvalidDurationError(InvalidInputError):
    """A duration is not positive, or times are not strictly increasing."""


class InvalidGainError(InvalidInputError):
    """A gain or eigenvalue set cannot give the requested (real, stable) closed loop."""


class NotUnitQuaternionError(InvalidInputError):
    """A quaternion that must have unit length (3.15) does not."""


class NotRotationMatrixError(InvalidInputError):
    """A matrix that must be a rotation (orthonormal, det 1) is not."""


class SingularBoundaryConditionsError(FootfallError):
    """Boundary conditions do not determine a unique polynomial: T_c of (3.3) is singular."""


class RankDeficientError(FootfallError):
    """A task matrix lacks the full row rank a pseudo-inverse or null space needs."""


class DegenerateQuaternionError(FootfallError):
    """A non-unit quaternion is too close to zero to be projected onto the unit sphere."""


class ScenarioError(InvalidInputError):
    """A scenario file is missing, malformed, or names an unknown or ill-typed key."""


class OutputError(InvalidInputError):
    """An output path cannot be written: no folder can be made there, or a file is in the way."""


class InfeasibleGaitError(FootfallError):
    """A running plan has no real solution, e.g. an apex the stance cannot reach (6.17)."""


class UnknownRobotError(InvalidInputError):
    """No robot description of that name exists."""


class RobotModelError(FootfallError):
    """A robot's files are missing or do not match its description (e.g. a foot frame)."""


class SimulationDivergedError(FootfallError):
    """The physics simulation became unstable (MuJoCo reported bad accelerations)."""


class RobotDescriptionError(RobotModelError, InvalidInputError):
    """A robot description file is missing, malformed, or names an unknown or ill-typed key."""


class InertiaError(RobotModelError):
    """A URDF's link inertias describe no rigid body MuJoCo accepts (see footfall.robot.inertia)."""


class SolverNotFoundError(InvalidInputError):
    """No QP backend of that name is registered or installed."""


class StaleBuildError(FootfallError, ImportError):
    """The compiled core is older than its C++ sources (an editable install not rebuilt)."""
