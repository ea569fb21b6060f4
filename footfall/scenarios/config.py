"""Strict reading of TOML tables: every key known, typed, and named in errors."""

from __future__ import annotations

import copy
import difflib
from collections.abc import Mapping
from dataclasses import fields, replace
from typing import TYPE_CHECKING, Any, TypeVar

from footfall.errors import ScenarioError

if TYPE_CHECKING:
    from _typeshed import DataclassInstance

T = TypeVar("T")
D = TypeVar("D", bound="DataclassInstance")
_REQUIRED: Any = object()

MISSPELLING_CUTOFF = 0.8
"""Least similarity (difflib's ratio) of an unread key to a missing one to call it its typo."""


def with_overrides(data: Mapping[str, Any], overrides: Mapping[str, Any]) -> dict[str, Any]:
    """Return a copy of the parsed TOML ``data`` with dotted keys set to new values.

    ``{"plan.steps": 4}`` sets ``steps`` in table ``plan``; a number in a path indexes an
    array of tables (``"perturbation.0.time"``). Tables missing on the way are created,
    so a misspelled key reaches the scenario's reader, which refuses it by name.

    Raises
    ------
    ScenarioError
        A path through a value that is not a table (or an array of tables), or an index
        outside an array.
    """
    root: dict[str, Any] = copy.deepcopy(dict(data))
    for dotted, value in overrides.items():
        *path, last = dotted.split(".")
        node: Any = root
        for depth, part in enumerate(path):
            where = ".".join(path[: depth + 1])
            if isinstance(node, list):
                node = _item(node, part, where)
            elif isinstance(node, dict):
                node = node.setdefault(part, {})
            else:
                raise ScenarioError(f"override '{dotted}': '{where}' is not a table")
        if isinstance(node, list):
            index = _index(node, last, dotted)
            node[index] = value
        elif isinstance(node, dict):
            node[last] = value
        else:
            raise ScenarioError(f"override '{dotted}': '{'.'.join(path)}' is not a table")
    return root


def merged_tables(base: Mapping[str, Any], extra: Mapping[str, Any]) -> dict[str, Any]:
    """Return ``base`` with ``extra``'s keys replacing its own, sub-tables key by key.

    Values other than tables (numbers, strings, arrays, arrays of tables) are replaced
    whole.
    """
    merged = dict(base)
    for key, value in extra.items():
        below = merged.get(key)
        if isinstance(value, Mapping) and isinstance(below, Mapping):
            merged[key] = merged_tables(below, value)
        else:
            merged[key] = value
    return merged


def _index(items: list[Any], part: str, where: str) -> int:
    if not part.isdigit() or int(part) >= len(items):
        raise ScenarioError(f"'{where}': index {part!r} outside an array of {len(items)}")
    return int(part)


def _item(items: list[Any], part: str, where: str) -> Any:
    return items[_index(items, part, where)]


class Table:
    """One TOML table with its dotted path, consumed key by key.

    Call :meth:`finish` after reading to refuse keys nobody asked for.
    """

    def __init__(self, data: Mapping[str, Any], path: str) -> None:
        if not isinstance(data, Mapping):
            raise ScenarioError(f"'{path}' must be a table, got {type(data).__name__}")
        self._data = dict(data)
        self._path = path
        self._used: set[str] = set()

    def _key(self, key: str) -> str:
        return f"{self._path}.{key}" if self._path else key

    def has(self, key: str) -> bool:
        """Return whether ``key`` is present."""
        return key in self._data

    def get(self, key: str, kind: type[T], default: T = _REQUIRED) -> T:
        """Return the value of ``key`` checked to be of ``kind`` (ints pass as floats)."""
        self._used.add(key)
        if key not in self._data:
            if default is _REQUIRED:
                # A misspelling of this key is an unknown key, not a missing one; the
                # cutoff is high so that another key read later (step_width for
                # step_length: 0.67) is not taken for one.
                unread = sorted(set(self._data) - self._used)
                near = difflib.get_close_matches(key, unread, n=1, cutoff=MISSPELLING_CUTOFF)
                if near:
                    raise ScenarioError(
                        f"unknown key '{self._key(near[0])}' (did you mean '{key}'?)"
                    )
                raise ScenarioError(f"missing key '{self._key(key)}'")
            return default
        value = self._data[key]
        if kind is float and isinstance(value, int) and not isinstance(value, bool):
            value = float(value)
        if not isinstance(value, kind) or (kind is not bool and isinstance(value, bool)):
            raise ScenarioError(f"'{self._key(key)}' must be {kind.__name__}, got {value!r}")
        return value

    def vector(
        self, key: str, size: int, default: tuple[float, ...] | None = None
    ) -> tuple[float, ...]:
        """Return a list of ``size`` numbers as a tuple of floats."""
        if default is not None and key not in self._data:
            self._used.add(key)
            return default
        values = self.get(key, list)
        if len(values) != size or not all(
            isinstance(v, (int, float)) and not isinstance(v, bool) for v in values
        ):
            raise ScenarioError(
                f"'{self._key(key)}' must be a list of {size} numbers, got {values!r}"
            )
        return tuple(float(v) for v in values)

    def numbers(self, key: str) -> tuple[float, ...]:
        """Return a list of numbers of any length as a tuple of floats."""
        values = self.get(key, list)
        if not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values):
            raise ScenarioError(f"'{self._key(key)}' must be a list of numbers, got {values!r}")
        return tuple(float(v) for v in values)

    def choice(self, key: str, options: tuple[str, ...], default: str | None = None) -> str:
        """Return a string that must be one of ``options``."""
        value = self.get(key, str) if default is None else self.get(key, str, default)
        if value not in options:
            raise ScenarioError(f"'{self._key(key)}' must be one of {options}, got {value!r}")
        return value

    def table(self, key: str) -> Table:
        """Return the sub-table ``key``."""
        return Table(self.get(key, dict), self._key(key))

    def numbers_into(self, defaults: D) -> D:
        """Return the dataclass ``defaults`` with its numbers replaced by this table's keys.

        The numbers are the fields whose default is a float or None (an optional number);
        each key present is read as a float, the other fields keep their defaults.
        """
        names = [
            f.name
            for f in fields(defaults)
            if isinstance(getattr(defaults, f.name), float) or getattr(defaults, f.name) is None
        ]
        given: dict[str, Any] = {name: self.get(name, float) for name in names if self.has(name)}
        return replace(defaults, **given)

    def finish(self) -> None:
        """Raise for keys that were never read, naming the nearest known key if any.

        The known keys are those asked for so far: call it after every read of the table.
        """
        unknown = sorted(set(self._data) - self._used)
        if unknown:
            near = difflib.get_close_matches(unknown[0], sorted(self._used), n=1)
            hint = f" (did you mean '{near[0]}'?)" if near else ""
            raise ScenarioError(f"unknown key '{self._key(unknown[0])}'{hint}")
