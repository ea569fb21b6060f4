"""Simulators: point-mass walking (and, later, running and MuJoCo whole-body)."""

from __future__ import annotations

from footfall.sim.perturbations import ForceRamp, ForceWindow, Perturbation, Push
from footfall.sim.point_mass import FallCriteria, SimulationLog, simulate_point_mass_walking

__all__ = [
    "FallCriteria",
    "ForceRamp",
    "ForceWindow",
    "Perturbation",
    "Push",
    "SimulationLog",
    "simulate_point_mass_walking",
]
