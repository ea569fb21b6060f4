import numpy as np
import pytest

from footfall.errors import InvalidGainError, InvalidInputError, ShapeMismatchError
from footfall.math import (
    AttractorPoles,
    MotionLimits,
    acceleration_bounds,
    feasible_acceleration,
)

LIMITS = MotionLimits.symmetric_velocity(
    position_lower=[-1.0, -0.5, -2.0, 0.0],
    position_upper=[1.0, 0.3, 0.1, 2.5],
    velocity_max=[2.0, 5.0, 1.0, 3.0],
)
POLES = AttractorPoles(position=(-20.0, -30.0), velocity=-50.0)

# Discretisation bound: for the semi-implicit Euler step below, the discrete position
# attractor has eigenvalues close to 1 + λᵢ dt and determinant 1 + (λ₁ + λ₂) dt, the velocity
# attractor the eigenvalue 1 + λ_vel dt. With these poles and steps all are real and in
# (0, 1), so each attractor approaches its limit without crossing it; only rounding
# remains. (Much faster poles, |λ₁ + λ₂| dt near 1, do overshoot.)
ROUNDING = 1e-9


def simulate_double_integrator(
    desired: np.ndarray, dt: float, limits: MotionLimits = LIMITS
) -> tuple[np.ndarray, np.ndarray]:
    """Integrate q̈ = q̈_feas(q̈_des) with semi-implicit Euler; return q and q̇ histories."""
    q = 0.5 * (np.maximum(limits.position_lower, -5) + np.minimum(limits.position_upper, 5))
    qd = np.zeros_like(q)
    qs, qds = [], []
    for qdd_des in desired:
        bounds = acceleration_bounds(q, qd, limits, POLES)
        assert np.all(bounds.lower <= bounds.upper)
        qd = qd + dt * feasible_acceleration(qdd_des, bounds)
        q = q + dt * qd
        qs.append(q)
        qds.append(qd)
    return np.array(qs), np.array(qds)


@pytest.mark.parametrize("dt", [1e-3, 5e-3])
def test_aggressive_bang_bang_command_never_leaves_the_limits(dt: float) -> None:
    assert abs(sum(POLES.position)) * dt < 1.0
    assert abs(POLES.velocity) * dt < 1.0
    steps = int(20.0 / dt)
    t = dt * np.arange(steps)[:, None]
    desired = 1e4 * np.sign(np.sin(2 * np.pi * t * np.array([0.3, 0.7, 0.2, 0.45])))
    q, qd = simulate_double_integrator(desired, dt)
    assert np.all(q <= LIMITS.position_upper + ROUNDING)
    assert np.all(q >= LIMITS.position_lower - ROUNDING)
    assert np.all(qd <= LIMITS.velocity_upper + ROUNDING)
    assert np.all(qd >= LIMITS.velocity_lower - ROUNDING)
    # The command was aggressive enough to reach every limit closely.
    assert np.all(q.max(axis=0) > LIMITS.position_upper - 1e-3)
    assert np.all(q.min(axis=0) < LIMITS.position_lower + 1e-3)


def test_random_aggressive_commands_never_leave_the_limits() -> None:
    rng = np.random.default_rng(7)
    desired = rng.normal(scale=3e3, size=(20000, 4))
    q, qd = simulate_double_integrator(desired, 1e-3)
    assert np.all((q <= LIMITS.position_upper + ROUNDING) & (q >= LIMITS.position_lower - ROUNDING))
    assert np.all(np.abs(qd) <= LIMITS.velocity_upper + ROUNDING)


def test_without_attractors_the_same_command_violates_the_limits() -> None:
    # Control experiment: the test above would fail if the attractors did nothing.
    dt, q, qd = 1e-3, np.zeros(4), np.zeros(4)
    peak = 0.0
    for k in range(2000):
        qd = qd + dt * 1e4 * np.sign(np.sin(2 * np.pi * 0.3 * k * dt))
        q = q + dt * qd
        peak = max(peak, float(np.max(q - LIMITS.position_upper)))
    assert peak > 1.0


def test_far_from_the_limits_the_desired_acceleration_is_untouched() -> None:
    rng = np.random.default_rng(1)
    limits = MotionLimits.symmetric_velocity([-1.0] * 5, [1.0] * 5, [4.0] * 5)
    for _ in range(200):
        q = rng.uniform(-0.5, 0.5, 5)
        qd = rng.uniform(-0.5, 0.5, 5)
        desired = rng.uniform(-20.0, 20.0, 5)
        bounds = acceleration_bounds(q, qd, limits, POLES)
        np.testing.assert_array_equal(feasible_acceleration(desired, bounds), desired)


def test_bounds_equal_3_11_and_3_12_where_those_are_consistent() -> None:
    rng = np.random.default_rng(2)
    k_p, k_d = -600.0, -50.0  # −λ₁λ₂ and λ₁ + λ₂ of POLES
    consistent_cases = 0
    for _ in range(500):
        q = rng.uniform(LIMITS.position_lower - 0.2, LIMITS.position_upper + 0.2)
        qd = rng.uniform(-6.0, 6.0, 4)
        pos_lo = k_p * (q - LIMITS.position_lower) + k_d * qd
        pos_hi = k_p * (q - LIMITS.position_upper) + k_d * qd
        vel_lo = -50.0 * (qd - LIMITS.velocity_lower)
        vel_hi = -50.0 * (qd - LIMITS.velocity_upper)
        lower, upper = np.maximum(pos_lo, vel_lo), np.minimum(pos_hi, vel_hi)  # (3.11)–(3.12)
        bounds = acceleration_bounds(q, qd, LIMITS, POLES)
        assert np.all(bounds.lower <= bounds.upper)
        ok = lower <= upper
        consistent_cases += int(ok.sum())
        np.testing.assert_allclose(bounds.lower[ok], lower[ok], rtol=1e-12)
        np.testing.assert_allclose(bounds.upper[ok], upper[ok], rtol=1e-12)
        # Where they cross, position limits win: the bounds stay inside the position ACAs.
        assert np.all(bounds.lower[~ok] >= pos_lo[~ok])
        assert np.all(bounds.upper[~ok] <= pos_hi[~ok])
    assert 0 < consistent_cases < 2000


def test_infinite_limits_bound_nothing() -> None:
    limits = MotionLimits.symmetric_velocity([-np.inf], [np.inf], [np.inf])
    bounds = acceleration_bounds([3.0], [100.0], limits)
    assert bounds.lower[0] == -np.inf
    assert bounds.upper[0] == np.inf


def test_bad_input_raises_named_errors() -> None:
    with pytest.raises(InvalidGainError, match="negative"):
        AttractorPoles(position=(-1.0, 2.0))
    with pytest.raises(InvalidInputError, match="below"):
        MotionLimits.symmetric_velocity([1.0], [0.0], [1.0])
    with pytest.raises(ShapeMismatchError, match="same length"):
        MotionLimits(np.zeros(2), np.ones(3), -np.ones(2), np.ones(2))
    with pytest.raises(ShapeMismatchError, match="shape"):
        acceleration_bounds(np.zeros(3), np.zeros(4), LIMITS)
    with pytest.raises(InvalidInputError):
        acceleration_bounds([np.nan, 0, 0, 0], np.zeros(4), LIMITS)
