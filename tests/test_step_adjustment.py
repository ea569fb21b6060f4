import numpy as np
import pytest

from footfall.centroidal import point_foot_leg_force
from footfall.errors import RankDeficientError
from footfall.footsteps import (
    FiniteFootGait,
    FlatTerrain,
    PointFootGait,
    finite_foot_sequence,
    point_foot_sequence,
)
from footfall.walking import (
    DcmPlanner,
    adjustment_gains,
    constant_vrp_between,
    point_foot_target,
    step_adjustment,
    time_constant,
)
from tests.walking_helpers import DZ_VRP, crater_footsteps

B = time_constant(DZ_VRP)
FOOTSTEPS = crater_footsteps(6)
GAIT = FiniteFootGait(0.15, 0.05, 0.08, 1.0)


def shifted(offset: np.ndarray, first_adjustable: int):  # type: ignore[no-untyped-def]
    return GAIT.sequence(
        tuple(
            f.moved_to(f.position + offset) if i >= first_adjustable else f
            for i, f in enumerate(FOOTSTEPS)
        )
    )


def weights(first_adjustable: int) -> tuple[np.ndarray, np.ndarray]:
    base, unit = GAIT.sequence(FOOTSTEPS), shifted(np.array([1.0, 0, 0]), first_adjustable)
    v_start = np.array(
        [(u.ecmp_start - b.ecmp_start)[0] for b, u in zip(base.phases, unit.phases, strict=True)]
    )
    v_end = np.array(
        [(u.ecmp_end - b.ecmp_end)[0] for b, u in zip(base.phases, unit.phases, strict=True)]
    )
    return v_start, v_end


@pytest.mark.parametrize("first_adjustable", [3, 5, 8])
def test_adjustment_gains_5_65_match_replanning_with_moved_contacts(first_adjustable: int) -> None:
    planner = DcmPlanner(DZ_VRP, preview=None)
    base = GAIT.sequence(FOOTSTEPS)
    v_start, v_end = weights(first_adjustable)
    alpha = adjustment_gains(base.phases, v_start, v_end, B)
    delta = np.array([0.013, -0.021, 0.0])
    before = planner.boundary_dcms(base.phases)[0]
    after = planner.boundary_dcms(shifted(delta, first_adjustable).phases)[0]
    np.testing.assert_allclose(after - before, alpha[:, None] * delta, atol=1e-12)  # (5.64)


def test_adjusted_plan_starts_the_first_affected_phase_at_the_previewed_dcm() -> None:
    planner = DcmPlanner(DZ_VRP, preview=4)
    sequence = GAIT.sequence(FOOTSTEPS)
    t = 1.3  # inside a single-support phase; footsteps from index 3 on are not yet placed
    reference = planner.reference(sequence, t)
    k = reference.phase
    v_start, v_end = weights(3)
    phases = planner.previewed_phases(sequence, k)
    n = len(phases)
    alpha = adjustment_gains(phases, v_start[k : k + n], v_end[k : k + n], B)
    affected = int(np.nonzero((v_start[k : k + n] > 0) | (v_end[k : k + n] > 0))[0][0])
    dcm_error = np.array([0.04, -0.07, 0.01])
    offset = step_adjustment(dcm_error, alpha[affected])  # (5.67)
    adjusted = planner.reference(shifted(offset, 3), t)
    change = adjusted.phase_initial_dcms[affected] - reference.phase_initial_dcms[affected]
    np.testing.assert_allclose(change, dcm_error, atol=1e-12)  # (5.66)
    # The current VRP reference is untouched (it lies on placed feet), and the adjusted
    # VRP reference is continuous across every phase boundary.
    np.testing.assert_allclose(adjusted.vrp, reference.vrp, atol=1e-12)
    for phase in shifted(offset, 3).phases[1:]:
        before = planner.reference(shifted(offset, 3), phase.start_time - 1e-10).vrp
        np.testing.assert_allclose(
            before, planner.reference(shifted(offset, 3), phase.start_time).vrp, atol=1e-8
        )


def test_point_foot_target_lies_on_the_ground_and_the_ideal_force_line() -> None:
    com, dcm = np.array([0.3, 0.05, 0.8]), np.array([0.45, 0.12, 0.8])
    final = np.array([0.7, -0.1, 0.8])
    ground = FlatTerrain(0.0)
    target = point_foot_target(com, dcm, final, 0.5, B, DZ_VRP, ground)
    assert target[2] == pytest.approx(0.0)
    ideal_ecmp = constant_vrp_between(dcm, final, 0.5, B) - [0, 0, DZ_VRP]
    line = (ideal_ecmp - com) / np.linalg.norm(ideal_ecmp - com)
    np.testing.assert_allclose((target - com) / np.linalg.norm(target - com), line, atol=1e-9)
    # The constant VRP carries the DCM to the final DCM in T: ξ(T) = r + e^(T/b)(ξ₀ − r).
    vrp = constant_vrp_between(dcm, final, 0.5, B)
    np.testing.assert_allclose(vrp + np.exp(0.5 / B) * (dcm - vrp), final, atol=1e-12)


def test_point_foot_leg_only_pushes_along_itself() -> None:
    com, foot = np.array([0.0, 0.0, 0.8]), np.array([0.1, -0.1, 0.0])
    desired = np.array([30.0, -20.0, 700.0])
    force = point_foot_leg_force(desired, com, foot)
    leg = (foot - com) / np.linalg.norm(foot - com)
    np.testing.assert_allclose(np.cross(force, leg), 0.0, atol=1e-12)  # along the leg
    assert force @ leg < 0  # pushes the CoM away from the foot
    np.testing.assert_allclose(force, leg * (leg @ desired))  # (6.46)
    # (5.87) in eCMP form gives the same: r_feas = x + u uᵀ(r_des − x), F = (m/b²)(x − r)
    c = B**2 / 60.0
    ecmp_des = com - c * desired
    ecmp_feas = com + leg * (leg @ (ecmp_des - com))
    np.testing.assert_allclose(force, (com - ecmp_feas) / c)
    pulling = point_foot_leg_force(np.array([0.0, 0.0, -100.0]), com, foot)
    np.testing.assert_array_equal(pulling, np.zeros(3))  # would pull: no force instead


def test_alpha_zero_raises() -> None:
    with pytest.raises(RankDeficientError, match="α_FA"):
        step_adjustment(np.ones(3), 0.0)


def test_point_foot_gait_builds_the_same_phases_as_the_function() -> None:
    a = PointFootGait(0.3).sequence(FOOTSTEPS)
    b = point_foot_sequence(FOOTSTEPS, 0.3)
    assert [p.start_time for p in a.phases] == [p.start_time for p in b.phases]
    c = finite_foot_sequence(FOOTSTEPS, 0.15, 0.05, 0.08, 1.0)
    assert [p.start_time for p in GAIT.sequence(FOOTSTEPS).phases] == [
        p.start_time for p in c.phases
    ]
