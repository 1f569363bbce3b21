"""JSON text for people: indented, with short arrays and small flat objects on one line.

Numbers use Python's shortest exact repr, so parsing the text gives back the same floats.
"""

from __future__ import annotations

import json
import math
from typing import Any

from domain.errors import StoreError


def _scalar(value: Any, path: str) -> str:
    if isinstance(value, float) and not math.isfinite(value):
        raise StoreError(f"cannot save the world: {path} is {value}; every number must be finite")
    return json.dumps(value, ensure_ascii=False)


def render(value: Any, path: str = "$", depth: int = 0, lead: int = 0) -> str:
    """Indented JSON: arrays of numbers and small flat objects stay on one line (``lead`` is the
    column the value starts at; lines stay within 100 columns where a line break can help)."""
    pad, inner = "  " * depth, "  " * (depth + 1)
    if isinstance(value, list):
        parts = [render(v, f"{path}[{i}]", depth + 1, len(inner)) for i, v in enumerate(value)]
        if all(not isinstance(v, dict | list) for v in value):
            return "[" + ", ".join(parts) + "]"
        return "[\n" + ",\n".join(inner + p for p in parts) + "\n" + pad + "]"
    if isinstance(value, dict):
        keys = [json.dumps(k, ensure_ascii=False) for k in value]
        parts = [
            f"{key}: {render(v, f'{path}.{k}', depth + 1, len(inner) + len(key) + 2)}"
            for key, (k, v) in zip(keys, value.items(), strict=True)
        ]
        flat = all(not isinstance(v, dict) for v in value.values())
        one_line = "{" + ", ".join(parts) + "}"
        if not parts or (flat and "\n" not in one_line and lead + len(one_line) < 100):
            return one_line
        return "{\n" + ",\n".join(inner + p for p in parts) + "\n" + pad + "}"
    return _scalar(value, path)
