"""The point-mass loop's compiled ticks against the controllers' own updates, tick by tick.

Between its events a controller's compiled tick stands for its Python update
(:class:`~footfall.sim.point_mass.TickedController`). Each run below is simulated twice:
once with the controller itself (the loop runs its compiled ticks and calls ``update``
only at events) and once with a twin's ``update`` as a plain callable (called every tick). The
logs must be equal to the last bit, and the compiled run must leave most ticks to the core.
"""

import numpy as np
import pytest

from footfall import _core
from footfall._typing import FloatArray
from footfall.centroidal import CentroidalCommand, ComState
from footfall.footsteps import CraterTerrain, FlatTerrain, PointFootGait, straight_walk
from footfall.running import GaitDesign, Joystick, RunningController, RunningParameters
from footfall.sim import ForceRamp, ForceWindow, Push, SimulationLog, simulate_point_mass
from footfall.walking import StepAdjustment, WalkingController, WalkingParameters

DURATION = 6.0  # [s]


class Counted:
    """A controller with compiled ticks that counts the calls of its update."""

    def __init__(self, controller: WalkingController | RunningController) -> None:
        self.controller = controller
        self.calls = 0

    @property
    def compiled_ticks(self) -> _core.CompiledTicks | None:
        return self.controller.compiled_ticks

    def update(self, t: float, com: ComState, applied: FloatArray) -> CentroidalCommand:
        self.calls += 1
        return self.controller.update(t, com, applied)


def assert_same_logs(compiled: SimulationLog, python: SimulationLog) -> None:
    assert compiled.fell == python.fell
    assert compiled.fall_reason == python.fall_reason
    a, b = compiled.arrays(), python.arrays()
    assert a.keys() == b.keys()
    for name in a:
        np.testing.assert_array_equal(a[name], b[name], err_msg=name)


def walker() -> WalkingController:
    footsteps = straight_walk(10, 0.3, 0.2, 0.5, CraterTerrain())
    parameters = WalkingParameters(
        60.0,
        0.8,
        step_adjustment=StepAdjustment.POINT_FOOT,
        observer_force_limit=200.0,
        max_adjustment=1.0,
    )
    return WalkingController(
        footsteps, PointFootGait(0.5), parameters, CraterTerrain(), targets_every_tick=False
    )


WALK_PERTURBATIONS = (
    ForceWindow(1.0, 2.5, np.array([0.0, 40.0, 0.0])),  # the observer's limit acts
    ForceRamp(3.0, 4.0, np.array([-20.0, 0.0, -30.0])),
    Push(2.7, np.array([0.3, -0.2, 0.0])),
)


def test_the_walkers_compiled_ticks_are_its_updates() -> None:
    compiled, python = walker(), walker()
    start = ComState(compiled.planner.reference(compiled.sequence(), 0.0).dcm, np.zeros(3))
    counted = Counted(compiled)
    run = simulate_point_mass(counted, start, 60.0, CraterTerrain(), DURATION, WALK_PERTURBATIONS)
    every = simulate_point_mass(
        python.update, start, 60.0, CraterTerrain(), DURATION, WALK_PERTURBATIONS
    )
    assert not run.fell
    assert len(run.time) == round(DURATION / 1e-3) + 1
    assert_same_logs(run, every)
    assert counted.calls < 0.01 * len(run.time)  # a tick per phase change and placement


@pytest.mark.parametrize("leg_control", [False, True], ids=["guarded-flights", "held-flights"])
def test_the_runners_compiled_ticks_are_its_updates(leg_control: bool) -> None:
    def runner() -> RunningController:
        joystick = Joystick([0.0, 2.0, 4.0], [0.0, 3.0, 3.0], [0.0, 0.0, 0.5])
        parameters = RunningParameters(
            50.0,
            preview=4,
            max_touchdown_leg=0.95 if leg_control else None,
            gait_design=GaitDesign() if leg_control else None,
            impact_replan=0.03,
        )
        return RunningController(joystick, parameters, preview_every_tick=False)

    compiled, python = runner(), runner()
    start = ComState(np.array([0.0, 0.0, 1.0]), np.zeros(3))
    perturbations = (
        ForceWindow(2.0, 3.0, np.array([0.0, -40.0, -50.0])),  # flights off their parabola
        Push(4.3, np.array([-0.3, 0.2, 0.1])),
    )
    counted = Counted(compiled)
    run = simulate_point_mass(counted, start, 50.0, FlatTerrain(), DURATION, perturbations)
    every = simulate_point_mass(
        lambda t, s, f: python.update(t, s, f), start, 50.0, FlatTerrain(), DURATION, perturbations
    )
    assert not run.fell
    assert run.footholds.shape[0] > 10
    assert_same_logs(run, every)
    # Take-offs, touch-downs and impact re-plans; under the force window every flight tick.
    assert counted.calls < 0.25 * len(run.time)
    flights = np.diff(run.arrays()["in_stance"][:, 0]) < 0
    assert counted.calls >= 2 * np.count_nonzero(flights)


def test_a_controller_without_compiled_ticks_is_called_every_tick() -> None:
    calls = []
    controller = walker()

    def update(t: float, com: ComState, applied: FloatArray) -> CentroidalCommand:
        calls.append(t)
        return controller.update(t, com, applied)

    start = ComState(np.array([0.0, 0.0, 0.8]), np.zeros(3))
    log = simulate_point_mass(update, start, 60.0, FlatTerrain(), 0.5)
    assert len(calls) == len(log.time) == 501


def test_progress_is_reported_through_compiled_ticks() -> None:
    controller = walker()
    start = ComState(controller.planner.reference(controller.sequence(), 0.0).dcm, np.zeros(3))
    done: list[float] = []
    simulate_point_mass(controller, start, 60.0, CraterTerrain(), DURATION, progress=done.append)
    # Once per thousand ticks, at the thousandth: the compiled stretches report too.
    ticks = round(DURATION / 1e-3)
    assert done == [k * 1000 / ticks for k in range(1, ticks // 1000)]
