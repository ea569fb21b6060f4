"""Simulators: the point-mass walker and runner, and robots in MuJoCo under one closed loop."""

from __future__ import annotations

from footfall.sim.perturbations import ForceRamp, ForceWindow, Perturbation, Push
from footfall.sim.point_mass import (
    FallCriteria,
    SimulationLog,
    TickedController,
    simulate_point_mass,
)

__all__ = [
    "FallCriteria",
    "ForceRamp",
    "ForceWindow",
    "Perturbation",
    "Push",
    "SimulationLog",
    "TickedController",
    "simulate_point_mass",
]
