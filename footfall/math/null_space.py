"""Pseudo-inverses and null spaces of a task map d = D u (thesis Sec. 3.5).

- over-determined or weighted: the damped pseudo-inverse D# of (3.48)–(3.49);
- under-determined: the right pseudo-inverse D⁺ (3.51) and projector N_D (3.52);
- the reduced null-space matrix N_D,red ∈ ℝⁿˣ⁽ⁿ⁻ᵐ⁾ of (3.53)–(3.54), a basis with no
  redundant directions.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import numpy.typing as npt
import scipy.linalg

from footfall._checks import as_array
from footfall._typing import FloatArray
from footfall.errors import InvalidInputError, RankDeficientError, ShapeMismatchError

# Singular values below this, relative to the largest, count as rank loss.
_RANK_TOLERANCE = 1e-10


def _as_weight(weight: npt.ArrayLike | None, size: int, name: str, *, default: float) -> FloatArray:
    """Return a scalar, diagonal (as a vector) or full weight as a (size, size) matrix."""
    if weight is None:
        return default * np.eye(size)
    w = as_array(weight, name)
    if w.ndim == 0:
        return float(w) * np.eye(size)
    if w.shape == (size,):
        return np.diag(w)
    if w.shape == (size, size):
        return w
    raise ShapeMismatchError(f"{name} must be a scalar, shape ({size},) or ({size}, {size})")


def damped_pseudo_inverse(
    D: npt.ArrayLike,
    task_weight: npt.ArrayLike | None = None,
    damping: npt.ArrayLike | None = None,
) -> FloatArray:
    """Return D# = (Dᵀ W D + Λ)⁻¹ Dᵀ W (3.49), the minimiser map of the cost (3.48).

    u* = D# d_des minimises ½ (D u − d_des)ᵀ W (D u − d_des) + ½ uᵀ Λ u.

    Parameters
    ----------
    D
        Task matrix, shape (m, n).
    task_weight
        W: scalar, diagonal (shape (m,)) or full (m, m); default identity.
    damping
        Λ: scalar, diagonal (shape (n,)) or full (n, n), positive definite; default 1e-6 I.

    Returns
    -------
    FloatArray
        Shape (n, m).

    Raises
    ------
    RankDeficientError
        Θ = DᵀWD + Λ is singular (Λ not positive definite).
    """
    D_ = as_array(D, "D", shape=(None, None))
    m, n = D_.shape
    W = _as_weight(task_weight, m, "task_weight", default=1.0)
    Lambda = _as_weight(damping, n, "damping", default=1e-6)
    DtW = D_.T @ W
    Theta = DtW @ D_ + Lambda  # Θ of (3.49)
    try:
        return np.asarray(scipy.linalg.solve(Theta, DtW, assume_a="sym"), dtype=np.float64)
    except np.linalg.LinAlgError as error:
        raise RankDeficientError(
            "DᵀWD + Λ is singular: the damping Λ must be positive definite"
        ) from error


def _check_full_row_rank(D: FloatArray) -> None:
    m, n = D.shape
    if m > n:
        raise RankDeficientError(f"D has more rows than columns ({m} > {n}): use (3.49)")
    singular_values = np.linalg.svd(D, compute_uv=False)
    if m and singular_values[-1] <= _RANK_TOLERANCE * max(singular_values[0], 1.0):
        raise RankDeficientError(
            f"D must have full row rank {m}; smallest singular value {singular_values[-1]:.3g}"
        )


def right_pseudo_inverse(D: npt.ArrayLike) -> FloatArray:
    """Return D⁺ = Dᵀ (D Dᵀ)⁻¹ (3.51), shape (n, m), for D of full row rank.

    Raises
    ------
    RankDeficientError
        D lacks full row rank.
    """
    D_ = as_array(D, "D", shape=(None, None))
    _check_full_row_rank(D_)
    return np.asarray(scipy.linalg.solve(D_ @ D_.T, D_, assume_a="pos").T, dtype=np.float64)


def null_space_projector(D: npt.ArrayLike) -> FloatArray:
    """Return N_D = I − D⁺ D (3.52), shape (n, n), with D N_D = 0.

    Raises
    ------
    RankDeficientError
        D lacks full row rank.
    """
    D_ = as_array(D, "D", shape=(None, None))
    return np.eye(D_.shape[1]) - right_pseudo_inverse(D_) @ D_


class ReducedNullSpace(NamedTuple):
    """The reduced null-space matrix of (3.54) and the columns it was built from.

    Attributes
    ----------
    matrix
        N_D,red, shape (n, n − m), with D N_D,red = 0 and the identity in the rows of the
        ``free_columns``.
    square_columns
        Indices of the m columns of D that form the invertible D_task,square.
    free_columns
        Indices of the n − m remaining columns, D_task,rem.
    """

    matrix: FloatArray
    square_columns: tuple[int, ...]
    free_columns: tuple[int, ...]


def reduced_null_space(D: npt.ArrayLike) -> ReducedNullSpace:
    """Return N_D,red = [−D_square⁻¹ D_rem; I] (3.53)–(3.54) for D of full row rank.

    D_square is the first m columns of D, as in the thesis, when they are well conditioned.
    Otherwise ("a collection of m independent columns of D may be used") the columns are
    chosen by QR factorisation with column pivoting, which picks the best-conditioned set
    greedily; the rows of N_D,red stay in the order of u.

    Raises
    ------
    RankDeficientError
        D lacks full row rank: no m independent columns exist.
    InvalidInputError
        D is square (m = n): the null space is empty.
    """
    D_ = as_array(D, "D", shape=(None, None))
    m, n = D_.shape
    _check_full_row_rank(D_)
    if m == n:
        raise InvalidInputError("D is square: its null space is empty (n − m = 0)")
    square = list(range(m))
    leading = np.linalg.svd(D_[:, :m], compute_uv=False)
    if leading[-1] <= np.sqrt(_RANK_TOLERANCE) * leading[0]:
        _, _, pivots = scipy.linalg.qr(D_, mode="economic", pivoting=True)
        square = sorted(int(i) for i in pivots[:m])
    free = [i for i in range(n) if i not in square]
    N_red = np.zeros((n, n - m))
    N_red[square, :] = -np.linalg.solve(D_[:, square], D_[:, free])  # (3.54) upper block
    N_red[free, :] = np.eye(n - m)
    return ReducedNullSpace(N_red, tuple(square), tuple(free))
