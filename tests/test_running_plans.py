import numpy as np
import pytest
from scipy.integrate import quad, solve_ivp
from scipy.optimize import minimize_scalar

from footfall.errors import InfeasibleGaitError, InvalidDurationError, InvalidInputError
from footfall.math import BoundaryCondition, Polynomial, reduced_null_space, time_vector
from footfall.running import (
    VerticalPlan,
    apex_height,
    boundary_matrix,
    intersection_map,
    mean_intersection_map,
    relative_touchdown_height,
    spread_matrix,
    stance_maps,
    time_to_touchdown,
    touchdown_state,
)

G = 9.81
RNG = np.random.default_rng(42)


def random_stances(n: int = 5) -> list[tuple[VerticalPlan, float, float]]:
    """Random (vertical plan, floor, flight time) of plausible running stances."""
    result = []
    for _ in range(n):
        T = RNG.uniform(0.12, 0.35)
        floor = RNG.uniform(-0.1, 0.1)
        z_td = floor + RNG.uniform(0.85, 1.0)
        plan = VerticalPlan.through(z_td, RNG.uniform(-1.5, -0.2), T, z_td + RNG.uniform(0.03, 0.1))
        result.append((plan, floor, RNG.uniform(0.1, 0.3)))
    return result


def true_intersection(plan: VerticalPlan, floor: float, p: np.ndarray, t: float) -> float:
    """(6.21) from the force itself: χ − (f_χ/f_z)(z − z_floor)."""
    chi, chi_ddot = time_vector(t, 5) @ p, time_vector(t, 5, 2) @ p
    return float(chi - chi_ddot / (plan.evaluate(t, 2) + G) * (plan.evaluate(t) - floor))


def focused_parameters(plan: VerticalPlan, floor: float, flight: float, nullspace: float | None):  # type: ignore[no-untyped-def]
    B = boundary_matrix(plan.stance_time, flight)
    b = np.array([0.2, 1.8, 0.0, 0.0, 0.2 + 1.8 * (plan.stance_time + flight)])
    p0 = np.linalg.lstsq(B, b, rcond=None)[0]
    r = reduced_null_space(B).matrix[:, 0]
    return p0, r, b, B


@pytest.mark.parametrize("index", range(5))
def test_spread_matrix_6_32_equals_quadrature_of_6_30(index: int) -> None:
    plan, floor, _ = random_stances()[index]
    T = plan.stance_time
    e = mean_intersection_map(plan, floor)
    M = spread_matrix(plan, floor)

    def entry(t: float, i: int, j: int) -> float:
        k = intersection_map(plan, floor, t) - e  # (6.29)
        return float(k[i] * k[j])  # (6.30)

    numeric = np.array(
        [
            [quad(entry, 0, T, args=(i, j), epsabs=0, epsrel=1e-13)[0] / T for j in range(6)]
            for i in range(6)
        ]
    )
    assert np.abs(M - numeric).max() < 1e-9 * np.abs(numeric).max()


@pytest.mark.parametrize("index", range(5))
def test_mean_intersection_6_28_equals_quadrature_of_6_27(index: int) -> None:
    plan, floor, _ = random_stances()[index]
    T = plan.stance_time
    numeric = np.array(
        [
            quad(lambda t, j=j: intersection_map(plan, floor, t)[j], 0, T, epsrel=1e-13)[0] / T
            for j in range(6)
        ]
    )
    e = mean_intersection_map(plan, floor)
    assert np.abs(e - numeric).max() < 1e-9 * np.abs(numeric).max()


@pytest.mark.parametrize("index", range(3))
def test_intersection_map_6_26_equals_the_force_ray_of_6_21(index: int) -> None:
    plan, floor, flight = random_stances()[index]
    p0, r, _, _ = focused_parameters(plan, floor, flight, None)
    p = p0 + 0.37 * r
    for t in np.linspace(0.01, plan.stance_time - 0.01, 7):
        assert intersection_map(plan, floor, t) @ p == pytest.approx(
            true_intersection(plan, floor, p, t), abs=1e-9
        )


@pytest.mark.parametrize("index", range(3))
def test_focusing_6_35_minimises_the_true_ray_spread(index: int) -> None:
    plan, floor, flight = random_stances()[index]
    T = plan.stance_time
    p0, r, b, B = focused_parameters(plan, floor, flight, None)

    def spread(p_tilde: float) -> float:
        p = p0 + p_tilde * r
        mean = quad(lambda t: true_intersection(plan, floor, p, t), 0, T)[0] / T
        return quad(lambda t: (true_intersection(plan, floor, p, t) - mean) ** 2, 0, T)[0] / T

    M = spread_matrix(plan, floor)
    optimum = -(r @ M @ p0) / (r @ M @ r)  # (6.35)
    brute = minimize_scalar(spread, bracket=(optimum - 1.0, optimum + 1.0), tol=1e-12).x
    assert optimum == pytest.approx(brute, rel=1e-5, abs=1e-6)
    maps = stance_maps(plan, floor, flight)
    np.testing.assert_allclose(maps.focusing @ b, p0 + optimum * r, atol=1e-9)  # (6.36)
    np.testing.assert_allclose(B @ (maps.focusing @ b), b, atol=1e-9)


@pytest.mark.parametrize("seed", range(5))
def test_vertical_plan_meets_its_boundary_conditions_and_the_apex(seed: int) -> None:
    # Every condition is checked against what was asked, on the motion the plan's force
    # produces (the stance ODE integrated numerically), not on the plan's own closed forms.
    rng = np.random.default_rng(seed)
    T, z_td, zd_td = rng.uniform(0.12, 0.35), rng.uniform(0.85, 1.0), rng.uniform(-1.5, -0.2)
    apex = z_td + rng.uniform(0.03, 0.1)  # [m] asked of the next flight (6.15)
    plan = VerticalPlan.through(z_td, zd_td, T, apex)
    assert plan.evaluate(0.0, 2) == pytest.approx(-G, abs=1e-9)  # (6.9): no leg force at TD
    assert plan.evaluate(T, 2) == pytest.approx(-G, abs=1e-9)  # nor at take-off
    stance = solve_ivp(
        lambda t, s: [s[1], plan.evaluate(t, 2)], (0.0, T), [z_td, zd_td], rtol=1e-12, atol=1e-12
    )
    z_to, zd_to = stance.y[:, -1]
    np.testing.assert_allclose(plan.takeoff(), (z_to, zd_to), atol=1e-9)  # (6.12)–(6.13)
    assert zd_to > 0.0  # (6.17): the valid root takes off upwards
    flight = solve_ivp(
        lambda t, s: [s[1], -G],
        (0.0, 1.0),
        [z_to, zd_to],
        events=lambda t, s: s[1],
        rtol=1e-12,
        atol=1e-12,
    )
    assert flight.y_events[0][0][0] == pytest.approx(apex, abs=1e-9)  # (6.12)–(6.16)
    rest = VerticalPlan.through(z_td, zd_td, T, None)  # the last previewed stance
    ends = solve_ivp(
        lambda t, s: [s[1], rest.evaluate(t, 2)], (0.0, T), [z_td, zd_td], rtol=1e-12, atol=1e-12
    )
    assert ends.y[1, -1] == pytest.approx(0.0, abs=1e-9)  # ż_TO,N = 0


def test_apex_root_6_17_equals_the_general_null_space_solution() -> None:
    z_td, zd_td, T, apex = 0.95, -0.8, 0.25, 1.03
    # (6.9)–(6.11) with the toolbox's reduced null space; (6.16) is quadratic in p̃, so three
    # samples give it exactly, and its two roots are found numerically.
    rows = [
        time_vector(0.0, 4),
        time_vector(0.0, 4, 1),
        time_vector(0.0, 4, 2),
        time_vector(T, 4, 2),
    ]
    B, b = np.vstack(rows), np.array([z_td, zd_td, -G, -G])
    p0 = np.linalg.lstsq(B, b, rcond=None)[0]
    r = reduced_null_space(B).matrix[:, 0]

    def takeoff(p_tilde: float) -> tuple[float, float]:
        p = p0 + p_tilde * r
        return float(time_vector(T, 4) @ p), float(time_vector(T, 4, 1) @ p)

    samples = np.array([-100.0, 0.0, 100.0])
    quadratic = np.polyfit(samples, [apex_height(*takeoff(x)) - apex for x in samples], 2)
    roots = np.roots(quadratic).real
    upward = [x for x in roots if takeoff(x)[1] > 0.0]
    assert len(upward) == 1  # (6.17) picks the only root that takes off upwards
    np.testing.assert_allclose(
        VerticalPlan.through(z_td, zd_td, T, apex).coefficients, p0 + upward[0] * r, atol=1e-9
    )


def test_rest_plan_ends_at_zero_vertical_velocity() -> None:
    plan = VerticalPlan.through(0.95, -0.7, 0.3, None)
    assert plan.takeoff()[1] == pytest.approx(0.0, abs=1e-12)


def test_flight_preview_matches_integrated_ballistic_flight() -> None:
    x0, v0 = np.array([0.1, -0.2, 1.0]), np.array([2.0, 0.3, 0.6])
    z_td = 0.95
    state, dt = touchdown_state(x0, v0, z_td)
    numeric = solve_ivp(
        lambda t, s: [*s[3:], 0, 0, -G],
        (0, 2),
        [*x0, *v0],
        events=lambda t, s: s[2] - z_td if t > 0.01 else 1.0,
        rtol=1e-12,
        atol=1e-12,
    )
    assert dt == pytest.approx(numeric.t_events[0][0], abs=1e-9)
    np.testing.assert_allclose(state.position, numeric.y_events[0][0][:3], atol=1e-9)
    np.testing.assert_allclose(state.velocity, numeric.y_events[0][0][3:], atol=1e-9)


def test_touchdown_guard_6_8_keeps_the_flight_real() -> None:
    # A flight whose apex is below the desired touch-down height gets a lower one.
    dz = relative_touchdown_height(0.9, 0.2, 0.0, 0.95, 0.02)
    assert dz == pytest.approx(0.9 + 0.04 / (2 * G) - 0.02)
    assert time_to_touchdown(0.9, 0.2, dz) > 0.0


def test_vertical_plan_equals_the_toolbox_boundary_condition_polynomial() -> None:
    # The stance polynomial is the toolbox's boundary-condition polynomial (3.4).
    plan = VerticalPlan.through(0.95, -0.7, 0.25, 1.02)
    conditions = [
        BoundaryCondition(0.0, 0, 0.95),
        BoundaryCondition(0.0, 1, -0.7),
        BoundaryCondition(0.0, 2, -G),
        BoundaryCondition(0.25, 2, -G),
        BoundaryCondition(0.25, 0, plan.takeoff()[0]),
    ]
    polynomial = Polynomial.from_boundary_conditions(conditions)
    for t in np.linspace(0, 0.25, 6):
        assert polynomial.evaluate(t) == pytest.approx(plan.evaluate(t), abs=1e-12)


def test_bad_running_input_raises_named_errors() -> None:
    with pytest.raises(InvalidDurationError, match="positive"):
        VerticalPlan.through(0.95, -0.7, 0.0, 1.02)
    with pytest.raises(InfeasibleGaitError, match=r"\(6\.17\)"):
        VerticalPlan.through(0.95, 3.0, 0.25, 0.96)  # rising fast at touch-down, apex too low
    with pytest.raises(InfeasibleGaitError, match="below the touch-down"):
        time_to_touchdown(0.9, 0.0, 1.2)
    from footfall.running import vertical_preview

    with pytest.raises(InvalidInputError, match="above the touch-down"):
        vertical_preview(0.95, -0.5, [0, 0], [0.25, 0.25], 1.0, 0.9)


@pytest.mark.parametrize("index", range(3))
def test_boundary_rows_6_18_and_next_touchdown_6_39_evaluate_the_quintic(index: int) -> None:
    plan, floor, flight = random_stances()[index]
    T = plan.stance_time
    p = RNG.normal(size=6)
    chi = np.polynomial.Polynomial(p)
    velocity, acceleration = chi.deriv(1), chi.deriv(2)
    landing = chi(T) + flight * velocity(T)  # (6.19)
    expected = [chi(0.0), velocity(0.0), acceleration(0.0), acceleration(T), landing]
    np.testing.assert_allclose(boundary_matrix(T, flight) @ p, expected, rtol=1e-12, atol=1e-12)
    S = stance_maps(plan, floor, flight).next_touchdown
    np.testing.assert_allclose(S @ p, [landing, velocity(T)], rtol=1e-12, atol=1e-12)
