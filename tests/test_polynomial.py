import numpy as np
import pytest

from footfall.errors import (
    InvalidDurationError,
    InvalidInputError,
    NonFiniteValueError,
    SingularBoundaryConditionsError,
)
from footfall.math import BoundaryCondition, Polynomial, quintic_blend, time_vector

RNG = np.random.default_rng(3)

# Mixed condition sets: (time, derivative) pairs that determine a polynomial.
CONDITION_SETS = [
    [(0.0, 0), (0.0, 1), (1.0, 0), (1.0, 1)],  # cubic, Hermite
    [(0.0, 0), (0.0, 1), (0.0, 2), (0.7, 0), (0.7, 1), (0.7, 2)],  # quintic
    [(0.2, 0), (0.5, 1), (0.9, 2), (1.3, 0), (2.0, 0)],  # scattered mixed orders
    [(0.0, 0), (0.0, 1), (0.3, 0), (0.8, 2), (1.5, 0), (1.5, 1), (1.5, 2)],  # order 6
]


@pytest.mark.parametrize("pairs", CONDITION_SETS)
@pytest.mark.parametrize("offset", [0.0, 1000.0])
def test_every_boundary_condition_is_met(pairs: list[tuple[float, int]], offset: float) -> None:
    values = RNG.normal(size=(len(pairs), 3))
    conditions = [
        BoundaryCondition(t + offset, d, v) for (t, d), v in zip(pairs, values, strict=True)
    ]
    polynomial = Polynomial.from_boundary_conditions(conditions)
    assert polynomial.order == len(pairs) - 1
    for (t, d), v in zip(pairs, values, strict=True):
        np.testing.assert_allclose(polynomial.evaluate(t + offset, d), v, rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize("pairs", CONDITION_SETS)
def test_derivatives_match_finite_differences(pairs: list[tuple[float, int]]) -> None:
    conditions = [BoundaryCondition(t, d, RNG.normal()) for t, d in pairs]
    polynomial = Polynomial.from_boundary_conditions(conditions)
    h = 1e-5
    for t in np.linspace(-0.5, 2.5, 13):
        for d in range(3):
            central = (polynomial.evaluate(t + h, d) - polynomial.evaluate(t - h, d)) / (2 * h)
            scale = 1.0 + abs(float(polynomial.evaluate(t, d + 1)))
            assert abs(polynomial.evaluate(t, d + 1) - central) < 1e-6 * scale


def test_scalar_polynomial_agrees_with_numpy_fit_through_points() -> None:
    times = np.array([0.0, 0.4, 1.1, 1.7, 2.5])
    values = RNG.normal(size=5)
    polynomial = Polynomial.from_boundary_conditions(
        [BoundaryCondition(t, 0, v) for t, v in zip(times, values, strict=True)]
    )
    reference = np.polynomial.Polynomial.fit(times, values, deg=4)
    grid = np.linspace(0.0, 2.5, 50)
    np.testing.assert_allclose(polynomial.evaluate(grid), reference(grid), atol=1e-10)
    assert polynomial.evaluate(grid).shape == (50,)


def test_time_vector_is_the_derivative_of_powers() -> None:
    assert time_vector(2.0, 3).tolist() == [1.0, 2.0, 4.0, 8.0]
    assert time_vector(2.0, 3, derivative=1).tolist() == [0.0, 1.0, 4.0, 12.0]
    assert time_vector(0.0, 3, derivative=2).tolist() == [0.0, 0.0, 2.0, 0.0]
    assert time_vector(1.0, 2, derivative=3).tolist() == [0.0, 0.0, 0.0]


def test_quintic_blend_meets_its_boundary_conditions_and_equals_the_solved_quintic() -> None:
    start, end, duration = np.array([0.1, -0.2, 0.9]), np.array([0.4, 0.3, 0.8]), 0.7
    zero = np.zeros(3)
    solved = Polynomial.from_boundary_conditions(
        [
            BoundaryCondition(0.0, 0, start),
            BoundaryCondition(0.0, 1, zero),
            BoundaryCondition(0.0, 2, zero),
            BoundaryCondition(duration, 0, end),
            BoundaryCondition(duration, 1, zero),
            BoundaryCondition(duration, 2, zero),
        ]
    )
    times = np.linspace(0.0, duration, 29)
    blend = quintic_blend(times, duration, start, end)
    for d, part in enumerate(blend):
        assert part.shape == (29, 3)
        np.testing.assert_allclose(part, solved.evaluate(times, d), atol=1e-10)
    np.testing.assert_allclose(blend.position[0], start)
    np.testing.assert_allclose(blend.position[-1], end)
    for part in (blend.velocity, blend.acceleration):
        np.testing.assert_allclose(part[[0, -1]], 0.0, atol=1e-12)


def test_quintic_blend_holds_its_end_points_outside_the_interval() -> None:
    before = quintic_blend(-0.3, 1.0, 1.0, 2.0)
    after = quintic_blend(1.5, 1.0, 1.0, 2.0)
    assert float(before.position) == 1.0
    assert float(after.position) == 2.0
    assert float(before.velocity) == 0.0
    assert float(after.acceleration) == 0.0


def test_two_values_at_one_time_are_singular() -> None:
    with pytest.raises(SingularBoundaryConditionsError, match="do not determine"):
        Polynomial.from_boundary_conditions(
            [BoundaryCondition(0.0, 0, 1.0), BoundaryCondition(0.0, 0, 2.0)]
        )


def test_conditions_on_derivatives_only_are_singular() -> None:
    # f' and f'' fix nothing about the constant term.
    with pytest.raises(SingularBoundaryConditionsError):
        Polynomial.from_boundary_conditions(
            [
                BoundaryCondition(0.0, 1, 0.0),
                BoundaryCondition(1.0, 1, 0.0),
                BoundaryCondition(1.0, 2, 0.0),
            ]
        )


def test_bad_input_raises_named_errors() -> None:
    with pytest.raises(InvalidInputError, match="at least one"):
        Polynomial.from_boundary_conditions([])
    with pytest.raises(NonFiniteValueError):
        Polynomial.from_boundary_conditions([BoundaryCondition(0.0, 0, np.nan)])
    with pytest.raises(NonFiniteValueError):
        Polynomial.from_boundary_conditions([BoundaryCondition(np.inf, 0, 1.0)])
    with pytest.raises(InvalidInputError, match="one shape"):
        Polynomial.from_boundary_conditions(
            [BoundaryCondition(0.0, 0, [1.0, 2.0]), BoundaryCondition(1.0, 0, 1.0)]
        )
    with pytest.raises(InvalidInputError, match="integers"):
        Polynomial.from_boundary_conditions([BoundaryCondition(0.0, 1.7, 1.0)])  # type: ignore[arg-type]
    with pytest.raises(InvalidInputError, match=">= 0"):
        Polynomial.from_boundary_conditions([BoundaryCondition(0.0, -1, 1.0)])
    with pytest.raises(InvalidDurationError, match="positive"):
        quintic_blend(0.1, 0.0, 0.0, 1.0)
    with pytest.raises(InvalidInputError, match="one shape"):
        quintic_blend(0.1, 1.0, [0.0, 0.0], [1.0, 1.0, 1.0])


@pytest.mark.parametrize("value_shape", [(), (2,)])
def test_a_sample_at_one_time_is_the_three_evaluations(value_shape: tuple[int, ...]) -> None:
    rng = np.random.default_rng(4)
    conditions = [
        BoundaryCondition(t, d, rng.normal(size=value_shape))
        for t, d in [(0.2, 0), (0.2, 1), (0.2, 2), (0.9, 0), (0.9, 1), (0.9, 2)]
    ]
    polynomial = Polynomial.from_boundary_conditions(conditions)
    for t in (0.2, 0.55, 0.9, 1.3):
        point = polynomial.sample(t)
        for d in range(3):
            expected = polynomial.evaluate(np.array(t), d)
            np.testing.assert_allclose(point[d], expected, rtol=1e-12, atol=1e-12)
            assert point[d].shape == value_shape
