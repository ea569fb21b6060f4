"""Walk, then run: DCM walking hands over to BID running on the whole body.

:class:`WalkToRunAdapter` drives the embedding with a
:class:`~footfall.whole_body.WalkingAdapter` until footstep ``handover`` of its plan has
touched down, then with a :class:`~footfall.whole_body.RunningAdapter` whose first stance
begins on that foot, where it is measured to stand, from the CoM state of that tick
(:meth:`~footfall.running.RunningController.begin_stance`). The walker's lateral sway
carries the CoM towards that foot as a runner's would, so the first stance need not push
it sideways away from a standing start. The swings are numbered on: the runner's stance k
is step ``handover + k`` of the whole, so no swing of the walk is taken for the run's.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

import numpy.typing as npt

from footfall._typing import FloatArray
from footfall.centroidal import ComState
from footfall.errors import InvalidInputError
from footfall.footsteps import Side
from footfall.whole_body.command import BodyCommand, FootMeasurement
from footfall.whole_body.running import RunningAdapter
from footfall.whole_body.walking import WalkingAdapter

RunnerFactory = Callable[[float, ComState, Side, FootMeasurement, int], RunningAdapter]
"""Builds the runner at the hand-over: (t [s], CoM state, stance foot, its measurement,
first step number) → a RunningAdapter whose stance 0 has begun on that foot."""


class WalkToRunAdapter:
    """DCM walking, then BID running, as one :class:`~footfall.whole_body.ReducedController`.

    Parameters
    ----------
    walking
        The walk (reachable as ``walking``); its plan must go on past ``handover``.
    handover
        Index of the footstep on whose touch-down the run begins.
    runner
        Builds the runner then (see :data:`RunnerFactory`).

    Raises
    ------
    InvalidInputError
        A hand-over at a standing foot (0, 1) or at or past the plan's last footstep.
    """

    def __init__(self, walking: WalkingAdapter, handover: int, runner: RunnerFactory) -> None:
        if not 2 <= handover < len(walking.footsteps) - 1:
            raise InvalidInputError(
                f"the hand-over footstep must lie in 2..{len(walking.footsteps) - 2} (a step "
                f"of the walk that it goes on past), got {handover}"
            )
        self.walking = walking
        self.handover = handover
        self._runner = runner
        self.running: RunningAdapter | None = None
        self.handover_time: float | None = None
        self.initial_heading = walking.initial_heading

    def update(
        self,
        t: float,
        com: ComState,
        applied_force: npt.ArrayLike | None,
        feet: Mapping[Side, FootMeasurement] | None = None,
    ) -> BodyCommand:
        """Return the walker's command until the hand-over, the runner's after it."""
        footstep = self.walking.footsteps[self.handover]
        if self.running is None and t >= footstep.touchdown_time:
            if feet is None:
                raise InvalidInputError("the run begins on a measured foot: pass the feet")
            self.running = self._runner(t, com, footstep.side, feet[footstep.side], self.handover)
            self.handover_time = t
        if self.running is None:
            return self.walking.update(t, com, applied_force, feet)
        return self.running.update(t, com, applied_force, feet)

    def swing_target_frozen(self, side: Side, position: FloatArray) -> None:
        """Tell the active controller where its swing lands."""
        active = self.walking if self.running is None else self.running
        active.swing_target_frozen(side, position)
