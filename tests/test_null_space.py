import numpy as np
import pytest

from footfall.errors import (
    InvalidInputError,
    NonFiniteValueError,
    RankDeficientError,
    ShapeMismatchError,
)
from footfall.math import (
    damped_pseudo_inverse,
    null_space_projector,
    reduced_null_space,
    right_pseudo_inverse,
)

RNG = np.random.default_rng(17)
SHAPES = [(1, 4), (3, 7), (6, 10), (12, 40)]


@pytest.mark.parametrize(("m", "n"), SHAPES)
def test_right_pseudo_inverse_and_projector(m: int, n: int) -> None:
    D = RNG.normal(size=(m, n))
    D_plus = right_pseudo_inverse(D)
    N = null_space_projector(D)
    np.testing.assert_allclose(D @ D_plus, np.eye(m), atol=1e-12)
    np.testing.assert_allclose(D @ N, 0.0, atol=1e-12)
    np.testing.assert_allclose(N @ N, N, atol=1e-12)  # a projector
    np.testing.assert_allclose(D_plus, np.linalg.pinv(D), atol=1e-12)
    # (3.50): any ũ leaves the task untouched.
    d_des = RNG.normal(size=m)
    u = D_plus @ d_des + N @ RNG.normal(size=n)
    np.testing.assert_allclose(D @ u, d_des, atol=1e-12)


@pytest.mark.parametrize(("m", "n"), SHAPES)
def test_reduced_null_space_spans_the_null_space_with_n_minus_m_columns(m: int, n: int) -> None:
    D = RNG.normal(size=(m, n))
    reduced = reduced_null_space(D)
    assert reduced.matrix.shape == (n, n - m)
    assert reduced.square_columns == tuple(range(m))  # the thesis's first m columns
    np.testing.assert_allclose(D @ reduced.matrix, 0.0, atol=1e-11)
    assert np.linalg.matrix_rank(reduced.matrix) == n - m
    np.testing.assert_array_equal(reduced.matrix[m:], np.eye(n - m))  # (3.54)


def test_reduced_null_space_falls_back_to_independent_columns() -> None:
    # The first two columns are parallel, so D_square of (3.53) is singular.
    D = RNG.normal(size=(2, 6))
    D[:, 1] = 3.0 * D[:, 0]
    reduced = reduced_null_space(D)
    assert reduced.square_columns != (0, 1)
    assert np.linalg.matrix_rank(D[:, list(reduced.square_columns)]) == 2
    np.testing.assert_allclose(D @ reduced.matrix, 0.0, atol=1e-11)
    assert np.linalg.matrix_rank(reduced.matrix) == 4
    free = list(reduced.free_columns)
    np.testing.assert_array_equal(reduced.matrix[free], np.eye(4))


@pytest.mark.parametrize(("m", "n"), [(8, 5), (5, 5), (3, 9)])
def test_damped_pseudo_inverse_equals_least_squares_of_the_stacked_system(m: int, n: int) -> None:
    D = RNG.normal(size=(m, n))
    d_des = RNG.normal(size=m)
    w = RNG.uniform(0.1, 10.0, m)
    damping = RNG.uniform(1e-3, 1e-1, n)
    stacked = np.vstack((np.sqrt(w)[:, None] * D, np.diag(np.sqrt(damping))))
    rhs = np.concatenate((np.sqrt(w) * d_des, np.zeros(n)))
    expected = np.linalg.lstsq(stacked, rhs, rcond=None)[0]
    u = damped_pseudo_inverse(D, task_weight=w, damping=damping) @ d_des
    np.testing.assert_allclose(u, expected, rtol=1e-10, atol=1e-12)


def test_damped_pseudo_inverse_with_full_weight_matrix() -> None:
    D = RNG.normal(size=(6, 4))
    A = RNG.normal(size=(6, 6))
    W = A @ A.T + np.eye(6)
    L = np.linalg.cholesky(W)  # W = L Lᵀ, so ‖Lᵀ(Du − d)‖² is the task cost
    d_des = RNG.normal(size=6)
    stacked = np.vstack((L.T @ D, np.sqrt(0.01) * np.eye(4)))
    expected = np.linalg.lstsq(stacked, np.concatenate((L.T @ d_des, np.zeros(4))), rcond=None)[0]
    u = damped_pseudo_inverse(D, task_weight=W, damping=0.01) @ d_des
    np.testing.assert_allclose(u, expected, rtol=1e-10)


def test_damping_keeps_a_singular_task_bounded() -> None:
    D = np.array([[1.0, 0.0], [1.0, 0.0]])  # rank 1
    u = damped_pseudo_inverse(D, damping=1e-4) @ np.array([1.0, -1.0])  # conflicting tasks
    assert np.all(np.abs(u) < 1e-6)


@pytest.mark.parametrize("sigma", [1e-3, 1e-6, 1e-8])
def test_right_pseudo_inverse_is_accurate_for_ill_conditioned_tasks(sigma: float) -> None:
    U = np.linalg.qr(RNG.normal(size=(3, 3)))[0]
    V = np.linalg.qr(RNG.normal(size=(7, 3)))[0]
    D = U @ np.diag([1.0, 1.0, sigma]) @ V.T
    np.testing.assert_allclose(D @ right_pseudo_inverse(D), np.eye(3), atol=1e-6)
    np.testing.assert_allclose(D @ null_space_projector(D), 0.0, atol=1e-12)


def test_small_but_well_conditioned_tasks_are_accepted() -> None:
    D = 1e-11 * np.eye(2, 3)
    np.testing.assert_allclose(right_pseudo_inverse(D), 1e11 * np.eye(3, 2))


def test_a_task_with_no_rows_leaves_the_whole_space_free() -> None:
    reduced = reduced_null_space(np.zeros((0, 4)))
    np.testing.assert_array_equal(reduced.matrix, np.eye(4))
    assert reduced.free_columns == (0, 1, 2, 3)


def test_bad_input_raises_named_errors() -> None:
    with pytest.raises(RankDeficientError, match="full row rank"):
        right_pseudo_inverse(np.array([[1.0, 2.0, 3.0], [2.0, 4.0, 6.0]]))
    with pytest.raises(RankDeficientError, match="more rows"):
        null_space_projector(np.ones((3, 2)))
    with pytest.raises(RankDeficientError):
        reduced_null_space(np.zeros((2, 5)))
    with pytest.raises(InvalidInputError, match="square"):
        reduced_null_space(np.eye(3))
    with pytest.raises(NonFiniteValueError):
        right_pseudo_inverse(np.array([[np.nan, 1.0]]))
    with pytest.raises(ShapeMismatchError):
        damped_pseudo_inverse(np.ones((2, 3)), task_weight=np.ones(3))
    with pytest.raises(InvalidInputError, match="positive definite"):
        damped_pseudo_inverse(np.ones((1, 2)), damping=0.0)
    with pytest.raises(InvalidInputError, match="positive definite"):
        damped_pseudo_inverse(np.ones((1, 2)), damping=-1.0)
    with pytest.raises(InvalidInputError, match="symmetric"):
        damped_pseudo_inverse(np.ones((2, 2)), task_weight=[[1.0, 2.0], [0.0, 1.0]])
    with pytest.raises(InvalidInputError, match="semi-definite"):
        damped_pseudo_inverse(np.ones((2, 2)), task_weight=[-1.0, 1.0])
    with pytest.raises(ShapeMismatchError):
        right_pseudo_inverse(np.ones(3))
