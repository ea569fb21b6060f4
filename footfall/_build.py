"""Whether the compiled core is as new as its sources (an editable install may lag them).

The Makefile's editable install rebuilds :mod:`footfall._core` when it is imported after
``src/core`` changed; a plain ``pip install -e .`` does not, and would run the old build.
In a source checkout (``src/core`` beside the package) a core older than any of its
sources is refused instead.
"""

from __future__ import annotations

from functools import cache
from pathlib import Path

from footfall import _core
from footfall.errors import StaleBuildError

SOURCES = Path(__file__).resolve().parent.parent / "src" / "core"
"""The core's C++ sources in a source checkout (absent from an installed wheel)."""


def stale_sources(sources: Path, module: Path) -> list[str]:
    """Return the names of the files in ``sources`` modified after ``module`` was built."""
    if not sources.is_dir():
        return []
    built = module.stat().st_mtime
    return sorted(path.name for path in sources.iterdir() if path.stat().st_mtime > built)


@cache
def require_current_core() -> None:
    """Refuse a compiled core older than its sources (checked once per process).

    Called where the package first needs the core: the toolbox, the reduced models'
    interface (:mod:`footfall.centroidal`) and the whole-body controller.

    Raises
    ------
    StaleBuildError
        A source in ``src/core`` is newer than the loaded ``footfall._core``.
    """
    newer = stale_sources(SOURCES, Path(_core.__file__))
    if newer:
        raise StaleBuildError(
            f"footfall._core ({_core.__file__}) is older than src/core/{', '.join(newer)}: "
            "build it again (make, or pip install -e .)"
        )
