"""Boundary-condition polynomials (thesis Sec. 3.1) and the quintic point-to-point blend.

A polynomial of order n, f(t) = t(t)ᵀ p with t(t) = [1, t, ..., tⁿ]ᵀ (3.1), has derivatives
f⁽ᵈ⁾(t) = t⁽ᵈ⁾(t)ᵀ p (3.2) that are linear in p, so n + 1 boundary conditions on values or
derivatives at arbitrary times stack into T_c p = f_c (3.3) and give p = T_c⁻¹ f_c (3.4).

Numerics: T_c is a Vandermonde-like matrix whose condition number grows like (t_max)ⁿ. We
solve and evaluate in the normalised time τ = (t − t₀)/s ∈ [−1, 1], with t₀ the midpoint
and s the half span of the condition times. This is (3.1) after an exact affine change of
variable (d/dt = s⁻¹ d/dτ), so the same conditions hold; T_c stays well conditioned for any
time offset and scale.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
import numpy.typing as npt

from footfall import _core
from footfall._checks import as_array, as_positive_duration
from footfall._typing import FloatArray
from footfall.errors import InvalidInputError, SingularBoundaryConditionsError

# T_c with a larger condition number (in normalised time) does not determine p reliably.
_MAX_CONDITION_NUMBER = 1e10


class BoundaryCondition(NamedTuple):
    """One row of (3.3): the ``derivative``-th derivative of f equals ``value`` at ``time``.

    ``value`` is a scalar or an array; all conditions of one polynomial share its shape.
    """

    time: float
    derivative: int
    value: npt.ArrayLike


class TrajectoryPoint(NamedTuple):
    """Value and first two time derivatives of a trajectory at one instant."""

    position: FloatArray
    velocity: FloatArray
    acceleration: FloatArray


def _time_matrix(tau: FloatArray, derivatives: npt.NDArray[np.int_], order: int) -> FloatArray:
    """Rows t⁽ᵈⁱ⁾(τᵢ)ᵀ of (3.3) for 1-D τ and d of equal length; d > n gives a zero row."""
    rows: FloatArray = _core.time_matrix(
        np.ascontiguousarray(tau, dtype=np.float64), derivatives.astype(np.int32), order
    )
    return rows


def time_vector(t: npt.ArrayLike, order: int, derivative: int = 0) -> FloatArray:
    """Return t⁽ᵈ⁾(t), the d-th time derivative of [1, t, ..., tⁿ] (3.1)–(3.2).

    Entry k is k!/(k−d)! t^(k−d) for k ≥ d and 0 otherwise.

    Parameters
    ----------
    t
        Evaluation time(s); any shape S.
    order
        Polynomial order n ≥ 0.
    derivative
        Derivative order d ≥ 0.

    Returns
    -------
    FloatArray
        Shape S + (n + 1,).
    """
    if order < 0 or derivative < 0:
        raise InvalidInputError(f"order and derivative must be >= 0, got {order}, {derivative}")
    if isinstance(t, float | int):  # planners call this in their inner loops: the compiled one
        row: FloatArray = _core.time_vector(float(t), order, derivative)
        return row
    times = np.asarray(t, dtype=np.float64)
    flat = times.reshape(-1)
    rows = _time_matrix(flat, np.full(flat.size, derivative), order)
    return rows.reshape((*times.shape, order + 1))


@dataclass(frozen=True)
class Polynomial:
    """A (possibly vector-valued) polynomial in the normalised time τ = (t − t₀)/s.

    Build one with :meth:`from_boundary_conditions`; evaluate with :meth:`evaluate`.

    Attributes
    ----------
    coefficients
        Parameters p of (3.1) in τ, ascending powers; shape (n + 1,) + value shape.
    time_offset
        t₀ [s].
    time_scale
        s [s], positive.
    """

    coefficients: FloatArray
    time_offset: float = 0.0
    time_scale: float = 1.0

    @classmethod
    def from_boundary_conditions(cls, conditions: Sequence[BoundaryCondition]) -> Polynomial:
        """Return the unique polynomial of order n = len(conditions) − 1 meeting them.

        Implements (3.3)–(3.4).

        Raises
        ------
        SingularBoundaryConditionsError
            The conditions do not determine the polynomial (T_c singular), for example two
            conditions on the same derivative at the same time.
        InvalidInputError
            No conditions, a negative derivative order, non-finite or mismatched values.
        """
        if len(conditions) == 0:
            raise InvalidInputError("at least one boundary condition is needed")
        times = as_array([c.time for c in conditions], "boundary condition times")
        if any(int(c.derivative) != c.derivative for c in conditions):
            raise InvalidInputError("derivative orders must be integers")
        derivatives = np.array([int(c.derivative) for c in conditions])
        if derivatives.min() < 0:
            raise InvalidInputError(f"derivative orders must be >= 0, got {derivatives}")
        shapes = [np.shape(c.value) for c in conditions]
        if len(set(shapes)) > 1:
            raise InvalidInputError(f"all boundary values must share one shape, got {shapes}")
        values = as_array(np.array([c.value for c in conditions]), "boundary condition values")
        return cls.through(times, derivatives, values)

    @classmethod
    def through(
        cls, times: FloatArray, derivatives: npt.NDArray[np.int_], values: FloatArray
    ) -> Polynomial:
        """:meth:`from_boundary_conditions` of conditions given as checked arrays.

        ``times`` [s] (k,), float; ``derivatives`` (k,), integers ≥ 0; ``values`` (k, ...)
        finite, float. For planners that build their conditions themselves (a swing foot's,
        re-planned every tick); the compiled core solves (3.3)–(3.4) in the normalised time
        τ = (t − t₀)/s, t₀ and s the middle and half the span of the times.

        Raises
        ------
        SingularBoundaryConditionsError
            The conditions do not determine the polynomial.
        NonFiniteValueError, InvalidInputError
            A non-finite time or value; arrays of different lengths, a negative order.
        """
        value_shape = values.shape[1:]
        order = len(times) - 1
        coefficients, offset, scale, condition_number = _core.polynomial_through(
            times, derivatives.astype(np.int32), values.reshape(order + 1, -1)
        )
        if not math.isfinite(condition_number) or condition_number > _MAX_CONDITION_NUMBER:
            listed = ", ".join(f"f^({d})(t={t:g})" for t, d in zip(times, derivatives, strict=True))
            raise SingularBoundaryConditionsError(
                f"boundary conditions {listed} do not determine an order-{order} polynomial "
                f"(cond(T_c) = {condition_number:.3g})"
            )
        return cls(coefficients.reshape((order + 1, *value_shape)), offset, scale)

    @property
    def order(self) -> int:
        """Polynomial order n."""
        return int(self.coefficients.shape[0]) - 1

    def evaluate(self, t: npt.ArrayLike, derivative: int = 0) -> FloatArray:
        """Return f⁽ᵈ⁾(t) (3.2).

        Parameters
        ----------
        t
            Time(s) [s]; any shape S.
        derivative
            Derivative order d ≥ 0.

        Returns
        -------
        FloatArray
            Shape S + value shape, in [value unit]/[s]ᵈ.

        Raises
        ------
        InvalidInputError
            A negative derivative order.
        """
        if derivative < 0:
            raise InvalidInputError(f"derivative order must be >= 0, got {derivative}")
        times = np.asarray(t, dtype=np.float64)
        values = _core.polynomial_values(
            self._columns(), self.time_offset, self.time_scale, times.reshape(-1), derivative
        )
        return values.reshape(times.shape + self.coefficients.shape[1:])

    def sample(self, t: npt.ArrayLike) -> TrajectoryPoint:
        """Return value, first and second derivative at ``t``.

        At one time (a controller's tick) one compiled call gives all three
        (:meth:`sample_rows`).
        """
        if not isinstance(t, float | int):
            return TrajectoryPoint(self.evaluate(t, 0), self.evaluate(t, 1), self.evaluate(t, 2))
        rows = self.sample_rows(t)
        shape = self.coefficients.shape[1:]
        return TrajectoryPoint(*(row.reshape(shape) for row in rows))

    def sample_rows(self, t: float) -> FloatArray:
        """Return f, ḟ, f̈ at one time ``t`` [s] as rows, shape (3, k), k values per row.

        A vector-valued polynomial's rows are its values; a scalar one has k = 1.
        """
        rows: FloatArray = _core.polynomial_sample(
            self._columns(), self.time_offset, self.time_scale, float(t)
        )
        return rows

    def _columns(self) -> FloatArray:
        """Return the coefficients as (n + 1) × k, one column per entry of the value."""
        return self.coefficients.reshape(self.coefficients.shape[0], -1)


def quintic_blend_weights(t: float, duration: float) -> tuple[float, float, float]:
    """Return the blend weight w(t) = τ³(10 − 15τ + 6τ²), τ = t/T, and its two derivatives.

    The shape function of (5.34)–(5.36): x(t) = x₀ + w(t)(x₁ − x₀), ẇ = 30τ²(1 − τ)²/T,
    ẅ = 60τ(1 − 3τ + 2τ²)/T². Held at 0 before and at 1 after [0, T]. For scalars, without
    input checks: the fast path of :func:`quintic_blend`, computed by the compiled core (the
    DCM reference evaluates it every tick there).
    """
    return _core.quintic_blend_weights(float(t), float(duration))


def quintic_blend(
    t: npt.ArrayLike, duration: float, start: npt.ArrayLike, end: npt.ArrayLike
) -> TrajectoryPoint:
    """Return the quintic blend from ``start`` to ``end`` over ``duration`` at time ``t``.

    Implements (5.34)–(5.36): with τ = t/T,

    .. math::
        x(t) = x_0 + τ^3 (10 − 15τ + 6τ^2)(x_1 − x_0),

    which meets the boundary conditions (5.37): zero velocity and acceleration at both ends.
    Outside [0, T] the blend holds its end points (at rest), so the result is C2 for all t.
    The weights are :func:`quintic_blend_weights`' at each instant (the compiled core's).

    Parameters
    ----------
    t
        Time(s) since the start of the blend [s]; scalar or shape (k,).
    duration
        T [s], positive.
    start, end
        Points x₀ and x₁, any shape P.

    Returns
    -------
    TrajectoryPoint
        Arrays of shape t.shape + P.
    """
    T = as_positive_duration(duration, "duration")
    x0 = as_array(start, "start")
    x1 = as_array(end, "end")
    if x0.shape != x1.shape:
        raise InvalidInputError(f"start and end must share one shape, got {x0.shape}, {x1.shape}")
    times = as_array(t, "t")
    rows = _core.quintic_blend_weight_rows(np.ascontiguousarray(times.reshape(-1)), T)
    w, w_dot, w_ddot = (
        rows[:, k].reshape(times.shape)[(...,) + (np.newaxis,) * x0.ndim] for k in range(3)
    )
    delta = x1 - x0
    return TrajectoryPoint(x0 + w * delta, w_dot * delta, w_ddot * delta)  # (5.34)–(5.36)
