"""The run trace: one JSON line per event (plan, step, replan, fault, end), flushed and fsynced
as it goes so that a crash loses nothing already written."""

from __future__ import annotations

import json
import os
import time
from pathlib import Path
from typing import Any


class Trace:
    def __init__(self, path: Path | None) -> None:
        self.path = path
        self._file = path.open("a", encoding="utf-8") if path is not None else None
        self.events: list[dict[str, Any]] = []

    def write(self, event: str, **fields: Any) -> None:
        record = {"event": event, "time": round(time.time(), 3), **fields}
        self.events.append(record)
        if self._file is not None:
            self._file.write(json.dumps(record, sort_keys=False, default=str) + "\n")
            self._file.flush()
            os.fsync(self._file.fileno())

    def close(self) -> None:
        if self._file is not None:
            self._file.close()
            self._file = None
