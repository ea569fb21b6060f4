"""Experiments: scenario files of registered kinds, loaded, run and reported alike.

:mod:`~footfall.scenarios.experiment` is the protocol (load, summary, run, figures; one
result type), :mod:`~footfall.scenarios.registry` maps each ``kind`` to its class, one file
per kind: point-mass walking (``walking``), running (``running``) and walk-run-walk
(``transition``); whole-body walking (``whole_body_walk``), standing balance (``stand``)
and hand reaching (``stand_reach``) on a robot in MuJoCo
(:mod:`~footfall.scenarios.robot_experiment`). Envelopes bisect perturbations on any of
them (:mod:`~footfall.scenarios.push_envelope`, :mod:`~footfall.scenarios.max_down_force`,
:mod:`~footfall.scenarios.bisection`). The orientation-tracking demo of the chapter-3
toolbox (:mod:`~footfall.scenarios.orientation`) is a command of its own: a free rigid body,
no scenario file.
"""

from __future__ import annotations

from footfall.scenarios.orientation import (
    OrientationScenario,
    OrientationTrackingResult,
    run_orientation_tracking,
)

__all__ = ["OrientationScenario", "OrientationTrackingResult", "run_orientation_tracking"]
