import numpy as np
import pytest
import scipy.linalg

from footfall.errors import (
    InvalidInputError,
    NonFiniteValueError,
    NotRotationMatrixError,
    NotUnitQuaternionError,
    ShapeMismatchError,
)
from footfall.math import (
    angular_acceleration,
    angular_velocity,
    arc_length,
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

RNG = np.random.default_rng(11)
RANDOM_QUATERNIONS = [q / np.linalg.norm(q) for q in RNG.normal(size=(20, 4))]


def vee(S: np.ndarray) -> np.ndarray:
    return np.array([S[2, 1], S[0, 2], S[1, 0]])


def rodrigues(axis: np.ndarray, angle: float) -> np.ndarray:
    """Rotation matrix from the matrix exponential, independent of (3.21)."""
    return np.asarray(scipy.linalg.expm(skew(angle * axis / np.linalg.norm(axis))))


def smooth_path(t: float) -> np.ndarray:
    """A unit-quaternion path with non-trivial velocity and acceleration."""
    q = np.array([1.0 + 0.3 * t, np.sin(1.3 * t), 0.5 * np.cos(0.7 * t), 0.2 * t**2 - 0.4])
    return q / np.linalg.norm(q)


def central(f, t: float, h: float = 1e-5):  # type: ignore[no-untyped-def]
    return (f(t + h) - f(t - h)) / (2 * h)


@pytest.mark.parametrize("zeta", RANDOM_QUATERNIONS)
def test_rotation_matrix_is_orthonormal_with_det_one_and_antipode_invariant(
    zeta: np.ndarray,
) -> None:
    R = to_rotation_matrix(zeta)
    np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-14)
    assert abs(np.linalg.det(R) - 1.0) < 1e-14
    np.testing.assert_allclose(to_rotation_matrix(-zeta), R, atol=1e-15)


def test_axis_angle_quaternion_gives_the_matrix_exponential() -> None:
    for _ in range(20):
        axis, angle = RNG.normal(size=3), RNG.uniform(-np.pi, np.pi)
        np.testing.assert_allclose(
            to_rotation_matrix(from_axis_angle(axis, angle)), rodrigues(axis, angle), atol=1e-13
        )
        np.testing.assert_allclose(
            from_rotation_vector(angle * axis / np.linalg.norm(axis)),
            from_axis_angle(axis, angle),
            atol=1e-15,
        )


def test_rotation_vector_map_is_exact_near_zero() -> None:
    phi = np.array([1e-12, -2e-12, 3e-12])
    np.testing.assert_allclose(from_rotation_vector(phi), [1.0, *(0.5 * phi)], rtol=1e-12)


@pytest.mark.parametrize("zeta", RANDOM_QUATERNIONS)
def test_matrix_to_quaternion_round_trip(zeta: np.ndarray) -> None:
    R = to_rotation_matrix(zeta)
    back = from_rotation_matrix(R)
    assert back[0] >= 0.0
    np.testing.assert_allclose(back, np.sign(zeta[0]) * zeta, atol=1e-14)
    np.testing.assert_array_equal(from_rotation_matrix(R, check=False), back)
    np.testing.assert_allclose(to_rotation_matrix(back), R, atol=1e-14)


@pytest.mark.parametrize("angle", [np.pi, np.pi - 1e-9, np.pi - 1e-5, 3.0, -np.pi + 1e-7])
def test_matrix_to_quaternion_round_trip_near_180_degrees(angle: float) -> None:
    for _ in range(10):
        R = rodrigues(RNG.normal(size=3), angle)
        back = from_rotation_matrix(R)
        assert abs(np.linalg.norm(back) - 1.0) < 1e-14
        np.testing.assert_allclose(to_rotation_matrix(back), R, atol=1e-13)


def test_thesis_formula_would_fail_near_180_degrees() -> None:
    # Control experiment: (3.22)–(3.23) alone divides by η ≈ 0; the result is far from unit
    # length, while the robust conversion stays exact.
    R = rodrigues(np.array([0.3, -0.5, 0.8]), np.pi - 1e-9)
    eta = 0.5 * np.sqrt(max(1.0 + np.trace(R), 0.0))
    eps = -np.array([R[1, 2] - R[2, 1], R[2, 0] - R[0, 2], R[0, 1] - R[1, 0]]) / (4 * eta)
    assert abs(np.linalg.norm([eta, *eps]) - 1.0) > 1e-3
    assert abs(np.linalg.norm(from_rotation_matrix(R)) - 1.0) < 1e-14


@pytest.mark.parametrize("index", range(10))
def test_composition_via_Z_matches_the_rotation_product(index: int) -> None:
    a, b = RANDOM_QUATERNIONS[index], RANDOM_QUATERNIONS[index + 10]
    Ra, Rb = to_rotation_matrix(a), to_rotation_matrix(b)
    np.testing.assert_allclose(to_rotation_matrix(multiply(a, b)), Ra @ Rb, atol=1e-14)
    np.testing.assert_allclose(to_rotation_matrix(relative(a, b)), Ra.T @ Rb, atol=1e-14)
    np.testing.assert_allclose(multiply(a, relative(a, b)), b, atol=1e-15)  # (3.19)
    Z = mapping_matrix(a)
    np.testing.assert_allclose(Z.T @ Z, np.eye(4), atol=1e-15)  # (3.18)


def test_arc_length_is_half_the_rotation_angle() -> None:
    for angle in [0.0, 0.3, 1.7, 3.1]:
        a = RANDOM_QUATERNIONS[0]
        b = multiply(a, from_axis_angle([1.0, 2.0, -1.0], angle))
        assert abs(arc_length(a, b) - angle / 2) < 1e-7
        assert abs(rotation_angle(a, -b) - angle) < 1e-7


def test_omega_of_3_39_is_the_world_frame_angular_velocity() -> None:
    for t in [0.0, 0.4, 1.1]:
        zeta, zeta_dot = smooth_path(t), central(smooth_path, t)
        R = to_rotation_matrix(zeta)
        R_dot = central(lambda s: to_rotation_matrix(smooth_path(s)), t)
        omega = angular_velocity(zeta, zeta_dot)
        np.testing.assert_allclose(omega, vee(R_dot @ R.T), atol=1e-8)  # spatial: Ṙ = [ω×] R
        body = vee(R.T @ R_dot)
        assert np.linalg.norm(omega - body) > 1e-2  # and not the body-frame velocity
        np.testing.assert_allclose(R.T @ omega, body, atol=1e-8)


def test_3_41_inverts_3_39_and_E_has_orthogonal_columns() -> None:
    for zeta in RANDOM_QUATERNIONS[:5]:
        E = e_matrix(zeta)
        np.testing.assert_allclose(4 * E.T @ E, np.eye(3), atol=1e-15)
        omega = RNG.normal(size=3)
        np.testing.assert_allclose(angular_velocity(zeta, quaternion_velocity(zeta, omega)), omega)
        assert abs(zeta @ quaternion_velocity(zeta, omega)) < 1e-15  # (3.27)


def test_angular_acceleration_3_42_matches_finite_differences() -> None:
    def omega_of(s: float) -> np.ndarray:
        return angular_velocity(smooth_path(s), central(smooth_path, s, 1e-6))

    for t in [0.2, 0.9]:
        h = 1e-4
        zeta = smooth_path(t)
        zeta_dot = central(smooth_path, t, h)
        zeta_ddot = (smooth_path(t + h) - 2 * zeta + smooth_path(t - h)) / h**2
        np.testing.assert_allclose(
            angular_acceleration(zeta, zeta_dot, zeta_ddot), central(omega_of, t, 1e-3), atol=1e-5
        )


def test_quaternion_acceleration_3_44_matches_finite_differences() -> None:
    # A rotation with time-varying ω: ζ(t) = ζ_a ⊗ exp(φ(t)), both via world ω and ω̇.
    def zeta_dot_of(s: float) -> np.ndarray:
        return central(smooth_path, s, 1e-6)

    for t in [0.3, 1.4]:
        zeta = smooth_path(t)
        omega = angular_velocity(zeta, zeta_dot_of(t))
        omega_dot = central(lambda s: angular_velocity(smooth_path(s), zeta_dot_of(s)), t, 1e-3)
        np.testing.assert_allclose(
            quaternion_acceleration(zeta, omega, omega_dot),
            central(zeta_dot_of, t, 1e-3),
            atol=1e-5,
        )


def test_bad_input_raises_named_errors() -> None:
    with pytest.raises(NotUnitQuaternionError, match="unit"):
        to_rotation_matrix([1.0, 1.0, 0.0, 0.0])
    with pytest.raises(ShapeMismatchError, match=r"shape \(4,\)"):
        to_rotation_matrix([1.0, 0.0, 0.0])
    with pytest.raises(NonFiniteValueError):
        mapping_matrix([np.nan, 0.0, 0.0, 0.0])
    with pytest.raises(NotRotationMatrixError):
        from_rotation_matrix(np.diag([1.0, 1.0, -1.0]))
    with pytest.raises(NotRotationMatrixError):
        from_rotation_matrix(2 * np.eye(3))
    with pytest.raises(InvalidInputError, match="axis"):
        from_axis_angle([0.0, 0.0, 0.0], 1.0)


@pytest.mark.parametrize("index", range(5))
def test_written_out_products_equal_the_matrices(index: int) -> None:
    """The core's written-out products against Z (3.17) and E (3.40) as matrices."""
    a, b, c = RANDOM_QUATERNIONS[index], RNG.normal(size=4), RNG.normal(size=4)
    np.testing.assert_allclose(multiply(a, b), mapping_matrix(a) @ b, atol=1e-15)
    np.testing.assert_allclose(relative(a, b), mapping_matrix(a).T @ b, atol=1e-15)
    # (3.42) with ζ̇ = b, ζ̈ = c: 4 (E(ζ)ᵀ ζ̈ + E(ζ̇)ᵀ ζ̇)
    expected = 4.0 * (e_matrix(a).T @ c + e_matrix(b).T @ b)
    np.testing.assert_allclose(angular_acceleration(a, b, c), expected, atol=1e-14)
