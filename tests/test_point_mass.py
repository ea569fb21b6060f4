import numpy as np
import pytest

from footfall.centroidal import CentroidalCommand, ComState
from footfall.errors import InvalidInputError, NonFiniteValueError, ShapeMismatchError
from footfall.footsteps import FlatTerrain, PointFootGait, straight_walk
from footfall.sim import Push, simulate_point_mass
from footfall.walking import StepAdjustment, WalkingController, WalkingParameters
from tests.walking_helpers import DZ_VRP, MASS

FOOTSTEPS = straight_walk(8, 0.3, 0.2, 0.5)
GAIT = PointFootGait(0.5)


def walk(adjustment: StepAdjustment, perturbations=()):  # type: ignore[no-untyped-def]
    parameters = WalkingParameters(MASS, DZ_VRP, step_adjustment=adjustment, max_adjustment=1.0)
    controller = WalkingController(FOOTSTEPS, GAIT, parameters, FlatTerrain())
    start = controller.planner.reference(controller.sequence(), 0.0).dcm
    log = simulate_point_mass(
        controller.update, ComState(start, np.zeros(3)), MASS, FlatTerrain(), 5.5, perturbations
    )
    return log.arrays(), log


def test_the_leg_only_pushes_along_the_leg() -> None:
    series, _ = walk(StepAdjustment.POINT_FOOT)
    leg = series["com"] - series["stance_foot"]
    force = series["applied_force"]
    cross = np.linalg.norm(np.cross(force, leg), axis=1)
    assert np.all(
        cross <= 1e-9 * np.linalg.norm(force, axis=1) * np.linalg.norm(leg, axis=1) + 1e-9
    )
    assert np.all(np.einsum("ij,ij->i", force, leg) >= 0.0)  # pushes, never pulls


def test_unperturbed_point_foot_walking_stays_on_the_plan() -> None:
    series, log = walk(StepAdjustment.POINT_FOOT)
    assert not log.fell
    planned = np.array([f.position for f in FOOTSTEPS])
    assert np.abs(series["footholds"] - planned).max() < 0.01  # [m]
    assert np.linalg.norm(series["dcm"] - series["dcm_ref"], axis=1).max() < 0.01


def test_without_step_adjustment_point_feet_fall() -> None:
    # Only the leg direction is actuated: small DCM errors diverge across the leg.
    _, log = walk(StepAdjustment.OFF)
    assert log.fell


def test_a_push_changes_the_velocity_by_its_amount() -> None:
    push = Push(1.2, np.array([0.0, 0.4, 0.0]))
    series, log = walk(StepAdjustment.POINT_FOOT, [push])
    assert not log.fell
    k = int(np.searchsorted(series["time"], 1.2))
    jump = series["com_velocity"][k + 1] - series["com_velocity"][k]
    smooth = series["com_velocity"][k] - series["com_velocity"][k - 1]
    np.testing.assert_allclose(jump - smooth, [0.0, 0.4, 0.0], atol=0.01)


def test_bad_controller_input_raises_named_errors() -> None:
    parameters = WalkingParameters(MASS, DZ_VRP)
    with pytest.raises(InvalidInputError, match="no footsteps"):
        WalkingController((), GAIT, parameters)
    controller = WalkingController(FOOTSTEPS, GAIT, parameters)
    with pytest.raises(NonFiniteValueError):
        controller.update(0.0, ComState(np.array([0.0, np.nan, 0.8]), np.zeros(3)))
    still = ComState(np.array([0.0, 0.0, 0.8]), np.zeros(3))
    with pytest.raises(NonFiniteValueError, match="applied_external_force must be finite"):
        controller.update(0.05, still, [0.0, np.nan, 0.0])
    with pytest.raises(ShapeMismatchError, match=r"applied_external_force must have shape \(3,\)"):
        controller.update(0.05, still, np.zeros(2))
    controller.update(0.1, still, [0, 0, 700])  # any numbers: a list of ints is taken
    with pytest.raises(InvalidInputError, match="increase"):
        controller.update(0.1, still)


def test_a_fixed_foothold_is_kept_until_placed_then_adjustment_resumes() -> None:
    parameters = WalkingParameters(
        MASS, DZ_VRP, step_adjustment=StepAdjustment.OFFSET, max_adjustment=1.0
    )
    controller = WalkingController(FOOTSTEPS, GAIT, parameters, FlatTerrain())
    start = controller.planner.reference(controller.sequence(), 0.0).dcm
    pushed = ComState(start, np.array([0.0, 0.5, 0.0]))  # moving off the plan
    controller.update(0.01, pushed)
    moved = controller.footholds[controller.placed_count]
    assert np.linalg.norm(moved - FOOTSTEPS[controller.placed_count].position) > 0.01
    where_it_lands = moved + np.array([0.02, 0.0, 0.0])
    controller.fix_next_foothold(where_it_lands)
    for t in (0.02, 0.03):  # the push still asks for adjustment; the fixed foothold stays
        controller.update(t, pushed)
        np.testing.assert_array_equal(controller.footholds[controller.placed_count], where_it_lands)
    placed = controller.placed_count
    controller.update(FOOTSTEPS[placed].touchdown_time, pushed)  # placed where it was fixed
    assert controller.placed_count == placed + 1
    np.testing.assert_array_equal(controller.footholds[placed], where_it_lands)
    next_planned = FOOTSTEPS[placed + 1].position
    assert np.linalg.norm(controller.footholds[placed + 1] - next_planned) > 0.01  # adjusted again


def test_fixing_a_foothold_after_the_last_placement_is_refused() -> None:
    controller = WalkingController(FOOTSTEPS, GAIT, WalkingParameters(MASS, DZ_VRP))
    controller.update(FOOTSTEPS[-1].touchdown_time, ComState(np.zeros(3) + 0.8, np.zeros(3)))
    with pytest.raises(InvalidInputError, match="every footstep"):
        controller.fix_next_foothold(np.zeros(3))


def test_a_fall_is_found_at_the_tick_a_check_at_every_tick_finds_it() -> None:
    # Free fall from 1 m: the CoM first comes within 0.3 m of the ground at the first tick
    # k with 1 - g (k dt)^2 / 2 < 0.3; the ground is checked in batches, and the log ends
    # there all the same.
    def falls(t: float, com: ComState, _: object) -> CentroidalCommand:
        return CentroidalCommand(np.zeros(3), (), np.zeros((0, 3)), 0)

    start = ComState(np.array([0.0, 0.0, 1.0]), np.zeros(3))
    log = simulate_point_mass(falls, start, MASS, FlatTerrain(), 2.0, dt=1e-3)
    first = int(np.ceil(np.sqrt(2.0 * 0.7 / 9.81) / 1e-3))
    assert log.fell
    assert log.fall_reason == "CoM too close to the ground"
    assert len(log.time) == first + 1
    assert log.time[-1] == pytest.approx(first * 1e-3)


def test_targets_computed_only_at_touch_down_give_the_same_walk() -> None:
    parameters = WalkingParameters(
        MASS, DZ_VRP, step_adjustment=StepAdjustment.POINT_FOOT, max_adjustment=1.0
    )
    logs = []
    for every_tick in (True, False):
        controller = WalkingController(
            FOOTSTEPS, GAIT, parameters, FlatTerrain(), targets_every_tick=every_tick
        )
        start = controller.planner.reference(controller.sequence(), 0.0).dcm
        push = Push(1.2, np.array([0.0, 0.4, 0.0]))
        logs.append(
            simulate_point_mass(
                controller.update, ComState(start, np.zeros(3)), MASS, FlatTerrain(), 4.0, [push]
            )
        )
    eager, lazy = logs
    assert not eager.fell
    assert len(eager.footholds) >= 8
    np.testing.assert_array_equal(lazy.footholds, eager.footholds)
    np.testing.assert_array_equal(np.array(lazy.com), np.array(eager.com))


def test_an_overstretched_leg_ends_the_run_at_its_first_tick() -> None:
    # Standing on a foot at the origin, the CoM coasts sideways at 1 m/s under a force that
    # holds its weight: the leg first exceeds 1.6 m at the first tick with 1 + (k dt)^2 > 1.6^2.
    def holds_weight(t: float, com: ComState, _: object) -> CentroidalCommand:
        return CentroidalCommand(np.array([0.0, 0.0, MASS * 9.81]), (0,), np.zeros((1, 3)), 0)

    start = ComState(np.array([0.0, 0.0, 1.0]), np.array([1.0, 0.0, 0.0]))
    log = simulate_point_mass(holds_weight, start, MASS, FlatTerrain(), 3.0, project=False)
    first = int(np.floor(np.sqrt(1.6**2 - 1.0) / 1e-3)) + 1
    assert log.fall_reason == "leg overstretched"
    assert len(log.time) == first + 1


def test_a_non_finite_commanded_force_is_refused() -> None:
    def nan_force(t: float, com: ComState, _: object) -> CentroidalCommand:
        return CentroidalCommand(np.full(3, np.nan), (0,), np.zeros((1, 3)), 0)

    start = ComState(np.array([0.0, 0.0, 1.0]), np.zeros(3))
    with pytest.raises(NonFiniteValueError):
        simulate_point_mass(nan_force, start, MASS, FlatTerrain(), 1.0, project=False)


def test_a_fall_before_a_non_finite_state_ends_the_run_as_a_fall() -> None:
    # Free fall from 1 m; the CoM comes within 0.3 m of the ground at 0.378 s, and from
    # 0.39 s on, in the same batch of fall checks, a NaN force is applied: the run ends at
    # the fall, as a check at every tick would have ended it.
    def falls_then_nan(t: float, com: ComState, _: object) -> CentroidalCommand:
        force = np.full(3, np.nan) if t >= 0.39 else np.zeros(3)
        return CentroidalCommand(force, (0,) if t >= 0.39 else (), np.zeros((1, 3)), 0)

    start = ComState(np.array([0.0, 0.0, 1.0]), np.zeros(3))
    log = simulate_point_mass(falls_then_nan, start, MASS, FlatTerrain(), 1.0, project=False)
    assert log.fall_reason == "CoM too close to the ground"
    assert len(log.time) == int(np.ceil(np.sqrt(2.0 * 0.7 / 9.81) / 1e-3)) + 1
