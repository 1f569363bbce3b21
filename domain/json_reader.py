"""Strict parsing of JSON text (no NaN or Infinity, no duplicate keys), and found values shown
for error messages; the documents themselves are validated by pydantic models."""

from __future__ import annotations

import json
from typing import Any

from domain.errors import StoreError


def shown(value: object, limit: int = 60) -> str:
    """A short JSON-ish rendering of a found value for error messages."""
    if value is None:
        return "null"
    try:
        text = json.dumps(value, ensure_ascii=False)
    except (TypeError, ValueError):
        text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def described(value: object) -> str:
    """A found value with its JSON kind: ``an array [1, 2]``, ``a string \"x\"``."""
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
