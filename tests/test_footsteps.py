import numpy as np
import numpy.typing as npt
import pytest

from footfall.errors import InvalidDurationError, InvalidInputError, NonFiniteValueError
from footfall.footsteps import (
    CraterTerrain,
    FlatTerrain,
    Footstep,
    HeightMapTerrain,
    Side,
    StairsTerrain,
    finite_foot_sequence,
    keep_soles_apart,
    point_foot_sequence,
    straight_walk,
    turning_walk,
)


def test_straight_walk_alternates_feet_on_the_terrain() -> None:
    terrain = CraterTerrain()
    steps = straight_walk(8, 0.3, 0.2, 0.5, terrain)
    assert len(steps) == 11
    assert [s.side for s in steps[:3]] == [Side.RIGHT, Side.LEFT, Side.RIGHT]
    for s in steps:
        assert s.position[2] == pytest.approx(terrain.height_at(s.position[0], s.position[1]))
        assert abs(s.position[1]) == pytest.approx(0.1)
    np.testing.assert_allclose(np.diff([s.touchdown_time for s in steps]), 0.5)
    np.testing.assert_allclose(np.diff([s.position[0] for s in steps[1:-1]]), 0.3)
    assert steps[-1].position[0] == steps[-2].position[0]  # feet side by side at the end


def test_turning_on_the_spot_rotates_the_feet_about_the_centre() -> None:
    steps = turning_walk(6, 0.0, 0.2, 0.5, turn_per_step=np.pi / 12)
    assert steps[-1].yaw == pytest.approx(np.pi / 2)
    for s in steps:
        assert np.hypot(s.position[0], s.position[1]) == pytest.approx(0.1)


# Talos's sole rectangle (sole frame: front 0.10, back 0.11, half width 0.069 m).
SOLE = np.array([[0.10, 0.069], [0.10, -0.069], [-0.11, -0.069], [-0.11, 0.069]])


def sole_distance(a: Footstep, b: Footstep) -> float:
    """Return the least distance [m] between two soles' outlines, sampled densely (< 0: overlap).

    Independent of the separating-axis test: 400 points along each outline, and a point
    of one inside the other counts as an overlap.
    """

    def outline(f: Footstep) -> np.ndarray:
        c, s = np.cos(f.yaw), np.sin(f.yaw)
        corners = f.position[:2] + SOLE @ np.array([[c, -s], [s, c]]).T
        ends = np.roll(corners, -1, axis=0)
        w = np.linspace(0.0, 1.0, 100, endpoint=False)[:, None, None]
        return (corners + w * (ends - corners)).reshape(-1, 2)

    def inside(points: np.ndarray, f: Footstep) -> bool:
        c, s = np.cos(f.yaw), np.sin(f.yaw)
        local = (points - f.position[:2]) @ np.array([[c, -s], [s, c]])
        return bool(
            np.any((local[:, 0] < 0.10) & (local[:, 0] > -0.11) & (abs(local[:, 1]) < 0.069))
        )

    pa, pb = outline(a), outline(b)
    if inside(pa, b) or inside(pb, a):
        return -1.0
    return float(np.min(np.linalg.norm(pa[:, None] - pb[None], axis=2)))


def test_footsteps_whose_soles_would_touch_move_outwards_until_they_keep_the_gap() -> None:
    # Talos's walk-turn: feet 17 cm apart turning on the spot by 22.5° a step.
    plan = turning_walk(4, 0.0, 0.17, 0.6, turn_per_step=np.radians(22.5))
    assert min(sole_distance(plan[i], plan[i - 1]) for i in range(2, len(plan))) < 0.0
    kept = keep_soles_apart(plan, SOLE, 0.01)
    assert kept[0] is plan[0]  # where the feet stand
    assert kept[1] is plan[1]
    for i in range(2, len(kept)):
        assert sole_distance(kept[i], kept[i - 1]) >= 0.01 - 1e-3  # sampling resolution
        moved = kept[i].position - plan[i].position
        lateral = kept[i].side.lateral_sign * np.array([-np.sin(plan[i].yaw), np.cos(plan[i].yaw)])
        assert moved[:2] @ lateral >= 0.0  # outwards only, along the foot's lateral axis
        np.testing.assert_allclose(moved[:2], (moved[:2] @ lateral) * lateral, atol=1e-12)
        assert moved[2] == 0.0
    # Parallel feet 17 cm apart are 3.2 cm apart: nothing moves, not even a copy.
    straight = straight_walk(4, 0.3, 0.17, 0.6)
    assert all(
        a is b for a, b in zip(keep_soles_apart(straight, SOLE, 0.01), straight, strict=True)
    )


def test_point_foot_sequence_keeps_the_ecmp_on_each_foot() -> None:
    steps = straight_walk(2, 0.3, 0.2, 0.5)
    sequence = point_foot_sequence(steps, 0.7)
    assert len(sequence.phases) == 5
    for k, phase in enumerate(sequence.phases):
        np.testing.assert_array_equal(phase.ecmp_start, steps[k].position)
        np.testing.assert_array_equal(phase.ecmp_end, steps[k].position)
        assert phase.support == (k,)
    assert sequence.end_time == pytest.approx(2.0 + 0.7)
    assert sequence.phase_index(0.74) == 1
    assert sequence.phase_index(-1.0) == 0
    assert sequence.phase_index(99.0) == 4


def test_finite_foot_sequence_has_double_support_and_heel_to_toe_phases() -> None:
    steps = straight_walk(3, 0.3, 0.2, 0.6)
    sequence = finite_foot_sequence(steps, 0.1, 0.05, 0.08, 1.0)
    kinds = [len(p.support) for p in sequence.phases]
    assert kinds == [2, 1, 2, 1, 2, 1, 2, 1, 2, 2]
    for before, after in zip(sequence.phases, sequence.phases[1:], strict=False):
        np.testing.assert_allclose(before.ecmp_end, after.ecmp_start)  # waypoints chain
        assert after.start_time == pytest.approx(before.end_time)
    single = sequence.phases[1]
    np.testing.assert_allclose(single.ecmp_end - single.ecmp_start, [0.13, 0.0, 0.0])


def test_terrains_give_their_heights() -> None:
    stairs = StairsTerrain.from_rises(1.0, 0.3, [0.12, 0.12, -0.18])
    np.testing.assert_allclose(stairs.height([0.5, 1.1, 1.4, 1.9], 0.0), [0, 0.12, 0.24, 0.06])
    crater = CraterTerrain()
    r = np.linspace(0, 4, 81)
    h = crater.height(crater.center[0] + r, crater.center[1] + 0 * r)
    assert h.max() == pytest.approx(0.5)
    assert h.min() == pytest.approx(-0.1)
    np.testing.assert_allclose([crater.height_at(3.5 + v, 0.0) for v in r], h, atol=1e-12)
    grid = HeightMapTerrain([0.0, 1.0], [0.0, 1.0], [[0.0, 0.0], [1.0, 1.0]])
    assert grid.height_at(0.25, 0.5) == pytest.approx(0.25)
    assert grid.height_at(5.0, 0.5) == pytest.approx(1.0)  # held at the border


def test_ray_meets_the_ground_where_the_height_function_says() -> None:
    crater = CraterTerrain()
    hit = crater.intersect_ray([2.0, 0.0, 1.5], [2.6, 0.3, 0.2])
    assert hit[2] == pytest.approx(crater.height_at(hit[0], hit[1]), abs=1e-9)
    direction = np.array([0.6, 0.3, -1.3])
    along = (hit - [2.0, 0.0, 1.5]) / np.linalg.norm(hit - [2.0, 0.0, 1.5])
    np.testing.assert_allclose(along, direction / np.linalg.norm(direction), atol=1e-6)
    flat = FlatTerrain(0.2)
    np.testing.assert_allclose(flat.intersect_ray([0, 0, 1.0], [0.4, 0, 0.6]), [0.8, 0, 0.2])


def test_only_a_flat_floor_claims_one_height() -> None:
    # What is compiled for ground of one height (the joystick's footholds) must not be used
    # for a subclass whose own height varies, whichever of the two height methods it overrides.
    class Ramp(FlatTerrain):
        def height(self, x: npt.ArrayLike, y: npt.ArrayLike) -> np.ndarray:
            return 0.1 * np.asarray(x, dtype=float) + 0.0 * np.asarray(y)

    class Bump(FlatTerrain):
        def height_at(self, x: float, y: float) -> float:
            return 0.05 if abs(x) < 0.2 else 0.0

    assert FlatTerrain(0.2).uniform_height() == 0.2
    assert Ramp().uniform_height() is None
    assert Bump().uniform_height() is None


def test_bad_plans_raise_named_errors() -> None:
    a = Footstep(np.zeros(3), Side.LEFT, 0.0)
    b = Footstep(np.ones(3), Side.RIGHT, 0.0)
    with pytest.raises(InvalidDurationError, match="strictly increasing"):
        point_foot_sequence((a, b), 0.5)
    with pytest.raises(InvalidInputError, match="at least 1"):
        point_foot_sequence((), 0.5)
    with pytest.raises(InvalidDurationError, match="positive"):
        point_foot_sequence((a,), 0.0)
    with pytest.raises(NonFiniteValueError):
        Footstep(np.array([0.0, np.nan, 0.0]), Side.LEFT, 0.0)
    with pytest.raises(InvalidDurationError, match="no single support"):
        finite_foot_sequence(straight_walk(1, 0.3, 0.2, 0.2), 0.3, 0.0, 0.0, 1.0)
    with pytest.raises(InvalidInputError, match="steps"):
        straight_walk(-1, 0.3, 0.2, 0.5)
    with pytest.raises(InvalidInputError, match="below the ground"):
        FlatTerrain().intersect_ray([0, 0, -1.0], [0, 0, -2.0])
    with pytest.raises(InvalidInputError, match="does not reach"):
        FlatTerrain().intersect_ray([0, 0, 1.0], [0, 0, 2.0])
