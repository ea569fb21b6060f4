"""Types of footfall._core (src/core): the compiled per-tick formulas of the whole-body layer."""

from collections.abc import Sequence

from footfall._typing import FloatArray

daqp_version: str

def contact_maps(
    rotations: Sequence[FloatArray],
    origins: Sequence[FloatArray],
    jacobians: Sequence[FloatArray],
    bases: Sequence[FloatArray],
    com: FloatArray,
    nv: int,
) -> tuple[FloatArray, FloatArray, tuple[FloatArray, ...]]: ...
def input_dynamics(
    inverse_mass_matrix: FloatArray,
    nonlinear: FloatArray,
    generalized: FloatArray,
    com_jacobian: FloatArray,
    com_force: FloatArray | None,
) -> tuple[FloatArray, FloatArray]: ...
def acceleration_rows(
    jacobian: FloatArray,
    drift: FloatArray,
    desired: FloatArray,
    Q: FloatArray,
    multibody_acceleration: FloatArray,
    weights: FloatArray,
    per_input_change: bool,
) -> tuple[FloatArray, FloatArray, FloatArray]: ...
def input_change_weights(D: FloatArray, weights: FloatArray) -> FloatArray: ...
def assemble(
    maps: Sequence[FloatArray],
    targets: Sequence[FloatArray],
    weights: Sequence[FloatArray],
    regularization: FloatArray,
) -> tuple[FloatArray, FloatArray]: ...

class DaqpWorkspace:
    def __init__(self) -> None: ...
    def solve(
        self,
        H: FloatArray,
        f: FloatArray,
        lower: FloatArray,
        upper: FloatArray,
        A: FloatArray,
        a_lower: FloatArray,
        a_upper: FloatArray,
    ) -> tuple[int, FloatArray, int, float]: ...
    def reset(self) -> None: ...
