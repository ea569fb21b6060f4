from dataclasses import replace

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from footfall.centroidal import ComState
from footfall.errors import (
    InfeasibleGaitError,
    InvalidGainError,
    InvalidInputError,
    NonFiniteValueError,
)
from footfall.footsteps import FlatTerrain, Footstep, Side
from footfall.math import time_vector
from footfall.running import (
    FootholdList,
    GaitDesign,
    Joystick,
    RunningController,
    RunningParameters,
    apex_height,
    design_gait,
    first_foothold,
    horizontal_parameters,
    keep_side,
    terminal_velocity_map,
    touchdown_state,
    vertical_preview,
)
from footfall.sim import ForceWindow
from footfall.sim.point_mass import simulate_point_mass

MASS = 50.0  # [kg]
G = 9.81
PARAMETERS = RunningParameters(
    MASS, stance_time=0.25, touchdown_height=0.95, apex_height=1.03, preview=3
)
DESIRED = tuple(
    Footstep(
        np.array([0.45 * k, 0.1 * (-1) ** k, 0.03 * (k % 3)]),
        Side.LEFT if k % 2 == 0 else Side.RIGHT,
        0.0,
    )
    for k in range(12)
)


def test_deadbeat_after_one_stance() -> None:
    controller = RunningController(FootholdList(DESIRED), PARAMETERS)
    x0, v0 = np.array([-0.2, 0.05, 1.05]), np.array([1.6, -0.3, 0.2])  # perturbed flight
    controller.update(0.0, ComState(x0, v0))
    z_td = float(controller.update(1e-9, ComState(x0, v0)).diagnostics["touchdown_height"][0])
    td1, t_td = touchdown_state(x0, v0, z_td)
    t1 = t_td + 1e-9
    state1 = (td1.position + 1e-9 * td1.velocity, td1.velocity)
    command = controller.update(t1, ComState(*state1))
    assert command.support == (0,)
    foot1 = command.footholds[0]

    def rhs(t: float, s: np.ndarray) -> np.ndarray:
        force = controller.update(t, ComState(s[:3], s[3:])).external_force
        return np.concatenate((s[3:], force / MASS + [0, 0, -G]))

    T = PARAMETERS.stance_time
    stance = solve_ivp(
        rhs, (t1, t1 + T - 1e-9), np.concatenate(state1), rtol=1e-12, atol=1e-12, dense_output=True
    )
    x_to, v_to = stance.y[:3, -1], stance.y[3:, -1]
    floors = [foot1[2], DESIRED[1].position[2], DESIRED[2].position[2]]
    # The force rays of the stance meet the floor, on average over the stance, at the foot:
    # (6.21) from the integrated trajectory and the commanded forces, by Gauss-Legendre
    # quadrature (exact for the polynomial ray; the end points, where f_z = 0, are avoided).
    nodes, weights = np.polynomial.legendre.leggauss(12)
    mean = np.zeros(2)
    for node, weight in zip(nodes, weights, strict=True):
        t = t1 + 0.5 * (node + 1.0) * (T - 1e-9)
        s = stance.sol(t)
        force = controller.update(t, ComState(s[:3], s[3:])).external_force
        mean += 0.5 * weight * (s[:2] - force[:2] / force[2] * (s[2] - foot1[2]))
    np.testing.assert_allclose(mean, foot1[:2], atol=1e-6)
    # The apex of the next flight is the desired one above the next floor (6.15).
    assert apex_height(x_to[2], v_to[2]) == pytest.approx(
        floors[1] + PARAMETERS.apex_height, abs=1e-6
    )
    # The next touch-down state is the one previewed at the first touch-down (6.39).
    stances = vertical_preview(
        state1[0][2],
        state1[1][2],
        floors,
        [T] * 3,
        PARAMETERS.touchdown_height,
        PARAMETERS.apex_height,
    )
    td2, _ = touchdown_state(x_to, v_to, floors[1] + PARAMETERS.touchdown_height)
    vertical_td2 = stances[0].vertical.takeoff()[1] - G * stances[0].flight_time
    assert td2.velocity[2] == pytest.approx(vertical_td2, abs=1e-6)
    for axis in range(2):
        feet = [foot1[axis], DESIRED[1].position[axis], DESIRED[2].position[axis]]
        p = horizontal_parameters(stances, [state1[0][axis], state1[1][axis]], feet)
        previewed = stances[0].maps.next_touchdown @ p[0]
        np.testing.assert_allclose(previewed, [td2.position[axis], td2.velocity[axis]], atol=1e-6)
        for i in range(1, 3):  # previewed footholds except the first are the desired ones
            assert stances[i].maps.mean_intersection @ p[i] == pytest.approx(feet[i], abs=1e-9)
        # Deadbeat: replanned at the second touch-down over the rest of the same preview,
        # the control variable, the second foothold, is exactly the desired one.
        rest = (stances[1], stances[2])
        foot2 = first_foothold(rest, [td2.position[axis], td2.velocity[axis]], [feet[2]])
        assert foot2 == pytest.approx(feet[1], abs=1e-6)


def run(  # type: ignore[no-untyped-def]
    reference,
    parameters: RunningParameters,
    duration: float,
    project: bool = True,
    perturbations=(),
    every_tick: bool = False,
):
    controller = RunningController(reference, parameters, preview_every_tick=every_tick)
    start = ComState(np.array([0.0, 0.0, parameters.apex_height]), np.zeros(3))
    log = simulate_point_mass(
        lambda t, s, _: controller.update(t, s),
        start,
        MASS,
        FlatTerrain(),
        duration,
        perturbations,
        project=project,
    )
    return log, controller


def test_running_from_rest_to_a_steady_speed_with_projected_forces() -> None:
    joystick = Joystick([0.0, 1.5], [0.0, 2.0], lateral_offset=0.1)
    log, controller = run(joystick, PARAMETERS, 5.0)
    assert not log.fell
    series = log.arrays()
    # Footholds lie on the joystick's path at their touch-down times, so once the gait is
    # periodic the CoM covers a stride per stride time at the joystick's speed: 2 m/s to
    # the ticks' resolution (1 ms in ~0.5 s).
    stance = series["in_stance"][:, 0] > 0.5
    touchdowns = np.nonzero(stance[1:] & ~stance[:-1])[0] + 1
    strides = np.diff(series["com"][touchdowns, 0]) / np.diff(series["time"][touchdowns])
    np.testing.assert_allclose(strides[-3:], 2.0, atol=0.01)  # [m/s]
    # Projected forces (6.46) lie along the leg, to rounding, and push the CoM off the foot.
    standing = ~np.isnan(series["stance_foot"][:, 0])
    leg = series["com"][standing] - series["stance_foot"][standing]
    force = series["applied_force"][standing]
    across = np.linalg.norm(np.cross(force, leg), axis=1)
    assert np.all(across <= 1e-12 * np.linalg.norm(force, axis=1) * np.linalg.norm(leg, axis=1))
    assert np.all(np.einsum("ij,ij->i", force, leg) >= 0.0)
    assert controller.stance_index >= 8


def test_preview_only_where_used_gives_the_same_run() -> None:
    # A flight under a force leaves the planned ballistic flight, so every tick replans;
    # the runner that solves the preview only at touch-down and take-off must land on the
    # same footholds and move the same way (to rounding: cached flight plans are solved
    # from an earlier point of the same flight).
    joystick = Joystick([0.0, 1.0], [0.5, 1.5], lateral_offset=0.1)
    forces = (ForceWindow(0.6, 1.2, np.array([-40.0, 30.0, -60.0])),)
    runs = [
        run(joystick, PARAMETERS, 1.6, perturbations=forces, every_tick=e) for e in (True, False)
    ]
    (eager, _), (lazy, _) = runs
    assert len(eager.footholds) == len(lazy.footholds) >= 4
    np.testing.assert_allclose(lazy.footholds, eager.footholds, atol=1e-9)
    np.testing.assert_allclose(np.array(lazy.com), np.array(eager.com), atol=1e-9)


def test_a_preview_period_keeps_the_motion_and_solves_fewer_previews(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # An unperturbed point mass: its flights stay on the parabola their first preview was
    # solved for, and the stance force is frozen at touch-down, so previews every 20 ms
    # (and at each phase's first update) give the same motion as previews every tick.
    solves = {"count": 0}
    plan = RunningController._plan

    def counted(self, *args, **kwargs):  # type: ignore[no-untyped-def]
        solves["count"] += 1
        return plan(self, *args, **kwargs)

    monkeypatch.setattr(RunningController, "_plan", counted)
    joystick = Joystick([0.0, 1.0], [0.5, 1.5], lateral_offset=0.1)
    runs, counts = [], []
    for period in (0.0, 0.02):
        solves["count"] = 0
        parameters = replace(PARAMETERS, preview_period=period)
        runs.append(run(joystick, parameters, 2.6, every_tick=True)[0])
        counts.append(solves["count"])
    every, periodic = runs
    assert len(periodic.footholds) == len(every.footholds) >= 4
    np.testing.assert_allclose(periodic.footholds, every.footholds, atol=1e-9)
    np.testing.assert_allclose(periodic.com, every.com, atol=1e-9)
    assert counts[1] < counts[0] / 5
    with pytest.raises(InvalidGainError, match="preview_period"):
        replace(PARAMETERS, preview_period=-0.01)


def test_terminal_velocity_rows_equal_the_chained_stance_maps() -> None:
    # (6.40)-(6.41) by a backward recursion of rows, against the forward chain of (6.38)
    # and (6.39) evaluated at the last take-off.
    rng = np.random.default_rng(7)
    stances = vertical_preview(0.95, -1.1, [0.0, 0.05, -0.02, 0.03], [0.25] * 4, 0.95, 1.03)
    rows = terminal_velocity_map(stances)
    for _ in range(5):
        tau, feet = rng.normal(size=2), rng.normal(size=4)
        p = horizontal_parameters(stances, tau, feet)
        velocity = time_vector(stances[-1].vertical.stance_time, 5, 1) @ p[-1]
        assert rows.touchdown @ tau + rows.foot @ feet == pytest.approx(velocity, abs=1e-9)
        for index in range(4):  # each foothold, solved for, stops the last stance
            solved = feet.copy()
            solved[index] = rows.foothold(tau, feet, index)
            stop = horizontal_parameters(stances, tau, solved)[-1]
            assert time_vector(0.25, 5, 1) @ stop == pytest.approx(0.0, abs=1e-9)


def test_footholds_track_a_foothold_list_better_with_longer_previews() -> None:
    # Each replanning moves the terminal constraint one stance on (receding horizon), so
    # the control-variable foothold differs from the desired one by an amount that
    # shrinks with the preview length N.
    errors = {}
    for n in (3, 4):
        parameters = RunningParameters(MASS, 0.25, 0.95, 1.03, preview=n)
        log, _ = run(FootholdList(DESIRED[:10]), parameters, 3.0, project=False)
        assert not log.fell
        placed = log.footholds
        planned = np.array([f.position for f in DESIRED[: len(placed)]])
        errors[n] = float(np.abs(placed[2:, :2] - planned[2:, :2]).max())
    assert errors[4] < errors[3] / 3
    assert errors[4] < 0.01  # [m]


def test_gait_design_6_47_to_6_52() -> None:
    design = GaitDesign()
    for speed in (0.5, 2.0, 5.0):
        gait = design_gait(speed, design)
        f = gait.flight_time / (gait.flight_time + gait.stance_time)
        assert f == pytest.approx(design.flight_fraction)
        stride = speed * (gait.stance_time + gait.flight_time)
        assert stride <= design.max_stride + 1e-9  # (6.48)–(6.49)
        assert (
            np.hypot(gait.touchdown_height, speed * gait.stance_time / 2)
            <= design.max_touchdown_leg + 1e-9
        )
        assert gait.flight_time == pytest.approx(
            np.sqrt(8 * (gait.apex_height - gait.touchdown_height) / G)
        )


def test_keep_side_projects_onto_the_safe_half_plane() -> None:
    other = np.array([1.0, 0.0, 0.0])
    crossing = np.array([1.3, -0.05, 0.0])  # a left foot placed right of the right foot
    moved = keep_side(crossing, other, 0.0, Side.LEFT, 0.08)
    np.testing.assert_allclose(moved, [1.3, 0.08, 0.0])  # smallest move: straight across
    fine = np.array([1.3, 0.2, 0.0])
    np.testing.assert_array_equal(keep_side(fine, other, 0.0, Side.LEFT, 0.08), fine)
    turned = keep_side(np.array([1.0, 1.0, 0.0]), other, np.pi / 2, Side.RIGHT, 0.1)
    assert turned[0] == pytest.approx(1.1)  # heading +y: the right side is +x


def test_bad_running_parameters_raise_named_errors() -> None:
    with pytest.raises(InvalidInputError, match="apex_height"):
        RunningParameters(MASS, touchdown_height=1.0, apex_height=0.9)
    with pytest.raises(InvalidInputError, match="N >= 2"):
        RunningParameters(MASS, preview=1)
    with pytest.raises(InvalidInputError, match="positive"):
        RunningParameters(MASS, stance_time=0.0)
    controller = RunningController(FootholdList(DESIRED), PARAMETERS)
    with pytest.raises(InvalidInputError):
        controller.update(0.0, ComState(np.array([0, np.inf, 1.0]), np.zeros(3)))


def test_active_leg_length_control_6_53_shortens_touchdown_legs() -> None:
    joystick = Joystick([0.0, 1.0], [1.0, 3.0], lateral_offset=0.1)

    def longest_leg(limit: float | None) -> float:
        parameters = RunningParameters(MASS, 0.25, 0.95, 1.03, preview=4, max_touchdown_leg=limit)
        log, _ = run(joystick, parameters, 3.0)
        assert not log.fell
        series = log.arrays()
        stance = series["in_stance"][:, 0] > 0.5
        starts = np.nonzero(stance[1:] & ~stance[:-1])[0] + 1
        legs = np.linalg.norm(series["com"][starts] - series["stance_foot"][starts], axis=1)
        return float(legs[3:].max())  # after the start-up steps

    free, limited = longest_leg(None), longest_leg(1.0)
    assert free > 1.0  # at 3 m/s the nominal touch-down leg exceeds 1 m
    assert limited < free
    assert limited <= 1.0 + 0.02  # [m]; the preview's leg, realised within 2 cm


def test_one_plan_asks_the_reference_once_per_foothold() -> None:
    # Leg length control (6.53) solves the preview up to four times per tick; the solves
    # share the reference's answers instead of asking it again.
    asked: list[tuple[int, float]] = []

    class Counting(Joystick):
        def foothold(self, index: int, touchdown_time: float):  # type: ignore[no-untyped-def]
            asked.append((index, touchdown_time))
            return super().foothold(index, touchdown_time)

    joystick = Counting([0.0, 1.0], [1.0, 3.0], lateral_offset=0.1)
    parameters = RunningParameters(MASS, 0.25, 0.95, 1.03, preview=4, max_touchdown_leg=1.0)
    controller = RunningController(joystick, parameters)
    plans, repeated = 0, 0
    solve_plan = controller._plan

    def plan(*args, **kwargs):  # type: ignore[no-untyped-def]
        nonlocal plans, repeated
        asked.clear()
        result = solve_plan(*args, **kwargs)
        plans += 1
        repeated += len(asked) - len(set(asked))
        return result

    controller._plan = plan  # type: ignore[method-assign]
    start = ComState(np.array([0.0, 0.0, parameters.apex_height]), np.zeros(3))
    log = simulate_point_mass(
        lambda t, s, _: controller.update(t, s), start, MASS, FlatTerrain(), 1.5
    )
    assert not log.fell
    assert plans > 100
    assert asked  # the overriding foothold is the one asked, not the compiled joystick's
    assert repeated == 0


def test_the_joystick_reads_its_profiles_as_np_interp_does() -> None:
    joystick = Joystick([0.0, 3.0, 8.0], [0.5, 3.0, 0.0], [0.0, 0.4, -0.2], horizon=20.0)
    path = joystick._path
    grid = path.grid
    rng = np.random.default_rng(3)
    times = np.concatenate(
        (
            rng.uniform(-1.0, 21.0, 2000),  # before, inside and after the grid
            grid[::397],  # on its samples
            np.nextafter(grid[1::401], -np.inf),  # just before them
            [grid[0], grid[-1]],
        )
    )
    for t in times.tolist():
        expected = [float(np.interp(t, grid, p)) for p in (path.x, path.y, path.heading)]
        assert list(joystick.pose(t)) == expected  # the same floats
        assert joystick.speed(t) == float(np.interp(t, grid, path.speeds))


def test_the_compiled_preview_stops_the_last_stance_on_the_desired_footholds() -> None:
    # In flight the first foothold is the control variable (6.42): with the later ones at
    # the reference's footholds, the chained quintics of the preview (6.38)-(6.39) end the
    # last stance at rest (6.41), which the public maps check independently of the solve.
    parameters = replace(PARAMETERS, cross_over_margin=None)
    controller = RunningController(FootholdList(DESIRED), parameters)
    x, v = np.array([0.1, 0.05, 1.02]), np.array([1.4, -0.2, -0.3])
    plan, height = controller._plan(0.0, x, v, 1, float(DESIRED[1].position[2]))
    np.testing.assert_array_equal(plan.feet[1:], [DESIRED[k].position for k in (2, 3)])
    td, dt = touchdown_state(x, v, height)
    assert plan.touchdown_time == pytest.approx(dt, abs=1e-12)
    offsets = [parameters.touchdown_height] * 2  # no leg length control: the desired ones
    stances = vertical_preview(
        td.position[2],
        td.velocity[2],
        plan.feet[:, 2],
        [parameters.stance_time] * 3,
        offsets,
        max(
            parameters.apex_height, td.position[2] - plan.feet[0, 2] + parameters.min_apex_clearance
        ),
    )
    for axis in range(2):
        p = horizontal_parameters(
            stances, [td.position[axis], td.velocity[axis]], plan.feet[:, axis]
        )
        np.testing.assert_allclose(plan.parameters[axis], p, rtol=1e-12, atol=1e-12)
        last = time_vector(stances[-1].vertical.stance_time, 5, 1) @ p[-1]
        assert last == pytest.approx(0.0, abs=1e-9)


def test_a_references_error_and_a_non_finite_foothold_reach_the_caller_by_name() -> None:
    # The compiled preview asks the reference through a callback: what the reference
    # raises, and a foothold it returns with a NaN, come back as footfall's named errors.
    class Ending(FootholdList):
        def foothold(self, index: int, touchdown_time: float):  # type: ignore[no-untyped-def]
            if index > 1:
                raise InvalidInputError(f"no foothold {index}")
            return super().foothold(index, touchdown_time)

    class Sunk(FootholdList):
        def foothold(self, index: int, touchdown_time: float):  # type: ignore[no-untyped-def]
            foothold = super().foothold(index, touchdown_time)
            if index > 0:
                foothold.position[2] = np.nan
            return foothold

    flight = ComState(np.array([0.0, 0.0, 1.0]), np.array([1.0, 0.0, 0.0]))
    with pytest.raises(InvalidInputError, match="no foothold 2"):
        RunningController(Ending(DESIRED), PARAMETERS).update(0.0, flight)
    with pytest.raises(NonFiniteValueError, match="foothold"):
        RunningController(Sunk(DESIRED), PARAMETERS).update(0.0, flight)


def test_joystick_footholds_lie_beside_its_path_and_compiled_plan_as_asked_ones() -> None:
    joystick = Joystick([0.0, 1.0, 3.0], [1.0, 2.5, 2.5], [0.0, 0.5, 0.5], lateral_offset=0.12)
    for index, t in [(0, 0.0), (1, 0.7), (2, 1.9), (7, 2.6)]:
        x, y, heading = joystick.pose(t)
        foothold = joystick.foothold(index, t)
        sign = 1.0 if index % 2 == 0 else -1.0  # stance 0 on the left
        left = np.array([-np.sin(heading), np.cos(heading)])  # of travel
        np.testing.assert_allclose(foothold.position[:2], [x, y] + 0.12 * sign * left, atol=1e-15)
        assert foothold.position[2] == 0.0
        assert foothold.heading == heading
    # The preview asks the compiled footholds on flat ground and plans as with the Python ones.
    parameters = replace(PARAMETERS, max_touchdown_leg=1.0)
    controller = RunningController(joystick, parameters)
    compiled = joystick.preview_footholds()
    assert not callable(compiled)
    position, velocity = np.array([0.3, 0.02, 1.0]), np.array([1.8, 0.1, 0.2])
    placed = np.array([0.0, 0.1, 0.0])
    plans = [
        controller._preview.plan(
            0.4, position, velocity, 1, 0.0, None, 0.4, placed, 0.0, footholds, controller.gait
        )
        for footholds in (compiled, joystick.foothold)
    ]
    for a, b in zip(*plans, strict=True):
        np.testing.assert_array_equal(a, b)


def test_a_joystick_subclass_path_and_its_own_ground_are_followed() -> None:
    # A subclass that moves the path (pose) or a ground of varying height is asked through
    # Python, not the compiled footholds of the class's own path: its footholds lie beside
    # its path, at its height, and the plan follows them. The plan of a path shifted by Δ
    # from a state shifted by Δ is the plan of the unshifted one, shifted.
    shift = np.array([0.0, 0.5, 0.0])

    class Shifted(Joystick):
        def pose(self, t: float) -> tuple[float, float, float]:
            x, y, heading = super().pose(t)
            return x, y + float(shift[1]), heading

    class Ramp(FlatTerrain):
        def height_at(self, x: float, y: float) -> float:
            return 0.1 * x

    knots = ([0.0, 1.0, 3.0], [1.0, 2.5, 2.5], [0.0, 0.5, 0.5])
    plain, shifted = Joystick(*knots, lateral_offset=0.12), Shifted(*knots, lateral_offset=0.12)
    sloped = Joystick(*knots, lateral_offset=0.12, terrain=Ramp())
    assert callable(shifted.preview_footholds())
    assert callable(sloped.preview_footholds())
    for index, t in [(0, 0.0), (1, 0.7), (2, 1.9), (7, 2.6)]:
        foothold = plain.foothold(index, t)
        moved = shifted.foothold(index, t).position
        np.testing.assert_array_equal(moved, foothold.position + shift)
        assert sloped.foothold(index, t).position[2] == 0.1 * foothold.position[0]
    parameters = replace(PARAMETERS, max_touchdown_leg=1.0)
    position, velocity = np.array([0.3, 0.02, 1.0]), np.array([1.8, 0.1, 0.2])
    placed = np.array([0.0, 0.1, 0.0])
    plans = []
    for joystick, offset in ((plain, 0.0 * shift), (shifted, shift)):
        controller = RunningController(joystick, parameters)
        controller.placed, controller._placed_heading = [placed + offset], 0.0
        plans.append(controller._plan(0.4, position + offset, velocity, 1, 0.0)[0])
    np.testing.assert_allclose(plans[1].feet, plans[0].feet + shift, atol=1e-12)


def test_a_reference_with_only_a_foothold_method_is_asked_as_a_foothold_reference() -> None:
    # Not derived from FootholdReference: asked at every previewed touch-down, as the base
    # class asks; footholds that do not depend on time then plan as their list does.
    class Listed:
        def __init__(self) -> None:
            self.listed = FootholdList(DESIRED)

        def foothold(self, index: int, touchdown_time: float):  # type: ignore[no-untyped-def]
            return self.listed.foothold(index, touchdown_time)

    flight = ComState(np.array([0.0, 0.0, 1.0]), np.array([1.0, 0.0, 0.0]))
    duck = RunningController(Listed(), PARAMETERS).update(0.0, flight)  # type: ignore[arg-type]
    listed = RunningController(FootholdList(DESIRED), PARAMETERS).update(0.0, flight)
    np.testing.assert_array_equal(duck.footholds, listed.footholds)
    np.testing.assert_array_equal(duck.external_force, listed.external_force)


def test_previewed_footholds_keep_their_side_of_the_targeted_first() -> None:
    # (6.42) moves the first foothold with the state; the second, kept from crossing the
    # desired first, must then keep its side of the targeted one too (Fig. 6.7), and the
    # first its side of the foot placed before it.
    parameters = RunningParameters(60.0)
    margin = parameters.cross_over_margin
    assert margin is not None
    joystick = Joystick([0.0, 1.0, 3.0], [0.0, 2.0, 2.0], [0.0, 0.0, 0.4])
    controller = RunningController(joystick, parameters)
    rng = np.random.default_rng(0)

    def lateral(foot: np.ndarray, other: np.ndarray, heading: float, index: int) -> float:
        left = np.array([-np.sin(heading), np.cos(heading)])  # of travel
        return float((foot[:2] - other[:2]) @ left) * (1.0 if index % 2 == 0 else -1.0)

    for _ in range(300):
        first = int(rng.integers(1, 8))
        t = 0.4 * first + rng.uniform(0.0, 0.1)
        before = joystick.foothold(first - 1, t - 0.4)
        controller.placed = [before.position + np.r_[rng.normal(0.0, 0.05, 2), 0.0]]
        controller._placed_heading = before.heading
        x = np.r_[joystick.pose(t)[:2] + rng.normal(0.0, 0.1, 2), 1.0 + rng.uniform(0.0, 0.05)]
        v = np.r_[rng.normal(1.0, 0.6), rng.normal(0.0, 0.6), rng.uniform(-0.5, 0.8)]
        try:
            plan = controller._plan(t, x, v, first, 0.0)[0]
        except InfeasibleGaitError:  # a flight that does not come down to the touch-down
            continue
        heading = joystick.foothold(first, plan.touchdown_time).heading
        feet = plan.feet
        assert lateral(feet[0], controller.placed[0], before.heading, first) >= margin - 1e-9
        assert lateral(feet[1], feet[0], heading, first + 1) >= margin - 1e-9
