import math

import numpy as np
import pytest

from footfall.errors import InvalidInputError
from footfall.walking import DcmPlanner, phase_shape
from tests.walking_helpers import DZ_VRP, finite_sequence, point_sequence

SEQUENCE = finite_sequence()
UP = np.array([0.0, 0.0, DZ_VRP])  # VRP above eCMP (5.28)


def rk4_dcm(
    planner: DcmPlanner, t0: float, t1: float, xi0: np.ndarray, dt: float = 1e-4
) -> np.ndarray:
    """Integrate ξ̇ = (ξ − r_vrp(t))/b from t0 to t1 (either direction) with the planned VRP.

    Independent of the closed form (5.40); only the VRP reference (5.34), (5.38) is used.
    """
    lo, hi = min(t0, t1), max(t0, t1)

    def f(t: float, xi: np.ndarray) -> np.ndarray:
        return (xi - planner.reference(SEQUENCE, min(max(t, lo), hi - 1e-12)).vrp) / planner.b

    steps = round(abs(t1 - t0) / dt)
    dt = (t1 - t0) / steps
    xi, t = xi0.copy(), t0
    for _ in range(steps):
        k1 = f(t, xi)
        k2 = f(t + dt / 2, xi + dt / 2 * k1)
        k3 = f(t + dt / 2, xi + dt / 2 * k2)
        k4 = f(t + dt, xi + dt * k3)
        xi, t = xi + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4), t + dt
    return xi


def test_closed_form_dcm_solves_the_dcm_ode_over_the_whole_plan() -> None:
    # Backwards in time from the terminal constraint, where the DCM ODE is stable, across
    # all phases without reset.
    planner = DcmPlanner(DZ_VRP, preview=None)
    xi = SEQUENCE.phases[-1].ecmp_end + np.array([0.0, 0.0, DZ_VRP])
    for phase in reversed(SEQUENCE.phases):
        xi = rk4_dcm(planner, phase.end_time, phase.start_time, xi)
        assert np.linalg.norm(xi - planner.reference(SEQUENCE, phase.start_time).dcm) < 1e-6


def test_a_plan_that_starts_higher_blends_its_first_vrp_down_and_solves_the_ode() -> None:
    # A robot that walks 8 cm lower than it stands: the first phase's VRP starts at the
    # standing height and ends at Δz_vrp; the closed form still solves the DCM ODE.
    start = DZ_VRP + 0.08
    planner = DcmPlanner(DZ_VRP, preview=None, initial_dz_vrp=start)
    first = SEQUENCE.phases[0]
    np.testing.assert_allclose(
        planner.reference(SEQUENCE, first.start_time).vrp,
        first.ecmp_start + np.array([0.0, 0.0, start]),
    )
    middle = planner.reference(SEQUENCE, first.start_time + 0.5 * first.duration).vrp[2]
    assert DZ_VRP < middle - first.ecmp_start[2] < start
    for phase in SEQUENCE.phases[1:]:
        reference = planner.reference(SEQUENCE, phase.start_time + 0.3 * phase.duration)
        np.testing.assert_allclose(reference.vrp, reference.ecmp + UP)
    xi = SEQUENCE.phases[-1].ecmp_end + UP
    for phase in reversed(SEQUENCE.phases):
        xi = rk4_dcm(planner, phase.end_time, phase.start_time, xi)
        assert np.linalg.norm(xi - planner.reference(SEQUENCE, phase.start_time).dcm) < 1e-6


def test_a_start_at_the_walking_height_is_the_plain_plan_bit_for_bit() -> None:
    plain, same = DcmPlanner(DZ_VRP), DcmPlanner(DZ_VRP, initial_dz_vrp=DZ_VRP)
    for t in np.linspace(0.0, SEQUENCE.phases[-1].end_time, 37):
        a, b = plain.reference(SEQUENCE, t), same.reference(SEQUENCE, t)
        np.testing.assert_array_equal(a.dcm, b.dcm)
        np.testing.assert_array_equal(a.vrp, b.vrp)


def test_receding_horizon_reference_solves_the_ode_within_each_phase() -> None:
    planner = DcmPlanner(DZ_VRP, preview=4)
    for phase in SEQUENCE.phases[:-1]:
        start = planner.reference(SEQUENCE, phase.start_time).dcm
        xi = rk4_dcm(planner, phase.start_time, phase.end_time, start)
        assert np.linalg.norm(xi - planner.reference(SEQUENCE, phase.end_time - 1e-12).dcm) < 1e-6


def test_phase_shape_5_41_solves_its_ode() -> None:
    # ṡ = (s − w(t))/b with the quintic weight w and s(T) = 0: (5.40) for unit waypoints.
    b, T = math.sqrt(DZ_VRP / 9.81), 0.7
    h = 1e-6
    for t in np.linspace(0.01, 0.69, 9):
        tau = t / T
        w = tau**3 * (10 - 15 * tau + 6 * tau**2)
        s_dot = (phase_shape(t + h, T, b)[1] - phase_shape(t - h, T, b)[1]) / (2 * h)
        assert s_dot == pytest.approx((phase_shape(t, T, b)[1] - w) / b, abs=1e-7)
    assert phase_shape(T, T, b) == (1.0, 0.0)


def test_full_preview_reference_is_continuous_at_every_phase_boundary() -> None:
    planner = DcmPlanner(DZ_VRP, preview=None)
    for phase in SEQUENCE.phases[1:]:
        before = planner.reference(SEQUENCE, phase.start_time - 1e-10)
        after = planner.reference(SEQUENCE, phase.start_time)
        np.testing.assert_allclose(before.dcm, after.dcm, atol=1e-9)
        np.testing.assert_allclose(before.vrp, after.vrp, atol=1e-9)


def test_receding_horizon_jump_is_the_damped_change_of_the_terminal_point() -> None:
    # When phase k ends, phase k + n enters the view and the terminal DCM of phase
    # k + n − 1 changes; (5.42) carries that change back scaled by Π e^(−T_j/b).
    n = 3
    planner = DcmPlanner(DZ_VRP, preview=n)
    for k in range(len(SEQUENCE.phases) - n):
        boundary = SEQUENCE.phases[k + 1].start_time
        old = planner.reference(SEQUENCE, boundary - 1e-10)
        new = planner.reference(SEQUENCE, boundary)
        old_terminal = old.phase_final_dcms[-1]
        new_terminal = new.phase_final_dcms[n - 2]
        damping = np.prod(
            [math.exp(-SEQUENCE.phases[j].duration / planner.b) for j in range(k + 1, k + n)]
        )
        np.testing.assert_allclose(
            new.dcm - old.dcm, damping * (new_terminal - old_terminal), atol=1e-8
        )


def test_longer_previews_shrink_the_receding_horizon_jumps() -> None:
    def largest_jump(n: int) -> float:
        planner = DcmPlanner(DZ_VRP, preview=n)
        return max(
            float(
                np.linalg.norm(
                    planner.reference(SEQUENCE, p.start_time).dcm
                    - planner.reference(SEQUENCE, p.start_time - 1e-10).dcm
                )
            )
            for p in SEQUENCE.phases[1:]
        )

    assert largest_jump(7) < 0.2 * largest_jump(3)


def test_terminal_constraint_dcm_comes_to_rest_on_the_last_vrp() -> None:
    planner = DcmPlanner(DZ_VRP, preview=4)
    last = SEQUENCE.phases[-1]
    end = planner.reference(SEQUENCE, SEQUENCE.end_time + 1.0)
    np.testing.assert_allclose(end.dcm, last.ecmp_end + UP, atol=1e-12)
    np.testing.assert_allclose(end.dcm_velocity, 0.0, atol=1e-12)
    reference = planner.reference(SEQUENCE, 1.3)
    np.testing.assert_allclose(
        reference.phase_final_dcms[-1],
        SEQUENCE.phases[reference.phase + 3].ecmp_end + UP,
    )


def test_dcm_velocity_5_45_is_the_time_derivative() -> None:
    planner = DcmPlanner(DZ_VRP, preview=4)
    h = 1e-6
    for phase in SEQUENCE.phases:
        for t in np.linspace(phase.start_time + 0.01, phase.end_time - 0.01, 4):
            numeric = (
                planner.reference(SEQUENCE, t + h).dcm - planner.reference(SEQUENCE, t - h).dcm
            ) / (2 * h)
            np.testing.assert_allclose(
                planner.reference(SEQUENCE, t).dcm_velocity, numeric, atol=1e-6
            )


def test_vrp_reference_is_c2() -> None:
    planner = DcmPlanner(DZ_VRP, preview=4)
    h = 1e-6  # one-sided differences: O(h · jerk) ≈ 0.005 [m/s²] error here

    def vrp(t: float) -> np.ndarray:
        return planner.reference(SEQUENCE, t).vrp

    for phase in SEQUENCE.phases[1:]:
        t = phase.start_time
        np.testing.assert_allclose(vrp(t - 1e-9), vrp(t), atol=1e-9)
        for side in (-1.0, 1.0):  # one-sided velocity and acceleration vanish at waypoints
            velocity = side * (vrp(t + side * h) - vrp(t)) / h
            acceleration = (vrp(t + 2 * side * h) - 2 * vrp(t + side * h) + vrp(t)) / h**2
            assert np.abs(velocity).max() < 1e-5
            assert np.abs(acceleration).max() < 0.02


def test_point_feet_dcm_moves_away_from_each_foot() -> None:
    sequence = point_sequence()
    planner = DcmPlanner(DZ_VRP, preview=4)
    for t in np.linspace(0.05, 3.9, 40):
        reference = planner.reference(sequence, t)
        foot_vrp = sequence.phases[reference.phase].ecmp_start + UP
        np.testing.assert_allclose(reference.vrp, foot_vrp)
        # (5.30): ξ̇ points from the VRP to the DCM.
        assert np.dot(reference.dcm_velocity, reference.dcm - foot_vrp) >= 0.0


def test_bad_planner_input_raises_named_errors() -> None:
    with pytest.raises(InvalidInputError, match="dz_vrp"):
        DcmPlanner(0.0)
    with pytest.raises(InvalidInputError, match="preview"):
        DcmPlanner(DZ_VRP, preview=0)
