import dataclasses

import numpy as np
import pytest

from footfall.errors import InvalidInputError
from footfall.footsteps import StairsTerrain
from footfall.math import IDENTITY, QuaternionSpline, rotation_angle, to_rotation_matrix
from footfall.wbc import FrameReference
from footfall.whole_body import SwingTrajectory, heading, yaw_quaternion
from footfall.whole_body.swing import FROZEN_BEFORE_TOUCHDOWN

START, TARGET = np.array([0.0, 0.1, 0.0]), np.array([0.6, 0.12, 0.12])


def swing() -> SwingTrajectory:
    return SwingTrajectory.plan(START, 0.0, TARGET, 0.4, 1.0, 0.5, 0.05)


def test_meets_the_boundary_conditions_and_the_mid_swing_apex() -> None:
    s = swing()
    for t, position in ((1.0, START), (1.5, TARGET)):
        ref = s.reference(t)
        np.testing.assert_allclose(ref.position, position, rtol=0.0, atol=1e-12)
        np.testing.assert_allclose(ref.velocity, 0.0, atol=1e-10)
        np.testing.assert_allclose(ref.acceleration, 0.0, atol=1e-9)
    assert s.reference(1.25).position[2] == pytest.approx(TARGET[2] + 0.05)
    # At rest before lift-off and after touchdown.
    np.testing.assert_allclose(s.reference(0.5).position, START, rtol=0.0, atol=1e-12)
    np.testing.assert_allclose(s.reference(2.0).velocity, 0.0)


def test_derivatives_match_finite_differences() -> None:
    s, h = swing(), 1e-6
    for t in np.linspace(1.05, 1.45, 7):
        ref = s.reference(t)
        ahead, behind = s.reference(t + h), s.reference(t - h)
        np.testing.assert_allclose(
            ref.velocity, (ahead.position - behind.position) / (2 * h), atol=1e-6
        )
        np.testing.assert_allclose(
            ref.acceleration, (ahead.velocity - behind.velocity) / (2 * h), atol=1e-4
        )


def test_orientation_turns_from_the_start_to_the_target_yaw() -> None:
    s = swing()
    assert rotation_angle(IDENTITY, s.reference(1.0).orientation.zeta) == pytest.approx(
        0.0, abs=1e-7
    )
    assert rotation_angle(IDENTITY, s.reference(1.5).orientation.zeta) == pytest.approx(0.4)


def test_retarget_continues_the_reference_and_lands_on_the_new_target() -> None:
    s = swing()
    moved = TARGET + np.array([0.1, -0.05, 0.0])
    r = s.retarget(1.2, moved)
    before, after = s.reference(1.2), r.reference(1.2)
    np.testing.assert_allclose(after.position, before.position, atol=1e-12)
    np.testing.assert_allclose(after.velocity, before.velocity, atol=1e-10)
    np.testing.assert_allclose(after.acceleration, before.acceleration, atol=1e-8)
    end = r.reference(1.5)
    np.testing.assert_allclose(end.position, moved, atol=1e-12)
    np.testing.assert_allclose(end.velocity, 0.0, atol=1e-9)
    assert r.reference(1.25).position[2] == pytest.approx(TARGET[2] + 0.05)
    # Too close to touchdown: the target is kept.
    assert s.retarget(1.5 - 0.5 * FROZEN_BEFORE_TOUCHDOWN, moved) is s


CORNERS = np.array([[0.1, 0.07, 0.0], [0.1, -0.07, 0.0], [-0.11, -0.07, 0.0], [-0.11, 0.07, 0.0]])


def lowest_clearance(s: SwingTrajectory, stairs: StairsTerrain) -> float:
    """The least height of the sole above the ground under its ends, at 1 ms steps."""
    margins = []
    for t in np.arange(s.start_time, s.end_time, 1e-3):
        x, _, z = s.reference(t).position
        ground = stairs.height(np.array([x - 0.11, x + 0.1]), np.zeros(2)).max()
        margins.append(z - ground)
    return float(min(margins))


@pytest.mark.parametrize("rise", [0.12, -0.12, -0.18, 0.03])
def test_the_sole_clears_the_stair_edge(rise: float) -> None:
    # Fig. 5.12's steps: a 30 cm tread, the foot from the middle of one to the next.
    stairs = StairsTerrain.from_rises(0.15, 0.3, [rise])
    start, target = np.array([0.0, 0.0, 0.0]), np.array([0.3, 0.0, rise])
    naive = SwingTrajectory.plan(start, 0.0, target, 0.0, 0.0, 0.5, 0.05)
    aware = SwingTrajectory.plan(start, 0.0, target, 0.0, 0.0, 0.5, 0.05, stairs, CORNERS)
    if abs(rise) > 0.1:  # the thesis's profile cuts the edge of a high step ...
        assert lowest_clearance(naive, stairs) < -0.01
    assert lowest_clearance(aware, stairs) > -1e-3  # ... the raised apex does not
    assert aware.apex_height >= naive.apex_height


def test_the_sole_steps_over_a_tread_higher_than_both_ends() -> None:
    # Climbing stairs one foot per tread, each foot passes over the tread between.
    # The sole's toe starts 2 cm and its heel ends 3 cm from the risers of the tread between.
    bump = StairsTerrain.from_rises(0.15, 0.3, [0.12, -0.12])
    start, target = np.array([0.03, 0.0, 0.0]), np.array([0.56, 0.0, 0.0])
    s = SwingTrajectory.plan(start, 0.0, target, 0.0, 0.0, 0.55, 0.05, bump, CORNERS)
    assert lowest_clearance(s, bump) > -1e-3
    assert s.horizontal_start > s.start_time  # the foot rose before it moved
    assert_continuous(s)


def test_derivatives_are_continuous() -> None:
    assert_continuous(swing())
    # A re-planned swing holds from the re-planning instant on.
    assert_continuous(swing().retarget(1.2, TARGET + np.array([0.1, -0.05, 0.0])), 1.2)


def assert_continuous(s: SwingTrajectory, since: float | None = None) -> None:
    for t in np.arange((since or s.start_time) + 0.001, s.end_time, 0.001):
        a, b = s.reference(t - 1e-7), s.reference(t + 1e-7)
        np.testing.assert_allclose(a.velocity, b.velocity, atol=1e-4)
        np.testing.assert_allclose(a.acceleration, b.acceleration, atol=1e-2)


def test_impossible_terrain_is_refused() -> None:
    wall = StairsTerrain.from_rises(0.15, 0.3, [3.0, -3.0])
    with pytest.raises(InvalidInputError, match="clears the terrain"):
        SwingTrajectory.plan([0, 0, 0], 0.0, [0.6, 0, 0], 0.0, 0.0, 0.5, 0.05, wall, CORNERS)


def test_bad_input_raises() -> None:
    with pytest.raises(InvalidInputError):
        SwingTrajectory.plan(START, 0.0, TARGET, 0.0, 0.0, 0.5, -0.01)
    with pytest.raises(InvalidInputError):
        SwingTrajectory.plan(START, 0.0, TARGET, 0.0, 0.0, 0.0, 0.05)


def test_a_swing_reference_is_its_frame_task_s_reference() -> None:
    reference = swing().reference(1.2)
    assert isinstance(reference, FrameReference)  # the embedding hands it to the task as is
    for part in (reference.position, reference.velocity, reference.acceleration):
        assert part is not None
        assert part.shape == (3,)
    assert reference.orientation is not None


def test_an_orientation_through_more_than_two_waypoints_is_refused() -> None:
    s = swing()
    turning = QuaternionSpline(
        [1.0, 1.25, 1.5], [IDENTITY, yaw_quaternion(0.2), yaw_quaternion(0.4)]
    )
    with pytest.raises(InvalidInputError, match="two waypoints, not 3"):
        dataclasses.replace(s, orientation=turning)


# Around mid-swing, where a kept apex condition made the spikes. Later re-plans to a 15 cm
# higher target need large accelerations by physics (0.1 s before touchdown: ~200 m/s²).
@pytest.mark.parametrize("when", [0.1, 0.15, 0.17, 0.19, 0.21])
def test_a_higher_target_late_in_the_swing_keeps_the_profile_tame(when: float) -> None:
    s = SwingTrajectory.plan([0, 0, 0], 0.0, [0.3, 0, 0], 0.0, 0.0, 0.4, 0.05)
    r = s.retarget(when, [0.3, 0.0, 0.15])
    times = np.arange(when, 0.4, 1e-3)
    z = np.array([r.reference(t).position[2] for t in times])
    zdd = np.array([r.reference(t).acceleration[2] for t in times])
    assert z.max() <= 0.05 + 0.15 + 1e-9  # no higher than the old apex plus the rise
    assert np.abs(zdd).max() < 60.0  # [m/s²]; the mid-swing condition kept gave 716
    assert r.reference(0.4).position[2] == pytest.approx(0.15)


@pytest.mark.parametrize("yaw", [0.0, 0.7, -2.9, np.pi - 1e-6])
def test_heading_is_the_yaw_of_a_yaw_rotation(yaw: float) -> None:
    assert heading(to_rotation_matrix(yaw_quaternion(yaw))) == pytest.approx(yaw, abs=1e-12)


def horizontal_peak(s: SwingTrajectory, since: float) -> float:
    """The largest horizontal acceleration [m/s²] of ``s`` after ``since``, sampled at 0.1 ms."""
    times = np.arange(since, s.end_time, 1e-4)
    return max(float(np.linalg.norm(s.reference(t).acceleration[:2])) for t in times)


@pytest.mark.parametrize("when", [1.2, 1.35, 1.42])
def test_a_bounded_retarget_moves_the_target_only_as_far_as_the_bound_allows(when: float) -> None:
    s = swing()
    moved = TARGET + np.array([0.0, 0.15, 0.0])  # 15 cm sideways
    kept_peak, free_peak = horizontal_peak(s, when), horizontal_peak(s.retarget(when, moved), when)
    bound = kept_peak + 0.3 * (free_peak - kept_peak)  # [m/s²]: the move needs more
    bounded = s.retarget(when, moved, max_acceleration=bound)
    # The foot lands part-way along the move, and the re-plan keeps to the bound (the
    # retarget checks 21 instants; between them the peak may lie 1 % higher).
    share = (bounded.target[1] - TARGET[1]) / (moved[1] - TARGET[1])
    assert 0.0 < share < 1.0
    np.testing.assert_allclose(bounded.target, TARGET + share * (moved - TARGET), atol=1e-12)
    np.testing.assert_allclose(bounded.reference(s.end_time).position, bounded.target, atol=1e-12)
    assert horizontal_peak(bounded, when) <= 1.01 * bound
    # It is the largest such share: 5 % more of the move exceeds the bound.
    further = TARGET + 1.05 * share * (moved - TARGET)
    assert horizontal_peak(s.retarget(when, further), when) > bound
    assert_continuous(bounded, when)


def test_a_bounded_retarget_takes_a_move_within_the_bound_in_full() -> None:
    s = swing()
    moved = TARGET + np.array([0.01, 0.0, 0.0])
    bounded = s.retarget(1.2, moved, max_acceleration=1e3)
    np.testing.assert_allclose(bounded.target, moved, atol=1e-15)


def test_a_bound_below_the_swing_s_own_peak_still_lets_a_target_move_back() -> None:
    # The swing needs its own peak anyway: a move that does not raise it is taken, and a
    # bound of zero keeps the target where it is otherwise.
    s = swing()
    moved = TARGET + np.array([0.1, 0.0, 0.0])
    away = s.retarget(1.2, moved, max_acceleration=0.0)
    np.testing.assert_allclose(away.target, TARGET, atol=1e-12)
    toward = s.retarget(1.2, TARGET - np.array([0.02, 0.0, 0.0]), max_acceleration=0.0)
    assert toward.target[0] < TARGET[0]
