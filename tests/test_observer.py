import math

import numpy as np
import pytest

from footfall.errors import InvalidGainError
from footfall.footsteps import Footstep, Side, point_foot_sequence
from footfall.walking import (
    DcmPlanner,
    DcmTracker,
    DcmTrackingGains,
    DisturbanceObserver,
    gravity_force,
    time_constant,
)
from tests.walking_helpers import DZ_VRP, MASS

B = time_constant(DZ_VRP)
DT = 1e-3
UNKNOWN = np.array([20.0, -58.86, 10.0])  # [N]


def run(leaning: bool, k_F: float = 8.0, duration: float = 6.0, limit: float = math.inf):  # type: ignore[no-untyped-def]
    """Stand on one eCMP under an unknown constant force; ẍ = (F_ext + F_g + F)/m."""
    foot = Footstep(np.zeros(3), Side.LEFT, 0.0)
    sequence = point_foot_sequence((foot,), 100.0)
    planner = DcmPlanner(DZ_VRP, preview=None)
    tracker = DcmTracker(MASS, DZ_VRP, DcmTrackingGains.from_dcm_gain(3.0, B))
    x, v = np.array([0.0, 0.0, DZ_VRP]), np.zeros(3)
    observer = DisturbanceObserver(MASS, k_F, v, limit)
    estimates, ecmps, coms = [], [], []
    reference = planner.reference(sequence, 0.0)
    for k in range(round(duration / DT)):
        estimate = observer.update(v)
        command = tracker.command(x, v, reference, estimate if leaning else None)
        observer.integrate(command.external_force + gravity_force(MASS), DT)
        a = (command.external_force + gravity_force(MASS) + (UNKNOWN if k * DT < 3.0 else 0)) / MASS
        x, v = x + DT * v + 0.5 * DT**2 * a, v + DT * a
        estimates.append(estimate)
        ecmps.append(command.ecmp)
        coms.append(x)
    return np.array(estimates), np.array(ecmps), reference, np.array(coms)


@pytest.mark.parametrize("k_F", [4.0, 10.0])
def test_a_constant_force_is_estimated_at_rate_k_F(k_F: float) -> None:
    estimates, _, _, _ = run(leaning=True, k_F=k_F, duration=3.0)
    t = DT * np.arange(len(estimates))
    # (5.70): F̂ = F (1 − e^(−k_F t)), one sample late in discrete time.
    expected = UNKNOWN * (1.0 - np.exp(-k_F * np.maximum(t - DT, 0.0)))[:, None]
    np.testing.assert_allclose(estimates, expected, atol=0.01 * np.linalg.norm(UNKNOWN))


def test_with_leaning_the_commanded_ecmp_returns_to_its_reference() -> None:
    """Horizontally, as (5.85) says; the vertical part of the force is fed forward, so the
    CoM holds its height instead of rising by (b²/m) F_z (see lean_offset)."""
    _, ecmps, reference, coms = run(leaning=True, duration=3.0)
    np.testing.assert_allclose(ecmps[-1][:2], reference.ecmp[:2], atol=1e-3)
    assert coms[-1][2] == pytest.approx(DZ_VRP, abs=1e-3)
    lean = -(B**2 / MASS) * UNKNOWN[2]  # what a vertical lean would have raised it by
    assert abs(lean) > 0.005


def test_without_leaning_an_ecmp_offset_stays() -> None:
    _, ecmps, reference, _ = run(leaning=False, duration=3.0)
    # Steady state of (5.63) under F: ξ − ξ_ref = bF/(m k_ξ), eCMP offset that plus b²F/m.
    expected = reference.ecmp + (B / (MASS * 3.0) + B**2 / MASS) * UNKNOWN
    np.testing.assert_allclose(ecmps[-1], expected, atol=1e-3)
    assert np.linalg.norm(ecmps[-1] - reference.ecmp) > 0.05


def test_force_limit_caps_the_estimate_without_windup() -> None:
    estimates, _, _, _ = run(leaning=True, k_F=8.0, duration=4.0, limit=30.0)
    norms = np.linalg.norm(estimates, axis=1)
    assert norms.max() == pytest.approx(30.0)
    # The force stops at 3 s; without anti-windup the estimate would stay saturated.
    after = norms[int(3.6 / DT) :]
    assert after.max() < 0.05 * 30.0


def test_bad_observer_gains_raise_named_errors() -> None:
    with pytest.raises(InvalidGainError, match="k_F"):
        DisturbanceObserver(MASS, 0.0, np.zeros(3))
    with pytest.raises(InvalidGainError, match="force_limit"):
        DisturbanceObserver(MASS, 1.0, np.zeros(3), force_limit=0.0)
