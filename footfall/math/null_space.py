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

# Singular values below this fraction of the largest count as rank loss.
_RANK_TOLERANCE = 1e-10


def _as_weight(
    weight: npt.ArrayLike | None, size: int, name: str, *, default: float, definite: bool
) -> FloatArray:
    """Return a scalar, diagonal (vector) or full weight as a checked (size, size) matrix.

    The weight must be symmetric and positive semi-definite, or with ``definite``
    positive definite. Scalars and diagonals are checked entry by entry; full matrices
    by their smallest eigenvalue.
    """
    if weight is None:
        return default * np.eye(size)
    w = as_array(weight, name)
    kind = "positive definite" if definite else "positive semi-definite"
    if w.ndim == 0 or w.shape == (size,):
        diagonal = np.broadcast_to(w, (size,))
        if np.any(diagonal <= 0.0 if definite else diagonal < 0.0):
            raise InvalidInputError(f"{name} must be {kind}, got entries {diagonal}")
        return np.diag(diagonal)
    if w.shape != (size, size):
        raise ShapeMismatchError(f"{name} must be a scalar, shape ({size},) or ({size}, {size})")
    if not np.allclose(w, w.T, rtol=1e-12, atol=0.0):
        raise InvalidInputError(f"{name} must be symmetric")
    smallest = float(np.linalg.eigvalsh(w)[0]) if size else 1.0
    tolerance = 1e-12 * max(1.0, float(np.abs(w).max()))
    if smallest <= 0.0 if definite else smallest < -tolerance:
        raise InvalidInputError(f"{name} must be {kind}; smallest eigenvalue {smallest:.3g}")
    return w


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
        W, symmetric positive semi-definite: scalar, diagonal (shape (m,)) or full (m, m);
        default identity.
    damping
        Λ, symmetric positive definite: scalar, diagonal (shape (n,)) or full (n, n);
        default 1e-6 I.

    Returns
    -------
    FloatArray
        Shape (n, m).

    Raises
    ------
    InvalidInputError
        W or Λ is not symmetric, or Λ is not positive definite, or W not semi-definite.
    """
    D_ = as_array(D, "D", shape=(None, None))
    m, n = D_.shape
    W = _as_weight(task_weight, m, "task_weight", default=1.0, definite=False)
    Lambda = _as_weight(damping, n, "damping", default=1e-6, definite=True)  # Θ invertible
    DtW = D_.T @ W
    Theta = DtW @ D_ + Lambda  # Θ of (3.49), positive definite since Λ is
    return np.asarray(scipy.linalg.solve(Theta, DtW, assume_a="pos"), dtype=np.float64)


def _row_space_svd(D: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Return the thin SVD U, σ, Vᵀ of D after checking full row rank."""
    m, n = D.shape
    if m > n:
        raise RankDeficientError(f"D has more rows than columns ({m} > {n}): use (3.49)")
    U, sigma, Vt = np.linalg.svd(D, full_matrices=False)
    if m and (sigma[0] == 0.0 or sigma[-1] <= _RANK_TOLERANCE * sigma[0]):
        raise RankDeficientError(
            f"D must have full row rank {m}; singular values range from {sigma[0]:.3g} "
            f"down to {sigma[-1]:.3g}"
        )
    return U, sigma, Vt


def right_pseudo_inverse(D: npt.ArrayLike) -> FloatArray:
    """Return D⁺ = Dᵀ (D Dᵀ)⁻¹ (3.51), shape (n, m), for D of full row rank.

    Evaluated as V Σ⁻¹ Uᵀ from the SVD of D, which equals (3.51) but does not square the
    condition number of D as forming D Dᵀ would.

    Raises
    ------
    RankDeficientError
        D lacks full row rank (relative to its largest singular value).
    """
    U, sigma, Vt = _row_space_svd(as_array(D, "D", shape=(None, None)))
    return (Vt.T / sigma) @ U.T


def null_space_projector(D: npt.ArrayLike) -> FloatArray:
    """Return N_D = I − D⁺ D (3.52), shape (n, n), with D N_D = 0.

    Raises
    ------
    RankDeficientError
        D lacks full row rank.
    """
    D_ = as_array(D, "D", shape=(None, None))
    _, _, Vt = _row_space_svd(D_)
    return np.eye(D_.shape[1]) - Vt.T @ Vt  # D⁺D is the projector onto the row space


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
    _row_space_svd(D_)
    if m == 0:
        return ReducedNullSpace(np.eye(n), (), tuple(range(n)))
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
