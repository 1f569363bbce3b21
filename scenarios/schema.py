"""Typed reading of scenario TOML tables, with messages naming file, key, expected and found."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Literal, overload

from domain.pose import Pose
from scenarios.errors import ScenarioError


@dataclass(frozen=True)
class Table:
    """One TOML table and where it came from, for error messages."""

    source: str
    where: str  # e.g. "objects[2]"
    data: dict[str, Any]

    def _fail(self, key: str, expected: str, found: object) -> ScenarioError:
        shown = "nothing" if found is None else f"{found!r}"
        return ScenarioError(
            f"{self.source}: {self.where}.{key}: expected {expected}, found {shown}"
        )

    def check_keys(self, allowed: set[str]) -> None:
        extra = sorted(set(self.data) - allowed)
        if extra:
            raise ScenarioError(
                f"{self.source}: {self.where}: unknown key {extra[0]!r}; "
                f"allowed keys: {', '.join(sorted(allowed))}"
            )

    def text(self, key: str, default: str | None = None) -> str:
        value = self.data.get(key, default)
        if not isinstance(value, str) or not value.strip():
            raise self._fail(key, "a non-empty string", value)
        return value.strip()

    def optional_text(self, key: str) -> str | None:
        return self.text(key) if key in self.data else None

    def number(self, key: str, *, positive: bool = False) -> float:
        value = self.data.get(key)
        if (
            isinstance(value, bool)
            or not isinstance(value, int | float)
            or not math.isfinite(value)
        ):
            raise self._fail(key, "a number", value)
        if positive and value <= 0:
            raise self._fail(key, "a number > 0", value)
        return float(value)

    @overload
    def numbers(
        self, key: str, n: Literal[2], *, positive: bool = False
    ) -> tuple[float, float]: ...
    @overload
    def numbers(
        self, key: str, n: Literal[3], *, positive: bool = False
    ) -> tuple[float, float, float]: ...
    def numbers(self, key: str, n: int, *, positive: bool = False) -> tuple[float, ...]:
        value = self.data.get(key)
        kind = "positive numbers" if positive else "numbers"
        if not isinstance(value, list) or len(value) != n:
            raise self._fail(key, f"a list of {n} {kind}", value)
        if not all(isinstance(v, int | float) and not isinstance(v, bool) for v in value):
            raise self._fail(key, f"a list of {n} {kind}", value)
        if positive and any(v <= 0 for v in value):
            raise self._fail(key, f"a list of {n} {kind}", value)
        return tuple(float(v) for v in value)

    def pose2d(self, key: str) -> Pose:
        """[x, y, yaw_deg] -> floor pose."""
        x, y, yaw = self.numbers(key, 3)
        return Pose.from_xyz_yaw(x, y, 0.0, math.radians(yaw))

    def sub(self, key: str) -> Table | None:
        value = self.data.get(key)
        if value is None:
            return None
        if not isinstance(value, dict):
            raise self._fail(key, "a table", value)
        return Table(self.source, f"{self.where}.{key}", value)


def tables(source: str, data: dict[str, Any], key: str, *, required: bool) -> list[Table]:
    value = data.get(key, [])
    if not isinstance(value, list) or not all(isinstance(v, dict) for v in value):
        raise ScenarioError(f"{source}: [[{key}]]: expected an array of tables, found {value!r}")
    if required and not value:
        raise ScenarioError(f"{source}: [[{key}]]: expected at least one entry, found none")
    return [Table(source, f"{key}[{i}]", v) for i, v in enumerate(value)]
