"""Types of footfall._core (src/core): the compiled per-tick formulas of the controllers."""

from collections.abc import Callable, Sequence

import numpy as np
import numpy.typing as npt

from footfall._typing import FloatArray

daqp_version: str
UNIT_NORM_TOLERANCE: float
MIN_PROJECTION_NORM: float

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

# The controller's rigid-body model (src/core/rigid_body): Pinocchio's algorithms, compiled.

class JointSpec:
    def __init__(
        self,
        name: str,
        type: str,
        axis: FloatArray,
        parent: int,
        rotation: FloatArray,
        translation: FloatArray,
        mass: float,
        lever: FloatArray,
        inertia: FloatArray,
    ) -> None: ...

class FrameSpec:
    def __init__(
        self,
        name: str,
        parent_joint: int,
        parent_frame: int,
        rotation: FloatArray,
        translation: FloatArray,
        type: int,
    ) -> None: ...

class RigidBodyDynamics:
    def __init__(
        self, joints: Sequence[JointSpec], frames: Sequence[FrameSpec], armature: FloatArray
    ) -> None: ...
    @property
    def nq(self) -> int: ...
    @property
    def nv(self) -> int: ...
    @property
    def nframes(self) -> int: ...
    def update(self, q: npt.ArrayLike, v: npt.ArrayLike) -> None: ...
    def configuration(self) -> FloatArray: ...
    def velocity(self) -> FloatArray: ...
    def mass_matrix(self) -> FloatArray: ...
    def inverse_mass_matrix(self) -> FloatArray: ...
    def nonlinear_effects(self) -> FloatArray: ...
    def com(self) -> FloatArray: ...
    def com_velocity(self) -> FloatArray: ...
    def com_jacobian(self) -> FloatArray: ...
    def centroidal_matrix(self) -> FloatArray: ...
    def centroidal_drift(self) -> FloatArray: ...
    def frame_rotation(self, frame: int) -> FloatArray: ...
    def frame_translation(self, frame: int) -> FloatArray: ...
    def frame_jacobian(self, frame: int) -> FloatArray: ...
    def frame_drift(self, frame: int) -> FloatArray: ...
    def timed_update(self, q: FloatArray, v: FloatArray, frames: Sequence[int]) -> float: ...

# Quaternion tracking (src/core/quaternion): quaternions as [η, ε] arrays.

def quaternion_from_rotation(rotation: FloatArray) -> FloatArray: ...
def project_to_unit_sphere(
    zeta_nu: FloatArray, zeta_nu_dot: FloatArray, zeta_nu_ddot: FloatArray, min_norm: float
) -> tuple[FloatArray, FloatArray, FloatArray] | None: ...
def quaternion_blend(
    start: FloatArray, end: FloatArray, t: float, duration: float, min_norm: float
) -> tuple[FloatArray, FloatArray, FloatArray] | None: ...
def quaternion_product(a: FloatArray, b: FloatArray) -> FloatArray: ...
def quaternion_transposed_product(a: FloatArray, b: FloatArray) -> FloatArray: ...
def angular_acceleration(
    zeta: FloatArray, zeta_dot: FloatArray, zeta_ddot: FloatArray
) -> FloatArray: ...
def regulation_acceleration(
    zeta: FloatArray, zeta_dot: FloatArray, zeta_ref_c: FloatArray, stiffness: float, damping: float
) -> FloatArray: ...
def tracking_acceleration(
    zeta: FloatArray,
    zeta_dot: FloatArray,
    zeta_ref: FloatArray,
    zeta_ref_dot: FloatArray,
    zeta_ref_ddot: FloatArray,
    stiffness: float,
    damping: float,
) -> FloatArray: ...
def angular_acceleration_command(
    zeta: FloatArray,
    omega: FloatArray,
    zeta_ref: FloatArray,
    zeta_ref_dot: FloatArray,
    zeta_ref_ddot: FloatArray,
    stiffness: float,
    damping: float,
) -> FloatArray: ...
def frame_task_acceleration(
    rotation: FloatArray,
    position: FloatArray,
    velocity: FloatArray,
    first: int,
    count: int,
    reference: object,
    gains: FloatArray,
    task: str,
) -> FloatArray: ...
def acceleration_bounds(
    position: FloatArray, velocity: FloatArray, limits: FloatArray, gains: FloatArray
) -> tuple[FloatArray, FloatArray]: ...
def posture_acceleration(
    position: FloatArray, velocity: FloatArray, reference: FloatArray, k_p: float, k_d: float
) -> FloatArray: ...
def com_wrench_target(
    force: FloatArray, centroidal: FloatArray, velocity: FloatArray, gain: float
) -> FloatArray: ...

class SwingCurve:
    def __init__(
        self,
        horizontal: FloatArray,
        horizontal_offset: float,
        horizontal_scale: float,
        vertical: FloatArray,
        vertical_offset: float,
        vertical_scale: float,
        times: FloatArray,
        orientation_times: FloatArray,
        waypoints: FloatArray,
        touchdown_speed: float,
    ) -> None: ...
    def evaluate(self, t: float) -> tuple[FloatArray, FloatArray]: ...

class WholeBodyQp:
    def __init__(
        self,
        model: RigidBodyDynamics,
        frames: Sequence[int],
        bases: Sequence[FloatArray],
        weights: Sequence[float],
        torque_regularization: float,
        force_regularization: float,
        torque_limits: FloatArray,
        max_contact_force: float,
        joint_limits: FloatArray,
        attractor_gains: FloatArray,
    ) -> None: ...
    def begin(self, active: Sequence[int], com_force: FloatArray | None) -> None: ...
    def add_rows(self, D: FloatArray, d: FloatArray, weights: FloatArray) -> None: ...
    def add_frame_rows(
        self,
        frame: int,
        first: int,
        count: int,
        desired: FloatArray,
        weights: FloatArray,
        per_input_change: bool,
    ) -> None: ...
    def add_frame_task(
        self,
        frame: int,
        first: int,
        count: int,
        reference: object,
        gains: FloatArray,
        weights: FloatArray,
        task: str,
    ) -> None: ...
    def add_wrench_rows(self, desired: FloatArray, weights: FloatArray) -> None: ...
    def add_joint_rows(
        self, desired: FloatArray, weights: FloatArray, per_input_change: bool
    ) -> None: ...
    def add_wrench_task(self, force: npt.ArrayLike, gain: float, weights: FloatArray) -> None: ...
    def add_posture_task(
        self, reference: FloatArray, k_p: float, k_d: float, weights: FloatArray
    ) -> None: ...
    def problem(
        self, joint_limits: bool
    ) -> tuple[
        FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray
    ]: ...
    def solve_daqp(
        self, workspace: DaqpWorkspace, joint_limits: bool
    ) -> tuple[int, FloatArray, int, float]: ...
    @property
    def n_act(self) -> int: ...
    @property
    def n_u(self) -> int: ...
    @property
    def row_blocks(self) -> int: ...
    def rows(self, block: int) -> tuple[FloatArray, FloatArray, FloatArray]: ...
    def maps(self) -> tuple[FloatArray, FloatArray, tuple[FloatArray, ...]]: ...
    def dynamics(self) -> tuple[FloatArray, FloatArray]: ...
    def outcome(self, u: FloatArray) -> tuple[FloatArray, list[FloatArray], FloatArray]: ...

# The reduced models (src/core/walking, running, point_mass): DCM walking, BID running, the
# point-mass loop.

def quintic_blend_weights(t: float, duration: float) -> tuple[float, float, float]: ...
def quintic_blend_weight_rows(t: FloatArray, duration: float) -> FloatArray: ...
def phase_shape(t: float, T: float, b: float) -> tuple[float, float]: ...
def point_foot_leg_force(desired: FloatArray, com: FloatArray, foot: FloatArray) -> FloatArray: ...
def lean_shift(force_estimate: FloatArray, b: float, mass: float) -> FloatArray: ...

class DcmPhase:
    def __init__(
        self,
        start_time: float,
        duration: float,
        vrp_start: FloatArray,
        to_final_dcm: FloatArray,
        vrp_change: FloatArray,
        ecmp_start: FloatArray,
        ecmp_change: FloatArray,
        start_height_change: FloatArray,
    ) -> None: ...

def dcm_reference(
    phase: DcmPhase, t: float, b: float, dz_vrp: float
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, float]: ...

class DcmLaw:
    def __init__(self, mass: float, b: float, r1: float, r2: float, weight: FloatArray) -> None: ...

def dcm_track(
    law: DcmLaw,
    x: FloatArray,
    dcm: FloatArray,
    vrp_ref: FloatArray,
    dcm_ref: FloatArray,
    force_estimate: FloatArray,
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]: ...

class DisturbanceObserver:
    def __init__(
        self, mass: float, gain: float, initial_velocity: FloatArray, force_limit: float
    ) -> None: ...
    def estimate_from(self, velocity: FloatArray) -> FloatArray: ...
    def advance(self, known_force: FloatArray, dt: float) -> None: ...
    @property
    def estimate(self) -> FloatArray: ...

class CompiledTicks:
    def event_due(self, t: float, x: FloatArray, velocity: FloatArray) -> bool: ...
    @property
    def diagnostic_size(self) -> int: ...

class WalkerTick(CompiledTicks):
    def __init__(
        self,
        law: DcmLaw,
        dz_vrp: float,
        leaning: bool,
        observer: DisturbanceObserver,
        adjustment_period: float,
        keep_snapshots: bool,
    ) -> None: ...
    def set_phase(self, phase: DcmPhase, valid_from: float, valid_until: float) -> None: ...
    def set_next_placement(self, time: float) -> None: ...
    def set_adjusting(self, adjusting: bool) -> None: ...
    def restart_adjustments(self) -> None: ...
    def tick(
        self, t: float, x: FloatArray, velocity: FloatArray, applied: npt.ArrayLike
    ) -> tuple[FloatArray, FloatArray]: ...
    @property
    def last_time(self) -> float | None: ...
    @property
    def last_force(self) -> FloatArray: ...
    @property
    def adjustment_due(self) -> bool: ...
    @property
    def snapshot(self) -> tuple[float, FloatArray, FloatArray, FloatArray] | None: ...

def time_vector(t: float, order: int, derivative: int) -> FloatArray: ...
def time_matrix(t: FloatArray, derivatives: npt.NDArray[np.int32], order: int) -> FloatArray: ...
def polynomial_through(
    times: FloatArray, derivatives: npt.NDArray[np.int32], values: FloatArray
) -> tuple[FloatArray, float, float, float]: ...
def polynomial_values(
    coefficients: FloatArray, offset: float, scale: float, t: FloatArray, derivative: int
) -> FloatArray: ...
def polynomial_sample(
    coefficients: FloatArray, offset: float, scale: float, t: float
) -> FloatArray: ...
def ballistic_state(
    position: FloatArray, velocity: FloatArray, t: float, gravity: FloatArray
) -> tuple[FloatArray, FloatArray]: ...
def time_to_apex(vertical_velocity: float, g: float) -> float: ...
def apex_height(height: float, vertical_velocity: float, g: float) -> float: ...
def relative_touchdown_height(
    height: float,
    vertical_velocity: float,
    floor: float,
    desired: float,
    min_apex_clearance: float,
    g: float,
) -> float: ...
def time_to_touchdown(
    height: float, vertical_velocity: float, touchdown_height: float, g: float
) -> float: ...
def apex_null_space_parameter(
    touchdown_height: float, touchdown_velocity: float, stance_time: float, apex: float, g: float
) -> float: ...
def rest_null_space_parameter(touchdown_velocity: float, stance_time: float, g: float) -> float: ...
def vertical_plan_through(
    touchdown_height: float,
    touchdown_velocity: float,
    stance_time: float,
    apex: float | None,
    g: float,
) -> tuple[FloatArray, float]: ...

class StanceVertical:
    def __init__(
        self,
        touchdown_height: float,
        touchdown_velocity: float,
        stance_time: float,
        null_parameter: float,
        floor: float,
        g: float,
    ) -> None: ...

_Maps = tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]

def takeoff_rows(stance_time: float, flight_time: float) -> tuple[FloatArray, FloatArray]: ...
def mean_intersection_map(stance: StanceVertical) -> FloatArray: ...
def spread_matrix(stance: StanceVertical) -> FloatArray: ...
def stance_maps(stance: StanceVertical, flight_time: float) -> _Maps: ...
def vertical_preview(
    touchdown_height: float,
    touchdown_velocity: float,
    floors: FloatArray,
    stance_times: FloatArray,
    touchdown_offsets: FloatArray,
    apex_offset: float,
    g: float,
) -> list[tuple[FloatArray, float, float, float, float, _Maps]]: ...
def horizontal_parameters(
    maps: Sequence[object], touchdown: FloatArray, feet: FloatArray
) -> FloatArray: ...
def terminal_velocity_map(
    maps: Sequence[object], last_stance_time: float
) -> tuple[FloatArray, FloatArray]: ...
def terminal_foothold(
    on_touchdown: FloatArray,
    on_foot: FloatArray,
    touchdown: FloatArray,
    feet: FloatArray,
    index: int,
) -> float: ...
def keep_side(
    foothold: FloatArray, other: FloatArray, heading: float, lateral_sign: float, margin: float
) -> tuple[FloatArray, bool]: ...
def avoid_cross_over(
    footholds: FloatArray,
    headings: list[float],
    lateral_signs: list[float],
    margin: float,
    end: int,
) -> FloatArray: ...
def adjusted_touchdown_height(
    current: float, desired: float, leg_length: float, max_leg_length: float
) -> float: ...
def beside_path(
    x: float, y: float, heading: float, lateral_offset: float, lateral_sign: float, height: float
) -> tuple[FloatArray, float]: ...

class JoystickPath:
    def __init__(
        self,
        grid: FloatArray,
        resolution: float,
        x: FloatArray,
        y: FloatArray,
        heading: FloatArray,
        speed: FloatArray,
    ) -> None: ...
    def pose(self, t: float) -> tuple[float, float, float]: ...
    def speed(self, t: float) -> float: ...
    @property
    def grid(self) -> FloatArray: ...
    @property
    def x(self) -> FloatArray: ...
    @property
    def y(self) -> FloatArray: ...
    @property
    def heading(self) -> FloatArray: ...
    @property
    def speeds(self) -> FloatArray: ...

class JoystickFootholds:
    def __init__(
        self, path: JoystickPath, lateral_offset: float, first_sign: float, height: float
    ) -> None: ...

class BidPreview:
    def __init__(
        self,
        stances: int,
        min_apex_clearance: float,
        cross_over_margin: float | None,
        max_touchdown_leg: float | None,
        leg_length_iterations: int,
        footholds_follow_time: bool,
        g: float,
    ) -> None: ...
    def plan(
        self,
        t: float,
        position: FloatArray,
        velocity: FloatArray,
        first: int,
        floor: float,
        touchdown: FloatArray | None,
        gait_time: float,
        placed: FloatArray | None,
        placed_heading: float,
        footholds: Callable[[int, float], object] | JoystickFootholds,
        gait: Callable[[float], object],
    ) -> tuple[FloatArray, float, float, FloatArray, FloatArray, float, float]: ...

class RunnerTick(CompiledTicks):
    def __init__(self, mass: float, gravity: FloatArray, touchdown_from_height: bool) -> None: ...
    def begin_stance(
        self,
        start: float,
        stance_time: float,
        horizontal: FloatArray,
        vertical: FloatArray,
        vertical_start: float,
        replan_at: float | None,
    ) -> None: ...
    def set_vertical(self, vertical: FloatArray, vertical_start: float) -> None: ...
    def begin_guarded_flight(
        self, floor: float, desired: float, min_apex_clearance: float
    ) -> None: ...
    def hold_flight(
        self,
        touchdown_height: float,
        t0: float,
        x0: FloatArray,
        v0: FloatArray,
        tolerance: float,
    ) -> None: ...
    def show(self, index: float, target: FloatArray) -> None: ...
    def set_touchdown_height(self, height: float) -> None: ...
    def tick(
        self, t: float, x: FloatArray, velocity: FloatArray
    ) -> tuple[FloatArray, FloatArray]: ...
    @property
    def touchdown_height(self) -> float: ...
    @property
    def previous(self) -> tuple[float, FloatArray, FloatArray] | None: ...

class PointMassLoop:
    def __init__(
        self,
        mass: float,
        dt: float,
        steps: int,
        project: bool,
        position: FloatArray,
        velocity: FloatArray,
        gravity: FloatArray,
        forces: FloatArray,
        kicks: FloatArray,
        diagnostic_size: int,
    ) -> None: ...
    @property
    def tick(self) -> int: ...
    @property
    def time(self) -> float: ...
    @property
    def position(self) -> FloatArray: ...
    @property
    def velocity(self) -> FloatArray: ...
    @property
    def applied(self) -> FloatArray: ...
    def record(
        self, desired: FloatArray, foot: FloatArray | None, diagnostics: FloatArray | None
    ) -> None: ...
    def advance(self) -> None: ...
    def run(self, controller: CompiledTicks, until: int) -> None: ...
    @property
    def times(self) -> FloatArray: ...
    @property
    def com(self) -> FloatArray: ...
    @property
    def com_velocity(self) -> FloatArray: ...
    @property
    def stance_foot(self) -> FloatArray: ...
    @property
    def applied_force(self) -> FloatArray: ...
    @property
    def perturbation(self) -> FloatArray: ...
    @property
    def diagnostics(self) -> FloatArray: ...
