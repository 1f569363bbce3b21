"""The run folder: world store, trace, plan and result of one run, all readable after a crash."""

from __future__ import annotations

import json
import time
from pathlib import Path
from typing import Any

from domain.errors import BadInputError

RUN_FORMAT = "skillplan-run"
RUN_VERSION = 1


def new_run_dir(base: Path | None, scenario: str) -> Path:
    """A fresh folder for a run: ``base`` itself when given (must be empty or absent), else
    runs/<scenario>-<timestamp>."""
    if base is None:
        stem = Path(scenario).stem
        base = Path("runs") / f"{stem}-{time.strftime('%Y%m%d-%H%M%S')}"
        n = 1
        while base.exists():
            n += 1
            base = base.with_name(f"{base.name.split('~')[0]}~{n}")
    if base.exists() and (not base.is_dir() or any(base.iterdir())):
        raise BadInputError(f"run folder {base} exists and is not empty; choose another --run-dir")
    base.mkdir(parents=True, exist_ok=True)
    return base


def write_json(path: Path, data: dict[str, Any]) -> None:
    tmp = path.with_suffix(path.suffix + ".tmp")
    tmp.write_text(json.dumps(data, indent=2, default=str) + "\n", encoding="utf-8")
    tmp.replace(path)


def run_meta(**fields: Any) -> dict[str, Any]:
    return {"format": RUN_FORMAT, "version": RUN_VERSION, **fields}
