"""footfall: humanoid walking and running after Englsberger (TUM 2016).

The package implements the control system of J. Englsberger, "Combining reduced dynamics
models and whole-body control for agile humanoid locomotion" (TUM 2016): the toolbox of
chapter 3 (:mod:`footfall.math`), 3D DCM walking, BID running and the weighted-QP
whole-body controller that embeds both.
"""

from __future__ import annotations

from footfall.errors import FootfallError

__version__ = "0.1.0.dev0"

__all__ = ["FootfallError", "__version__"]
