"""Multi-step 3D DCM reference planning (thesis Sec. 5.3.1).

Within transition phase i the eCMP reference moves by the quintic blend (5.34)–(5.36)
from r_ecmp,ini,i to r_ecmp,end,i; the VRP is Δz_vrp above it (5.38). The DCM reference
solving ξ̇ = (ξ − r_vrp)/b (5.39) with end value ξ_end,i is (5.40)–(5.41). Over a preview
of n_prev phases the DCM comes to rest at the last VRP waypoint (terminal constraint), and
the phase-initial DCMs are iterated backwards by (5.42)–(5.43); the current reference is
(5.44) with rate (5.45).

The plan may start at another VRP height than it walks at (``initial_dz_vrp``): a robot
that lowers its CoM to walk with longer steps starts from the height it stands at, and the
first phase's VRP waypoint lies that high above its eCMP; every other waypoint lies
Δz_vrp above its own, and b is Δz_vrp's (5.22).

The horizon recedes: when a phase ends, one more phase enters the preview and the terminal
constraint moves on. Its effect on the current reference is damped by the product of
e^(−T_j/b) over the previewed phases, which is why n_prev ≥ 3 is advised; with the whole
plan in view (``preview=None``) the reference is exactly continuous.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from footfall import _core
from footfall._typing import FloatArray
from footfall.errors import InvalidInputError
from footfall.footsteps import ContactSequence, TransitionPhase
from footfall.walking.dcm import time_constant


def phase_shape(t: float, T: float, b: float) -> tuple[float, float]:
    """Return ε_i(t) = e^((t − T)/b) and s_i(t) of (5.41) for time in phase t ∈ [0, T] [s].

    With γ = 1 − 6b/T + 12b²/T²,

        s_i(t) = [60b²γ (t + b − ε(T + b)) + 30bγ (t² − εT²) + 10γ (t³ − εT³)
                  + (−15/T + 30b/T²)(t⁴ − εT⁴) + 6/T² (t⁵ − εT⁵)] / T³,

    computed by the compiled core, which evaluates the reference with it every tick.
    """
    return _core.phase_shape(float(t), float(T), float(b))


@dataclass(frozen=True)
class DcmReference:
    """The DCM plan at one instant.

    Attributes
    ----------
    dcm
        ξ_ref,1(t₁) [m] (5.44).
    dcm_velocity
        ξ̇_ref,1(t₁) [m/s] (5.45).
    vrp
        r_vrp,ref,1(t₁) [m] (5.38).
    ecmp
        r_ecmp,ref,1(t₁) [m] (5.34).
    phase
        Index of the current phase in the sequence.
    time_in_phase
        t₁ ∈ [0, T₁] [s].
    phase_initial_dcms
        ξ_ref,ini,i of the previewed phases, current first [m], shape (n, 3) (5.42).
    phase_final_dcms
        ξ_ref,end,i of the previewed phases [m], shape (n, 3) (5.43).
    """

    dcm: FloatArray
    dcm_velocity: FloatArray
    vrp: FloatArray
    ecmp: FloatArray
    phase: int
    time_in_phase: float
    phase_initial_dcms: FloatArray
    phase_final_dcms: FloatArray


class DcmPlanner:
    """DCM references over a receding preview of transition phases.

    Parameters
    ----------
    dz_vrp
        Δz_vrp [m], the VRP height above the eCMP, about the CoM height over the ground.
    preview
        n_prev, the number of phases in view (current included), ≥ 1; ``None`` for all
        remaining phases.
    initial_dz_vrp
        The VRP height above the eCMP at the start of the first phase [m] (the CoM height
        the robot stands at); None: Δz_vrp.
    """

    def __init__(
        self, dz_vrp: float, preview: int | None = 4, initial_dz_vrp: float | None = None
    ) -> None:
        self.b = time_constant(dz_vrp)
        self.dz_vrp = float(dz_vrp)
        if preview is not None and preview < 1:
            raise InvalidInputError(f"preview must be at least one phase, got {preview}")
        self.preview = preview
        self._offset = np.array([0.0, 0.0, self.dz_vrp])
        start = self.dz_vrp if initial_dz_vrp is None else float(initial_dz_vrp)
        if not (math.isfinite(start) and start > 0.0):
            raise InvalidInputError(f"initial_dz_vrp must be positive, got {start} m")
        self._initial_offset = np.array([0.0, 0.0, start])
        self._cache: PhaseConstants | None = None  # of the last reference's phase

    def _vrp(self, ecmp: FloatArray) -> FloatArray:
        return ecmp + self._offset  # (5.28), (5.38)

    def _vrp_start(self, phase: TransitionPhase, index: int) -> FloatArray:
        """Return r_vrp,ini of ``phase``, the ``index``-th of its sequence [m]."""
        return phase.ecmp_start + (self._initial_offset if index == 0 else self._offset)

    def previewed_phases(
        self, sequence: ContactSequence, phase: int
    ) -> tuple[TransitionPhase, ...]:
        """Return the phases in view from ``phase`` on."""
        last = len(sequence.phases) if self.preview is None else phase + self.preview
        return sequence.phases[phase:last]

    def boundary_dcms(
        self, phases: tuple[TransitionPhase, ...], first: int = 0
    ) -> tuple[FloatArray, FloatArray]:
        """Return ξ_ref,ini,i and ξ_ref,end,i [m] of ``phases``, each shape (n, 3).

        Backward iteration (5.42)–(5.43) from the terminal constraint ξ_end = r_vrp,end of
        the last phase. ``first`` is the index of ``phases[0]`` in its sequence (0, the
        plan's first phase, starts at ``initial_dz_vrp``).
        """
        n = len(phases)
        initial, final = np.empty((n, 3)), np.empty((n, 3))
        end = self._vrp(phases[-1].ecmp_end)
        for i in range(n - 1, -1, -1):
            phase = phases[i]
            final[i] = end
            eps0, s0 = phase_shape(0.0, phase.duration, self.b)
            r_ini, r_end = self._vrp_start(phase, first + i), self._vrp(phase.ecmp_end)
            end = r_ini + eps0 * (end - r_ini) + s0 * (r_end - r_ini)  # (5.42), (5.43)
            initial[i] = end
        return initial, final

    def reference(self, sequence: ContactSequence, t: float) -> DcmReference:
        """Return the DCM reference at time ``t`` [s] (held at rest after the last phase)."""
        k = sequence.phase_index(t)
        cache = self.phase_constants(sequence, k)
        dcm, dcm_velocity, vrp, ecmp, t1 = _core.dcm_reference(cache.core, t, self.b, self.dz_vrp)
        return DcmReference(
            dcm=dcm,
            dcm_velocity=dcm_velocity,
            vrp=vrp,
            ecmp=ecmp,
            phase=k,
            time_in_phase=t1,
            phase_initial_dcms=cache.initial,
            phase_final_dcms=cache.final,
        )

    def phase_constants(self, sequence: ContactSequence, k: int) -> PhaseConstants:
        """Return what the reference needs of phase ``k`` of ``sequence`` at every instant.

        Kept for the last phase asked for, so that a tick recomputes it only when its phase
        or the plan changed.
        """
        cache = self._cache
        if cache is None or cache.sequence is not sequence or cache.phase != k:
            cache = self._cache = self._phase_constants(sequence, k)
        return cache

    def _phase_constants(self, sequence: ContactSequence, k: int) -> PhaseConstants:
        initial, final = self.boundary_dcms(self.previewed_phases(sequence, k), k)
        phase = sequence.phases[k]
        r_ini, r_end = self._vrp_start(phase, k), self._vrp(phase.ecmp_end)
        core = _core.DcmPhase(
            start_time=phase.start_time,
            duration=phase.duration,
            vrp_start=r_ini,
            to_final_dcm=final[0] - r_ini,
            vrp_change=r_end - r_ini,
            ecmp_start=phase.ecmp_start,
            ecmp_change=phase.ecmp_end - phase.ecmp_start,
            # From initial_dz_vrp to Δz_vrp over the first phase, blended as the eCMP (5.34).
            start_height_change=self._initial_offset - self._offset if k == 0 else _NO_CHANGE,
        )
        return PhaseConstants(sequence, k, initial, final, core)


@dataclass(frozen=True)
class PhaseConstants:
    """The terms of (5.34) and (5.44) that change only with the phase or the plan.

    Attributes
    ----------
    sequence, phase
        The plan and the index of the phase in it.
    initial, final
        ξ_ref,ini,i and ξ_ref,end,i of the previewed phases [m], shape (n, 3).
    core
        The phase's terms for the compiled reference (``footfall._core.DcmPhase``).
    """

    sequence: ContactSequence
    phase: int
    initial: FloatArray
    final: FloatArray
    core: _core.DcmPhase


_NO_CHANGE = np.zeros(3)
