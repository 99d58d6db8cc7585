"""Schemas of the files the package reads or reads back, and the one strict reader of each.

A format declares its schema once (:class:`Record`, :class:`Seq`, :class:`Number`, ...), next
to its reader; :func:`read_json` and :func:`parse_json` check a document against it: every
key known (no more, no fewer than declared), every value of its declared type, every number
finite and in range. What a schema cannot say (a redundant field that must agree with another,
a record that must match where it is stored) the reader cross-checks after. Errors are
:class:`~qiskit_astar.exceptions.FileFormatError` naming the file (and line) and the field.

The schemas also generate their own wrong documents (:meth:`Spec.mutations`): the fuzz tests
of every reader come from the declaration, so a field added later is fuzzed without anyone
writing a test for it.
"""

from __future__ import annotations

import abc
import json
import math
import numbers
import re
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ._io import read_text
from .exceptions import FileFormatError

__all__ = [
    "POINT",
    "AnyJSON",
    "Flag",
    "MapOf",
    "Number",
    "Record",
    "Seq",
    "Spec",
    "Tagged",
    "Text",
    "mutated",
    "parse_json",
    "read_json",
]


class Spec(abc.ABC):
    """What one value of a document must be."""

    optional: bool = False
    """Whether null is a value."""

    def check(self, value: Any, where: str) -> Any:
        """``value`` if it is of this spec (null where optional), else FileFormatError."""
        if value is None:
            if self.optional:
                return None
            raise FileFormatError(f"{where} is null, expected {self.describe()}.")
        return self._check(value, where)

    @abc.abstractmethod
    def _check(self, value: Any, where: str) -> Any:
        """``value`` as this spec takes it (not null), else FileFormatError naming ``where``."""

    @abc.abstractmethod
    def describe(self) -> str:
        """What a valid value is, in words."""

    def wrong_values(self) -> list[Any]:
        """Values this spec refuses (a wrong type, each side of a range, NaN, null)."""
        return [] if self.optional else [None]

    def mutations(self, value: Any, path: tuple[Any, ...] = ()) -> Iterator[tuple[tuple[Any, ...], Any]]:
        """``(path, wrong value)`` pairs: each place of ``value`` (a valid document of this
        spec) with a value that this spec refuses there.
        """
        for wrong in self.wrong_values():
            yield path, wrong


def _child(where: str, key: Any) -> str:
    """The place of ``key`` inside ``where`` (``file: planners.zero`` or ``...planners.zero.length``)."""
    if where.endswith(":"):
        return f"{where} {key}" if not isinstance(key, int) else f"{where} [{key}]"
    return f"{where}[{key}]" if isinstance(key, int) else f"{where}.{key}"


def _refuse(where: str, expected: str, value: Any) -> FileFormatError:
    shown = repr(value)
    shown = shown if len(shown) <= 60 else shown[:57] + "..."
    return FileFormatError(f"{where} must be {expected}, got {type(value).__name__} {shown}.")


@dataclass(frozen=True)
class Number(Spec):
    """A finite number in ``[low, high]`` (an integer where ``integer``)."""

    low: float | None = None
    high: float | None = None
    integer: bool = False
    optional: bool = False

    def describe(self) -> str:
        what = "an integer" if self.integer else "a finite number"
        if self.low is not None and self.high is not None:
            return f"{what} in [{self.low:g}, {self.high:g}]"
        if self.low is not None:
            return f"{what} >= {self.low:g}"
        if self.high is not None:
            return f"{what} <= {self.high:g}"
        return what

    def _check(self, value: Any, where: str) -> Any:
        kinds = numbers.Integral if self.integer else numbers.Real
        if isinstance(value, bool) or not isinstance(value, kinds):
            raise _refuse(where, self.describe(), value)
        x = float(value)
        if (
            not math.isfinite(x)
            or (self.low is not None and x < self.low)
            or (self.high is not None and x > self.high)
        ):
            raise _refuse(where, self.describe(), value)
        return value

    def wrong_values(self) -> list[Any]:
        out = [*super().wrong_values(), "1", True, [1], math.nan, math.inf]
        if self.integer:
            out.append(1.5)
        if self.low is not None:
            out.append(self.low - 1 if self.integer else math.nextafter(self.low, -math.inf))
        if self.high is not None:
            out.append(self.high + 1 if self.integer else math.nextafter(self.high, math.inf))
        return out


@dataclass(frozen=True)
class Text(Spec):
    """A string: one of ``choices``, matching ``pattern``, or any non-empty one."""

    choices: tuple[str, ...] = ()
    pattern: str | None = None
    optional: bool = False
    empty: bool = False

    def describe(self) -> str:
        if self.choices:
            return "one of " + ", ".join(repr(c) for c in self.choices)
        return "a string" + (f" matching {self.pattern}" if self.pattern else "")

    def _check(self, value: Any, where: str) -> Any:
        if not isinstance(value, str) or (not value and not self.empty):
            raise _refuse(where, self.describe(), value)
        if self.choices and value not in self.choices:
            raise _refuse(where, self.describe(), value)
        if self.pattern is not None and re.fullmatch(self.pattern, value) is None:
            raise _refuse(where, self.describe(), value)
        return value

    def wrong_values(self) -> list[Any]:
        out = [*super().wrong_values(), 3, ["x"]]
        if not self.empty:
            out.append("")
        if self.choices or self.pattern:
            out.append("\x00not-this")
        return out


@dataclass(frozen=True)
class Flag(Spec):
    """True or False."""

    optional: bool = False

    def describe(self) -> str:
        return "true or false"

    def _check(self, value: Any, where: str) -> Any:
        if not isinstance(value, bool):
            raise _refuse(where, self.describe(), value)
        return value

    def wrong_values(self) -> list[Any]:
        return [*super().wrong_values(), 1, "true"]


@dataclass(frozen=True)
class Seq(Spec):
    """A list of ``item``s: exactly ``length`` of them, or between ``min_len`` and ``max_len``."""

    item: Spec
    length: int | None = None
    min_len: int = 0
    max_len: int | None = None
    optional: bool = False

    def describe(self) -> str:
        count = f"{self.length}" if self.length is not None else f"at least {self.min_len}"
        scalar = isinstance(self.item, Number | Text | Flag)
        return f"a list of {count} items" + (f", each {self.item.describe()}" if scalar else "")

    def _check(self, value: Any, where: str) -> Any:
        if not isinstance(value, list):
            raise _refuse(where, self.describe(), value)
        n = len(value)
        if (self.length is not None and n != self.length) or n < self.min_len:
            raise FileFormatError(f"{where} has {n} items; it must be {self.describe()}.")
        if self.max_len is not None and n > self.max_len:
            raise FileFormatError(f"{where} has {n} items, more than {self.max_len}.")
        return [self.item.check(v, _child(where, i)) for i, v in enumerate(value)]

    def wrong_values(self) -> list[Any]:
        out = [*super().wrong_values(), {"a": 1}, "ab"]
        if self.length is not None or self.min_len > 0:
            out.append([])
        return out

    def mutations(self, value: Any, path: tuple[Any, ...] = ()) -> Iterator[tuple[tuple[Any, ...], Any]]:
        yield from super().mutations(value, path)
        if isinstance(value, list) and value:
            yield from self.item.mutations(value[0], (*path, 0))
            if self.length is not None:
                yield path, [*value, value[0]]


@dataclass(frozen=True)
class Record(Spec):
    """An object with exactly these keys (those in ``optional_keys`` may be left out); with
    ``extra``, other keys are allowed and left unread (only where a standard says so: GeoJSON's
    foreign members).
    """

    fields: Mapping[str, Spec]
    optional_keys: frozenset[str] = field(default_factory=frozenset)
    extra: bool = False
    optional: bool = False

    def describe(self) -> str:
        return "an object with keys " + ", ".join(self.fields)

    def _check(self, value: Any, where: str) -> Any:
        if not isinstance(value, dict):
            raise _refuse(where, self.describe(), value)
        missing = sorted(set(self.fields) - set(value) - set(self.optional_keys))
        if missing:
            raise FileFormatError(f"{where} lacks {', '.join(repr(m) for m in missing)}.")
        unknown = sorted(str(k) for k in set(value) - set(self.fields))
        if unknown and not self.extra:
            raise FileFormatError(f"{where} has unknown keys {', '.join(repr(k) for k in unknown)}.")
        out = dict(value)
        for key, spec in self.fields.items():
            if key in value:
                out[key] = spec.check(value[key], _child(where, key))
        return out

    def wrong_values(self) -> list[Any]:
        return [*super().wrong_values(), [], "x"]

    def mutations(self, value: Any, path: tuple[Any, ...] = ()) -> Iterator[tuple[tuple[Any, ...], Any]]:
        yield from super().mutations(value, path)
        if not isinstance(value, dict):
            return
        for key, spec in self.fields.items():
            if key in value:
                yield from spec.mutations(value[key], (*path, key))
                if key not in self.optional_keys:
                    yield (*path, key), _DROP
        if not self.extra:
            yield (*path, "unknown_key"), 1


@dataclass(frozen=True)
class MapOf(Spec):
    """An object whose keys are strings and whose values are each ``value``."""

    value: Spec
    min_len: int = 0
    optional: bool = False

    def describe(self) -> str:
        return f"an object of {self.value.describe()}"

    def _check(self, value: Any, where: str) -> Any:
        if not isinstance(value, dict) or len(value) < self.min_len:
            raise _refuse(where, self.describe(), value)
        return {k: self.value.check(v, _child(where, k)) for k, v in value.items()}

    def wrong_values(self) -> list[Any]:
        return [*super().wrong_values(), [], "x"]

    def mutations(self, value: Any, path: tuple[Any, ...] = ()) -> Iterator[tuple[tuple[Any, ...], Any]]:
        yield from super().mutations(value, path)
        if isinstance(value, dict) and value:
            key = next(iter(value))
            yield from self.value.mutations(value[key], (*path, key))


@dataclass(frozen=True)
class Tagged(Spec):
    """An object that is one of several records, told apart by the string at ``tag``
    (a GeoJSON geometry by its ``type``).
    """

    tag: str
    records: Mapping[str, Record]
    optional: bool = False

    def describe(self) -> str:
        return f"an object whose {self.tag!r} is one of " + ", ".join(repr(t) for t in self.records)

    def _check(self, value: Any, where: str) -> Any:
        if not isinstance(value, dict):
            raise _refuse(where, self.describe(), value)
        kind = value.get(self.tag)
        if not isinstance(kind, str) or kind not in self.records:
            raise _refuse(_child(where, self.tag), "one of " + ", ".join(repr(t) for t in self.records), kind)
        return self.records[kind].check(value, where)

    def wrong_values(self) -> list[Any]:
        return [*super().wrong_values(), [], {self.tag: "NoSuchKind"}]

    def mutations(self, value: Any, path: tuple[Any, ...] = ()) -> Iterator[tuple[tuple[Any, ...], Any]]:
        yield from super().mutations(value, path)
        if isinstance(value, dict) and value.get(self.tag) in self.records:
            yield from self.records[value[self.tag]].mutations(value, path)


@dataclass(frozen=True)
class AnyJSON(Spec):
    """An object whose content the reader compares as a whole with what it expects (a record
    of what produced a file): only its being an object is checked here.
    """

    optional: bool = False

    def describe(self) -> str:
        return "an object"

    def _check(self, value: Any, where: str) -> Any:
        if not isinstance(value, dict):
            raise _refuse(where, self.describe(), value)
        return value

    def wrong_values(self) -> list[Any]:
        return [*super().wrong_values(), [], 3]

    def mutations(self, value: Any, path: tuple[Any, ...] = ()) -> Iterator[tuple[tuple[Any, ...], Any]]:
        yield from super().mutations(value, path)
        yield (*path, "unexpected"), 1  # the comparison with what is expected must notice


POINT = Seq(Number(low=-1e300, high=1e300), length=2)
"""An ``[x, y]`` pair of finite numbers."""


class _Drop:
    """A mutation that removes the key."""

    def __repr__(self) -> str:
        return "<drop>"


_DROP = _Drop()


def mutated(document: Any, path: tuple[Any, ...], value: Any) -> Any:
    """A deep copy of ``document`` with the value at ``path`` replaced (or removed)."""
    doc = json.loads(json.dumps(document))
    if not path:
        return value
    parent = doc
    for key in path[:-1]:
        parent = parent[key]
    if value is _DROP:
        del parent[path[-1]]
    else:
        parent[path[-1]] = value
    return doc


def _no_constant(name: str) -> Any:
    raise ValueError(f"{name} is not a JSON number")


def parse_json(text: str, spec: Spec, where: str) -> Any:
    """``text`` as strict JSON (no NaN or Infinity) checked against ``spec``; errors name
    ``where`` (a file, ``file:line``) and the field.
    """
    try:
        value = json.loads(text, parse_constant=_no_constant)
    except json.JSONDecodeError as exc:
        raise FileFormatError(
            f"{where} is not JSON: {exc.msg} (line {exc.lineno}, column {exc.colno})."
        ) from None
    except ValueError as exc:
        raise FileFormatError(f"{where} is not strict JSON: {exc}.") from None
    except RecursionError:
        raise FileFormatError(f"{where} nests JSON too deeply.") from None
    return spec.check(value, f"{where}:")


def read_json(path: str | Path, spec: Spec) -> Any:
    """The JSON file ``path`` checked against ``spec`` (:func:`parse_json`)."""
    return parse_json(read_text(path), spec, str(path))
