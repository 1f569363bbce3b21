"""Typed reading of parsed JSON, with errors that name the source, the JSON path of the bad value,
what was expected and what was found.

A :class:`Node` is one value and where it sits (``$.objects[2].location.at.xyz``). Every reader
method raises :class:`~domain.errors.StoreError`; nothing is coerced silently except ints to floats.
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any, Literal, TypeVar, overload

from domain.errors import StoreError

T = TypeVar("T", bound=str)


def shown(value: object, limit: int = 60) -> str:
    """A short JSON-ish rendering of a found value for error messages."""
    if value is None:
        return "null"
    try:
        text = json.dumps(value, ensure_ascii=False)
    except (TypeError, ValueError):
        text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _kind(value: object) -> str:
    names = {dict: "an object", list: "an array", str: "a string", bool: "a boolean"}
    for t, name in names.items():
        if isinstance(value, t):
            return f"{name} {shown(value)}"
    return shown(value)


def parse_json(text: str, source: str) -> Any:
    """Parse JSON text strictly: no NaN/Infinity, no duplicate keys."""

    def no_constant(name: str) -> None:
        raise ValueError(f"{name} is not allowed; numbers must be finite")

    def no_duplicates(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
        out: dict[str, Any] = {}
        for k, v in pairs:
            if k in out:
                raise ValueError(f"duplicate key {k!r}")
            out[k] = v
        return out

    try:
        return json.loads(text, parse_constant=no_constant, object_pairs_hook=no_duplicates)
    except json.JSONDecodeError as e:
        raise StoreError(
            f"{source}: not valid JSON at line {e.lineno}, column {e.colno}: {e.msg}"
        ) from e
    except ValueError as e:
        raise StoreError(f"{source}: not valid JSON: {e}") from e


@dataclass(frozen=True)
class Node:
    """A parsed JSON value, the file (or other source) it came from and its JSON path."""

    value: Any
    source: str
    path: str = "$"

    def fail(self, expected: str) -> StoreError:
        return StoreError(
            f"{self.source}: {self.path}: expected {expected}, found {_kind(self.value)}"
        )

    def error(self, message: str) -> StoreError:
        return StoreError(f"{self.source}: {self.path}: {message}")

    # structure -------------------------------------------------------------------------------
    def fields(self, required: tuple[str, ...], optional: tuple[str, ...] = ()) -> Node:
        """Check this is an object with all ``required`` keys and no keys outside both sets."""
        if not isinstance(self.value, dict):
            raise self.fail(f"an object with keys {', '.join(required)}")
        missing = [k for k in required if k not in self.value]
        if missing:
            raise self.error(f"missing key {missing[0]!r}; expected keys {', '.join(required)}")
        extra = sorted(set(self.value) - set(required) - set(optional))
        if extra:
            allowed = ", ".join((*required, *optional))
            raise self.error(f"unknown key {extra[0]!r}; allowed keys: {allowed}")
        return self

    def has(self, key: str) -> bool:
        return isinstance(self.value, dict) and self.value.get(key) is not None

    def __getitem__(self, key: str) -> Node:
        value = self.value.get(key) if isinstance(self.value, dict) else None
        return Node(value, self.source, f"{self.path}.{key}")

    def items(self) -> Iterator[Node]:
        """The elements of an array."""
        if not isinstance(self.value, list):
            raise self.fail("an array")
        for i, v in enumerate(self.value):
            yield Node(v, self.source, f"{self.path}[{i}]")

    # scalars ---------------------------------------------------------------------------------
    def text(self) -> str:
        if not isinstance(self.value, str) or not self.value.strip():
            raise self.fail("a non-empty string")
        return self.value

    def optional_text(self) -> str | None:
        return None if self.value is None else self.text()

    def boolean(self) -> bool:
        if not isinstance(self.value, bool):
            raise self.fail("true or false")
        return self.value

    def choice(self, options: tuple[T, ...]) -> T:
        for option in options:
            if self.value == option:
                return option
        raise self.fail(f"one of {', '.join(repr(o) for o in options)}")

    def integer(self) -> int:
        if isinstance(self.value, bool) or not isinstance(self.value, int):
            raise self.fail("an integer")
        return self.value

    def number(self, *, positive: bool = False, nonnegative: bool = False) -> float:
        v = self.value
        if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
            raise self.fail("a finite number")
        if positive and v <= 0:
            raise self.fail("a number > 0")
        if nonnegative and v < 0:
            raise self.fail("a number >= 0")
        return float(v)

    @overload
    def numbers(self, n: Literal[2], *, positive: bool = False) -> tuple[float, float]: ...
    @overload
    def numbers(self, n: Literal[3], *, positive: bool = False) -> tuple[float, float, float]: ...
    @overload
    def numbers(
        self, n: Literal[4], *, positive: bool = False
    ) -> tuple[float, float, float, float]: ...
    def numbers(self, n: int, *, positive: bool = False) -> tuple[float, ...]:
        if not isinstance(self.value, list) or len(self.value) != n:
            what = "positive numbers" if positive else "numbers"
            raise self.fail(f"an array of {n} {what}")
        return tuple(item.number(positive=positive) for item in self.items())
