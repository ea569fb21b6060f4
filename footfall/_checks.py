"""Input checks shared by the package: shapes, finiteness, positivity.

They turn bad input into the named exceptions of :mod:`footfall.errors` with messages that
say which argument was wrong and how.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from footfall._typing import FloatArray
from footfall.errors import (
    InvalidDurationError,
    InvalidInputError,
    NonFiniteValueError,
    ShapeMismatchError,
)


def as_array(
    value: npt.ArrayLike,
    name: str,
    shape: tuple[int | None, ...] | None = None,
    *,
    allow_infinite: bool = False,
) -> FloatArray:
    """Return ``value`` as a float64 array after checking its shape and values.

    Parameters
    ----------
    value
        Anything numpy can turn into a float array.
    name
        The argument's name, used in error messages.
    shape
        Required shape; ``None`` entries accept any length along that axis.
    allow_infinite
        Accept ±inf (for example an absent joint limit); NaN is always refused.

    Raises
    ------
    ShapeMismatchError
        The array does not have ``shape``.
    NonFiniteValueError
        The array holds NaN, or infinity where it is not allowed.
    """
    try:
        array = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as error:
        raise InvalidInputError(f"{name} must be numeric, got {value!r}") from error
    if (
        shape is not None
        and array.shape != shape  # fast path: the exact shape
        and (
            array.ndim != len(shape)
            or any(want not in (None, got) for got, want in zip(array.shape, shape, strict=True))
        )
    ):
        dims = ["n" if s is None else str(s) for s in shape]
        wanted = "(" + ", ".join(dims) + ("," if len(dims) == 1 else "") + ")"
        raise ShapeMismatchError(f"{name} must have shape {wanted}, got {array.shape}")
    if allow_infinite:
        if np.isnan(array).any():
            raise NonFiniteValueError(f"{name} contains NaN: {array}")
    elif not all_finite(array):
        raise NonFiniteValueError(f"{name} must be finite, got {array}")
    return array


def all_finite(array: FloatArray) -> bool:
    """Return whether every entry is finite.

    Σ x² is finite exactly when every x is, unless it overflows (|x| ≳ 1e154, where numpy
    warns of the overflow), so only a non-finite sum is confirmed entry by entry. One dot
    product instead of a ufunc and a reduction: twice as fast on the small arrays of a
    control tick, where these checks run some forty times (``ndarray.dot``, the BLAS
    product of ``@`` at half its call cost on such arrays).
    """
    flat = array.ravel()
    return math.isfinite(flat.dot(flat)) or bool(np.isfinite(flat).all())


def as_scalar(value: float, name: str) -> float:
    """Return ``value`` as a finite float.

    Raises
    ------
    NonFiniteValueError
        ``value`` is NaN or infinite.
    """
    if isinstance(value, float | int) and math.isfinite(value):  # the common case, fast
        return float(value)
    return float(as_array(value, name, shape=()))


def as_positive_duration(value: float, name: str) -> float:
    """Return ``value`` [s] as a float after checking that it is finite and positive.

    Raises
    ------
    InvalidDurationError
        ``value`` is zero or negative.
    """
    duration = as_scalar(value, name)
    if duration <= 0.0:
        raise InvalidDurationError(f"{name} must be positive, got {duration} s")
    return duration


def as_increasing_times(value: npt.ArrayLike, name: str) -> FloatArray:
    """Return a 1-D array of strictly increasing, finite times [s].

    Raises
    ------
    InvalidDurationError
        Two consecutive times are equal or decrease.
    """
    times = as_array(value, name, shape=(None,))
    if np.any(np.diff(times) <= 0.0):
        raise InvalidDurationError(
            f"{name} must be strictly increasing (every segment needs a positive duration), "
            f"got {times}"
        )
    return times
