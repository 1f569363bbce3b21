"""The console server's settings."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

MAX_UPLOAD_BYTES = 256 * 1024


@dataclass(frozen=True)
class Settings:
    runs_root: Path = Path("runs")  # run folders: the console's and `skillplan run`'s
    token: str | None = None  # when set, every API call needs "Authorization: Bearer TOKEN"
    scenario: str | None = None  # a bundled name or a TOML path offered first
    max_upload_bytes: int = MAX_UPLOAD_BYTES
    fleet_backend: str = "symbolic"  # the orders' fleet: "symbolic" or "sim"
    pace: float | None = 1.0  # the fleet's simulated s per wall s at most (None: flat out)
