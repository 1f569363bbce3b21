"""The journal of a run: one entry per executed skill, committed with the world it produced."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from domain.errors import StoreError


@dataclass(frozen=True)
class JournalEntry:
    """What one skill did, as the caller hands it to :meth:`WorldStore.commit`.

    args, detail: JSON-able mappings (tuples come back as lists). started, ended: Unix time [s].
    wall_s: measured wall duration [s]; ``None`` means ``ended - started``.
    """

    skill: str
    args: Mapping[str, Any]
    outcome: str
    started: float
    ended: float
    detail: Mapping[str, Any] = field(default_factory=dict)
    wall_s: float | None = None

    def __post_init__(self) -> None:
        for name in ("skill", "outcome"):
            value = getattr(self, name)
            if not isinstance(value, str) or not value:
                raise StoreError(
                    f"journal entry {name}: expected a non-empty string, found {value!r}"
                )
        times = (self.started, self.ended, self.duration)
        if not all(isinstance(t, int | float) and math.isfinite(t) for t in times):
            raise StoreError(f"journal entry times must be finite numbers, found {times}")
        if self.duration < 0:
            raise StoreError(f"journal entry wall duration must be >= 0 s, found {self.duration}")

    @property
    def duration(self) -> float:
        """Wall duration [s]."""
        return self.ended - self.started if self.wall_s is None else self.wall_s


@dataclass(frozen=True)
class JournalRow:
    """One committed step as read back: ``step`` counts from 1; times as in JournalEntry."""

    step: int
    skill: str
    args: dict[str, Any]
    outcome: str
    detail: dict[str, Any]
    started: float
    ended: float
    wall_s: float
