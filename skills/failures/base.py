"""The failure value every skill returns when its execution fails: a kind (an enum of that skill's
failure kinds) with typed fields. The step it failed at and the message a person reads are made
from them; nothing reads a message back."""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import fields, is_dataclass
from enum import Enum
from typing import Any


class FailureKind(Enum):
    """A skill's failure kinds derive from this: ``value`` is the kind in JSON, ``step`` the
    primitive step of the skill that failed (the ``failed_step`` of traces and run.json)."""

    @property
    def step(self) -> str:
        raise NotImplementedError(f"{type(self).__name__} names no steps")


class Failure(ABC):
    """Subclasses are frozen dataclasses with a ``kind`` field and the fields their messages
    are made from."""

    kind: FailureKind

    @property
    def step(self) -> str:
        """The primitive step that failed (several kinds may fail at one step)."""
        return self.kind.step

    @property
    @abstractmethod
    def message(self) -> str:
        """What failed and why, for a person (the ``reason`` of traces and run.json)."""

    def to_json(self) -> dict[str, Any]:
        """The kind and the typed fields (enums by value, nested values as objects)."""
        assert is_dataclass(self), f"{type(self).__name__} is not a dataclass"
        return {f.name: to_json_value(getattr(self, f.name)) for f in fields(self)}


def to_json_value(v: Any) -> Any:
    """``v`` as JSON data: enums by value, dataclasses and tuples field by field."""
    if isinstance(v, Enum):
        return v.value
    if isinstance(v, float):
        return round(v, 4)
    if isinstance(v, tuple | list):
        return [to_json_value(x) for x in v]
    if is_dataclass(v) and not isinstance(v, type):
        return {f.name: to_json_value(getattr(v, f.name)) for f in fields(v)}
    return v
