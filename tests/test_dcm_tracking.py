import math

import numpy as np
import pytest

from footfall.errors import InvalidGainError, InvalidInputError, NonFiniteValueError
from footfall.walking import (
    CapturePointPlan,
    DcmPlanner,
    DcmTracker,
    DcmTrackingGains,
    capture_point_zmp,
    com_force_from_vrp,
    dcm,
    ecmp_from_external_force,
    external_force_from_ecmp,
    external_force_from_vrp,
    gravity_force,
    lip_frequency,
    time_constant,
    vrp_from_ecmp,
)
from tests.walking_helpers import DZ_VRP, MASS, finite_sequence, integrate_com

SEQUENCE = finite_sequence()
B = time_constant(DZ_VRP)


def test_point_relations_5_27_to_5_33_are_consistent() -> None:
    rng = np.random.default_rng(0)
    x, ecmp = rng.normal(size=3), rng.normal(size=3)
    vrp = vrp_from_ecmp(ecmp, DZ_VRP)
    F_ext = external_force_from_ecmp(x, ecmp, MASS, B)
    np.testing.assert_allclose(com_force_from_vrp(x, vrp, MASS, B), F_ext + gravity_force(MASS))
    np.testing.assert_allclose(external_force_from_vrp(x, vrp, MASS, DZ_VRP), F_ext)
    np.testing.assert_allclose(ecmp_from_external_force(x, F_ext, MASS, B), ecmp)
    assert pytest.approx(DZ_VRP) == B**2 * 9.81  # (5.29)


def test_dcm_dynamics_5_30_hold_for_any_force() -> None:
    # ξ = x + bẋ of a CoM driven by an arbitrary force obeys ξ̇ = (ξ − r_vrp)/b, with the
    # VRP of the total force (5.32).
    def force(t: float, x: np.ndarray, v: np.ndarray) -> np.ndarray:
        return np.array([30 * math.sin(3 * t), -20 * t, 600 + 50 * math.cos(t)])

    t, xs, vs = integrate_com(force, np.array([0, 0, 0.8]), np.array([0.2, 0, 0]), 1.0, dt=1e-5)
    xis = dcm(xs, vs, B)
    k = len(t) // 2
    xi_dot = (xis[k + 1] - xis[k - 1]) / (t[k + 1] - t[k - 1])
    F_com = force(t[k], xs[k], vs[k]) + gravity_force(MASS)
    vrp = xs[k] - B**2 / MASS * F_com  # inverse of (5.32)
    np.testing.assert_allclose(xi_dot, (xis[k] - vrp) / B, atol=1e-4)


@pytest.mark.parametrize("k_xi", [2.0, 5.0])
def test_dcm_error_decays_at_k_xi_and_the_com_follows_the_dcm(k_xi: float) -> None:
    planner = DcmPlanner(DZ_VRP, preview=None)  # no receding-horizon jumps
    tracker = DcmTracker(MASS, DZ_VRP, DcmTrackingGains.from_dcm_gain(k_xi, B))

    def force(t: float, x: np.ndarray, v: np.ndarray) -> np.ndarray:
        return tracker.command(x, v, planner.reference(SEQUENCE, t)).external_force

    start = planner.reference(SEQUENCE, 0.2)
    x0 = start.dcm + np.array([0.03, -0.05, 0.02])
    t, xs, vs = integrate_com(lambda t, x, v: force(t + 0.2, x, v), x0, np.zeros(3), 0.6)
    errors = np.array(
        [
            np.linalg.norm(dcm(x, v, B) - planner.reference(SEQUENCE, ti + 0.2).dcm)
            for ti, x, v in zip(t, xs, vs, strict=True)
        ]
    )
    rate = -np.polyfit(t[t < 0.5], np.log(errors[t < 0.5]), 1)[0]
    assert rate == pytest.approx(k_xi, rel=0.02)
    # The CoM follows the DCM, (5.21) in the closed loop (5.59), first row:
    # d/dt (x − ξ) = −(x − ξ)/b + k_ξ Δξ − ξ̇_ref, checked by finite differences.
    offset = xs - dcm(xs, vs, B)
    for k in range(1000, len(t) - 1, 1000):
        reference = planner.reference(SEQUENCE, t[k] + 0.2)
        rate = (offset[k + 1] - offset[k - 1]) / (t[k + 1] - t[k - 1])
        error = dcm(xs[k], vs[k], B) - reference.dcm
        expected = -offset[k] / B + k_xi * error - reference.dcm_velocity
        np.testing.assert_allclose(rate, expected, atol=2e-3)


def test_general_two_pole_law_places_the_poles_of_5_48() -> None:
    # Numerical Jacobian of the closed-loop error dynamics (5.46) under the law (5.47),
    # one axis, constant reference: its eigenvalues must be λ₁, λ₂.
    for l1, l2 in [(-1 / B, -4.0), (-2.0, -6.0), (-3.0, -3.0)]:
        gains = DcmTrackingGains.from_poles(l1, l2, B)

        def rates(state: np.ndarray, gains: DcmTrackingGains = gains) -> np.ndarray:
            dx, dxi = state  # Δx = x − ξ, Δξ = ξ − ξ_ref with ξ_ref = r_vrp,ref = 0
            vrp = gains.r1 * dx + gains.r2 * dxi  # (5.47)
            com_rate = -dx / B  # (5.21)
            dcm_rate = (dxi - vrp) / B  # (5.30)
            return np.array([com_rate - dcm_rate, dcm_rate])

        A = np.column_stack([rates(e) for e in np.eye(2)])
        np.testing.assert_allclose(np.sort(np.linalg.eigvals(A).real), np.sort([l1, l2]), atol=1e-9)
    thesis = DcmTrackingGains.from_poles(-1 / B, -4.0, B)
    simple = DcmTrackingGains.from_dcm_gain(4.0, B)
    assert thesis.r1 == pytest.approx(simple.r1, abs=1e-12)
    assert thesis.r2 == pytest.approx(simple.r2)


def test_capture_point_plan_and_tracking() -> None:
    omega = lip_frequency(0.8)
    zmps = np.array([[0.0, -0.1], [0.3, 0.1], [0.6, -0.1], [0.6, 0.1]])
    plan = CapturePointPlan(zmps, np.array([0.5, 0.5, 0.5]), omega)
    initial = plan.initial_capture_points()
    for i in range(3):  # (5.14): the CP diverges from its ZMP into the next initial CP
        end = plan.reference(i, 0.5).position
        expected = initial[i + 1] if i < 2 else zmps[-1]
        np.testing.assert_allclose(end, expected, atol=1e-12)
    # (5.19) gives (5.18): ξ̇ − ξ̇_ref = −k_ξ (ξ − ξ_ref).
    ref = plan.reference(1, 0.2)
    cp = ref.position + np.array([0.02, -0.01])
    p_des = capture_point_zmp(cp, ref, zmps[1], 3.0, omega)
    np.testing.assert_allclose(omega * (cp - p_des) - ref.velocity, -3.0 * (cp - ref.position))


def test_bad_gains_raise_named_errors() -> None:
    with pytest.raises(InvalidGainError, match="k_xi"):
        DcmTrackingGains.from_dcm_gain(0.0, B)
    with pytest.raises(InvalidGainError, match="negative"):
        DcmTrackingGains.from_poles(-1.0, 0.5, B)
    with pytest.raises(InvalidGainError, match="mass"):
        DcmTracker(0.0, DZ_VRP, DcmTrackingGains.from_dcm_gain(1.0, B))
    with pytest.raises(InvalidInputError, match="dz_vrp"):
        time_constant(-0.8)
    tracker = DcmTracker(MASS, DZ_VRP, DcmTrackingGains.from_dcm_gain(1.0, B))
    reference = DcmPlanner(DZ_VRP).reference(SEQUENCE, 0.0)
    with pytest.raises(NonFiniteValueError):
        tracker.command([np.nan, 0, 1], np.zeros(3), reference)
