"""footfall: humanoid walking and running after Englsberger (TUM 2016).

The package implements the control system of J. Englsberger, "Combining reduced dynamics
models and whole-body control for agile humanoid locomotion" (TUM 2016): the toolbox of
chapter 3 (:mod:`footfall.math`), 3D DCM walking, BID running and the weighted-QP
whole-body controller that embeds both.

One call runs a scenario (:func:`simulate`, from :mod:`footfall.api`)::

    import footfall

    result = footfall.simulate("walk", robot="g1", duration=2.0)
    result.metrics["steps_taken"]  # every key's unit and meaning: footfall.METRICS
    result.save("out/walk-g1")

The names below load their modules on first use, so ``import footfall`` loads neither
numpy nor MuJoCo (the command line sets the BLAS threads before numpy loads).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from footfall.errors import FootfallError

if TYPE_CHECKING:
    from footfall.api import Result, load, simulate
    from footfall.metrics import METRICS, Metric

__version__ = "0.1.0.dev0"

__all__ = ["METRICS", "FootfallError", "Metric", "Result", "__version__", "load", "simulate"]

_LAZY = {
    "simulate": "footfall.api",
    "load": "footfall.api",
    "Result": "footfall.api",
    "METRICS": "footfall.metrics",
    "Metric": "footfall.metrics",
}


def __getattr__(name: str) -> Any:
    """Import the API's names on first use (numpy and MuJoCo load only then)."""
    if name in _LAZY:
        import importlib

        value = getattr(importlib.import_module(_LAZY[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'footfall' has no attribute {name!r}")
