"""The whole-body embedding with scripted reduced controllers (no gait, no simulator)."""

import math
from collections.abc import Mapping

import numpy as np
import numpy.typing as npt
import pytest

from footfall._typing import FloatArray
from footfall.centroidal import CentroidalCommand, ComState
from footfall.errors import InvalidInputError
from footfall.footsteps import Side
from footfall.math import from_rotation_matrix
from footfall.robot import TALOS, RobotModel
from footfall.wbc import FrameReference, SolveStatus
from footfall.whole_body import BodyCommand, FootMeasurement, SwingGoal, WholeBodyEmbedding
from footfall.whole_body.embedding import missing_weight
from footfall.whole_body.swing import FROZEN_BEFORE_TOUCHDOWN

LEFT, RIGHT = "footfall_left_sole", "footfall_right_sole"
TOUCHDOWN = 0.5  # [s]


class Scripted:
    """Both feet down until 0.01 s, then the right foot swings 10 cm forward."""

    initial_heading: float | None = None

    def __init__(self, robot: RobotModel) -> None:
        self.weight = np.array([0.0, 0.0, robot.total_mass * 9.81])
        self.target = robot.frame_placement(RIGHT).translation + np.array([0.1, 0.0, 0.0])
        self.applied: list[FloatArray | None] = []
        self.frozen: list[tuple[Side, FloatArray]] = []
        self.frame_targets: dict[str, FrameReference] = {}
        self.max_acceleration = math.inf  # the swing goal's bound on a moving target's re-plan

    def update(
        self,
        t: float,
        com: ComState,
        applied_force: npt.ArrayLike | None,
        feet: Mapping[Side, FootMeasurement] | None = None,
    ) -> BodyCommand:
        self.applied.append(None if applied_force is None else np.asarray(applied_force))
        centroidal = CentroidalCommand(self.weight, (), np.zeros((0, 3)), 0)
        if t < 0.01:
            return BodyCommand(self.weight, (Side.LEFT, Side.RIGHT), centroidal)
        goal = SwingGoal(
            self.target,
            0.0,
            TOUCHDOWN,
            step=1,
            report_frozen=True,
            max_acceleration=self.max_acceleration,
        )
        return BodyCommand(
            self.weight,
            (Side.LEFT,),
            centroidal,
            swing={Side.RIGHT: goal},
            frame_targets=self.frame_targets,
            heading=0.1,
        )

    def swing_target_frozen(self, side: Side, position: FloatArray) -> None:
        self.frozen.append((side, position))


@pytest.fixture
def robot() -> RobotModel:
    robot = RobotModel(TALOS)
    robot.update(robot.reference_configuration, np.zeros(robot.nv))
    return robot


def test_stance_feet_are_contacts_and_a_swing_goal_becomes_a_swing(robot: RobotModel) -> None:
    reduced = Scripted(robot)
    embedding = WholeBodyEmbedding(robot, reduced)
    torso = robot.description.torso_frame
    first = embedding.update(0.0)
    assert first.result.status is SolveStatus.OPTIMAL
    assert first.stance == (Side.LEFT, Side.RIGHT)
    assert set(first.result.wrenches) == {LEFT, RIGHT}
    assert set(first.references) == {torso}  # no swing: the torso only
    # Without an initial heading the torso holds its orientation as it is.
    held = from_rotation_matrix(robot.frame_placement(torso).rotation)
    orientation = first.references[torso].orientation
    assert orientation is not None
    np.testing.assert_array_equal(orientation.zeta, held)
    assert reduced.applied == [None]  # nothing applied before the first tick

    second = embedding.update(0.02)
    assert second.stance == (Side.LEFT,)
    assert set(second.result.wrenches) == {LEFT}
    assert embedding.wbc.feet[RIGHT].reference is second.references[RIGHT]
    assert embedding.wbc.feet[LEFT].reference is None  # a standing foot is its contact
    commanded = np.sum([w[:3] for w in first.result.wrenches.values()], axis=0)
    assert reduced.applied[1] is not None
    np.testing.assert_allclose(reduced.applied[1], commanded)  # fed back without a sensor
    embedding.update(0.03, np.array([1.0, 2.0, 3.0]))
    np.testing.assert_array_equal(reduced.applied[2], [1.0, 2.0, 3.0])  # or measured
    assert reduced.frozen == []

    late = TOUCHDOWN - FROZEN_BEFORE_TOUCHDOWN + 0.005
    tick = embedding.update(late)
    assert [side for side, _ in reduced.frozen] == [Side.RIGHT]
    np.testing.assert_allclose(reduced.frozen[0][1], reduced.target)
    swing = tick.references[RIGHT]
    assert swing.position is not None
    assert swing.position[0] == pytest.approx(reduced.target[0], abs=0.01)  # nearly there


@pytest.mark.parametrize("bound", [math.inf, 15.0])
def test_a_late_move_of_the_target_beyond_the_goal_s_bound_lands_part_way(
    robot: RobotModel, bound: float
) -> None:
    reduced = Scripted(robot)
    reduced.max_acceleration = bound  # [m/s²]
    embedding = WholeBodyEmbedding(robot, reduced)
    embedding.update(0.0)
    embedding.update(0.02)
    planned = reduced.target.copy()
    reduced.target = planned + np.array([0.0, 0.2, 0.0])  # 20 cm sideways, 0.1 s before
    embedding.update(0.4)  # (10/√3) 0.2 m / (0.1 s)² = 115 m/s² to follow in full
    embedding.update(TOUCHDOWN - FROZEN_BEFORE_TOUCHDOWN + 0.005)
    landing = reduced.frozen[-1][1]
    share = (landing[1] - planned[1]) / 0.2
    np.testing.assert_allclose(landing[[0, 2]], planned[[0, 2]], atol=1e-12)
    if math.isinf(bound):
        assert share == pytest.approx(1.0, abs=1e-12)
    else:
        assert 0.0 < share < 0.3


def test_frame_targets_reach_the_frame_tasks_and_unknown_frames_are_refused(
    robot: RobotModel,
) -> None:
    reduced = Scripted(robot)
    embedding = WholeBodyEmbedding(robot, reduced)
    torso = robot.description.torso_frame
    upright = FrameReference(orientation=embedding.update(0.0).references[torso].orientation)
    reduced.frame_targets = {torso: upright}  # overrides the heading
    assert embedding.update(0.02).references[torso] is upright
    reduced.frame_targets = {"gripper_left_base_link": upright}
    with pytest.raises(InvalidInputError, match="gripper_left_base_link"):
        embedding.update(0.03)


def test_a_second_frame_task_on_a_frame_is_refused(robot: RobotModel) -> None:
    from footfall.wbc import FrameAxes, FrameTask

    torso = robot.description.torso_frame
    for frame in (LEFT, torso):
        twin = FrameTask(frame, 1.0, (-10.0, -10.0), FrameAxes.POSITION)
        with pytest.raises(InvalidInputError, match="has a frame task already"):
            WholeBodyEmbedding(robot, Scripted(robot), extra_tasks=(twin,))
    hand = FrameTask("gripper_left_base_link", 1.0, (-10.0, -10.0), FrameAxes.POSITION)
    with pytest.raises(InvalidInputError, match="has a frame task already"):
        WholeBodyEmbedding(robot, Scripted(robot), extra_tasks=(hand, hand))


class Standing(Scripted):
    """Stands on ``stance`` as given, whatever it holds (a user's controller)."""

    def __init__(self, robot: RobotModel, stance: object) -> None:
        super().__init__(robot)
        self.stance = stance

    def update(
        self,
        t: float,
        com: ComState,
        applied_force: npt.ArrayLike | None,
        feet: Mapping[Side, FootMeasurement] | None = None,
    ) -> BodyCommand:
        centroidal = CentroidalCommand(self.weight, (), np.zeros((0, 3)), 0)
        return BodyCommand(self.weight, self.stance, centroidal)  # type: ignore[arg-type]


def test_a_stance_foot_that_is_no_side_is_refused_by_name(robot: RobotModel) -> None:
    with pytest.raises(InvalidInputError, match="unknown feet \\['front'\\]"):
        WholeBodyEmbedding(robot, Standing(robot, ("front",))).update(0.0)


def test_a_stance_given_as_a_list_stands_as_its_tuple(robot: RobotModel) -> None:
    tick = WholeBodyEmbedding(robot, Standing(robot, [Side.LEFT, Side.RIGHT])).update(0.0)
    assert set(tick.result.wrenches) == {LEFT, RIGHT}


def test_only_the_vertical_part_of_a_force_estimate_is_weight_for_the_qp() -> None:
    # A heavier robot's or a payload's weight acts like gravity, on every body; a push
    # acts at a point the estimate does not know (see missing_weight).
    np.testing.assert_array_equal(missing_weight(np.array([30.0, -20.0, -88.0])), [0, 0, -88.0])
    assert missing_weight(None) is None
