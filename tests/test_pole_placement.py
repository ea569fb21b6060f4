import numpy as np
import pytest
import scipy.linalg

from footfall.errors import InvalidGainError, NonFiniteValueError
from footfall.math import closed_loop_matrix, pole_placement_gains

POLE_SETS = [
    [-3.0],
    [-2.0, -5.0],
    [-4.0, -4.0],
    [-1.0 + 2.0j, -1.0 - 2.0j],
    [-1.0, -2.0, -3.0],
    [-2.0 + 1.0j, -2.0 - 1.0j, -7.0],
    [-1.0, -2.0, -3.0, -4.0, -5.0, -6.0],
    [-0.5 + 3.0j, -0.5 - 3.0j, -2.0 + 1.0j, -2.0 - 1.0j, -10.0],
]


@pytest.mark.parametrize("poles", POLE_SETS)
def test_closed_loop_eigenvalues_are_the_requested_poles(poles: list[complex]) -> None:
    eigenvalues = np.linalg.eigvals(closed_loop_matrix(pole_placement_gains(poles)))
    np.testing.assert_allclose(
        np.sort_complex(eigenvalues), np.sort_complex(np.array(poles)), atol=1e-6
    )


def test_gains_reproduce_the_table_of_section_3_2() -> None:
    l1, l2, l3 = -2.0, -3.0, -7.0
    np.testing.assert_allclose(pole_placement_gains([l1]), [l1])
    np.testing.assert_allclose(pole_placement_gains([l1, l2]), [-l1 * l2, l1 + l2])
    np.testing.assert_allclose(
        pole_placement_gains([l1, l2, l3]),
        [l1 * l2 * l3, -(l1 * l2 + l1 * l3 + l2 * l3), l1 + l2 + l3],
    )


def test_closed_loop_error_decays_as_the_poles_say() -> None:
    # ë = k1 e + k2 ė with poles −2, −2 gives e(t) = (1 + 2t) e^{−2t} from e = 1, ė = 0.
    A = closed_loop_matrix(pole_placement_gains([-2.0, -2.0]))
    t = 1.3
    e = scipy.linalg.expm(A * t) @ [1.0, 0.0]
    assert abs(e[0] - (1 + 2 * t) * np.exp(-2 * t)) < 1e-12


def test_bad_poles_raise_named_errors() -> None:
    with pytest.raises(InvalidGainError, match="conjugate"):
        pole_placement_gains([-1.0 + 1.0j, -2.0])
    with pytest.raises(InvalidGainError, match="non-empty"):
        pole_placement_gains([])
    with pytest.raises(InvalidGainError, match="finite"):
        pole_placement_gains([np.nan, -1.0])
    with pytest.raises(NonFiniteValueError):
        closed_loop_matrix([np.inf])
