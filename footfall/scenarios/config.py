"""Strict reading of TOML tables: every key known, typed, and named in errors."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import fields, replace
from typing import TYPE_CHECKING, Any, TypeVar

from footfall.errors import ScenarioError

if TYPE_CHECKING:
    from _typeshed import DataclassInstance

T = TypeVar("T")
D = TypeVar("D", bound="DataclassInstance")
_REQUIRED: Any = object()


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
        """Raise for keys that were never read."""
        unknown = sorted(set(self._data) - self._used)
        if unknown:
            raise ScenarioError(f"unknown key '{self._key(unknown[0])}'")
