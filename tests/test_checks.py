"""The shared input checks: shapes and finiteness, with the named exceptions."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from footfall._checks import as_array
from footfall.errors import NonFiniteValueError, ShapeMismatchError


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
@pytest.mark.parametrize("shape", [(3,), (2, 3)])
def test_non_finite_entries_are_refused_anywhere(bad: float, shape: tuple[int, ...]) -> None:
    for index in np.ndindex(shape):
        value = np.ones(shape)
        value[index] = bad
        with pytest.raises(NonFiniteValueError):
            as_array(value, "value", shape)


def test_huge_finite_values_are_accepted() -> None:
    """Their squares overflow; the entry-by-entry check must still accept them."""
    value = np.array([1e300, -1e300, 1.0])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # numpy's overflow notice
        np.testing.assert_array_equal(as_array(value, "value", (3,)), value)


def test_infinity_is_accepted_where_allowed_but_nan_never() -> None:
    limits = as_array([-np.inf, np.inf], "limits", (2,), allow_infinite=True)
    assert np.isinf(limits).all()
    with pytest.raises(NonFiniteValueError, match="NaN"):
        as_array([np.nan, 1.0], "limits", (2,), allow_infinite=True)


def test_shape_mismatch_names_the_argument_and_shapes() -> None:
    with pytest.raises(ShapeMismatchError, match=r"velocity must have shape \(3,\), got \(4,\)"):
        as_array(np.zeros(4), "velocity", (3,))
    assert as_array(np.zeros((5, 3)), "points", (None, 3)).shape == (5, 3)
