"""Pole placement for chains of integrators (thesis Sec. 3.2).

For an n-th order error system whose n-th derivative is the input, the closed loop (3.5) is

    e⁽ⁿ⁾ = k₁ e + k₂ ė + ... + kₙ e⁽ⁿ⁻¹⁾,

with the companion matrix A_cl. Matching det(λI − A_cl) (3.6) to (λ − λ₁)···(λ − λₙ) (3.7)
gives the gains. Sign convention of the thesis: the gains multiply the error itself, so a
stable loop has negative gains (k₁ = −λ₁λ₂ < 0 for a second-order system with stable real
poles). For PID control of a second-order plant, k₁, k₂, k₃ are the integral,
proportional and derivative gains.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from footfall._checks import as_array
from footfall._typing import FloatArray
from footfall.errors import InvalidGainError

# Imaginary parts below this (relative to the largest pole) are rounding, not oscillation.
_REAL_TOLERANCE = 1e-9


def pole_placement_gains(eigenvalues: npt.ArrayLike) -> FloatArray:
    """Return the gains [k₁, ..., kₙ] of (3.5) that place the closed-loop poles.

    Implements the expansion of (3.7) for any n; for n = 1, 2, 3 it reproduces the table of
    Sec. 3.2, e.g. k₁ = −λ₁λ₂, k₂ = λ₁ + λ₂ for a second-order system.

    Parameters
    ----------
    eigenvalues
        λ₁, ..., λₙ [1/s]; complex poles must come in conjugate pairs.

    Returns
    -------
    FloatArray
        Shape (n,), the gain of e⁽ⁱ⁻¹⁾ at index i − 1, in [1/s]^(n−i+1).

    Raises
    ------
    InvalidGainError
        No eigenvalues, or complex ones without their conjugates (the gains would not be
        real).
    """
    poles = np.atleast_1d(np.asarray(eigenvalues, dtype=np.complex128))
    if poles.ndim != 1 or poles.size == 0:
        raise InvalidGainError(f"eigenvalues must be a non-empty 1-D sequence, got {poles}")
    if not np.isfinite(poles).all():
        raise InvalidGainError(f"eigenvalues must be finite, got {poles}")
    # np.poly gives [1, c_{n-1}, ..., c_0] of (λ − λ₁)···(λ − λₙ); det(λI − A_cl) is
    # λⁿ − kₙλⁿ⁻¹ − ... − k₁, so k_i = −c_{i−1}.
    characteristic = np.poly(poles)
    scale = max(1.0, float(np.abs(poles).max())) ** poles.size
    if np.abs(characteristic.imag).max() > _REAL_TOLERANCE * scale:
        raise InvalidGainError(
            f"complex eigenvalues must come in conjugate pairs for real gains, got {poles}"
        )
    gains: FloatArray = -characteristic.real[:0:-1]
    return gains


def closed_loop_matrix(gains: npt.ArrayLike) -> FloatArray:
    """Return A_cl of (3.5) for the gains [k₁, ..., kₙ].

    Parameters
    ----------
    gains
        Shape (n,).

    Returns
    -------
    FloatArray
        Shape (n, n): ones on the superdiagonal, the gains in the last row.
    """
    k = as_array(gains, "gains", shape=(None,))
    n = k.size
    if n == 0:
        raise InvalidGainError("at least one gain is needed")
    A_cl = np.eye(n, k=1)
    A_cl[-1, :] = k
    return A_cl
