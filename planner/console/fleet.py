"""The server's one long-lived fleet: the orders of `skillplan serve` (see planner.orders).

The fleet works on the server's first scenario (the one given to `serve`, else the default),
with its run folder ``RUNS/fleet-SCENARIO``. It is opened when the first order comes, or when
the server starts and the folder is there already: a server restarted after a crash (kill -9
included) continues the orders it had (``open_fleet(resume=True)``: the world from the store,
the truth from the last step's checkpoint).
"""

from __future__ import annotations

import json
import logging
import threading
from dataclasses import dataclass
from pathlib import Path

from planner.console.errors import ConsoleError
from planner.orders import Fleet, open_fleet

log = logging.getLogger(__name__)
FLEET_PREFIX = "fleet-"


@dataclass(frozen=True)
class FleetSpec:
    """Which fleet: the scenario (catalogue name and source), the backend, the clock's pace
    (simulated seconds per wall second at most; None: as fast as it computes)."""

    scenario: str
    source: str
    backend: str = "symbolic"
    pace: float | None = 1.0


def is_fleet_folder(folder: Path) -> bool:
    """Whether ``folder`` is a fleet's run folder (its run.json says so)."""
    try:
        meta = json.loads((folder / "run.json").read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return False
    return isinstance(meta, dict) and bool(meta.get("fleet"))


class FleetHost:
    """Holds the server's fleet: opened on first use (or at start when its folder exists),
    closed with the server."""

    def __init__(self, runs_root: Path, spec: FleetSpec) -> None:
        self.spec = spec
        self.folder = runs_root / f"{FLEET_PREFIX}{spec.scenario}"
        self._fleet: Fleet | None = None
        self._lock = threading.Lock()

    @property
    def opened(self) -> Fleet | None:
        """The fleet when it is open (None before the first order)."""
        return self._fleet

    def resume_if_there(self) -> None:
        """Continue the fleet of a previous server in the same runs folder, if there is one."""
        if (self.folder / "run.json").is_file():
            self.fleet()

    def fleet(self) -> Fleet:
        with self._lock:
            if self._fleet is None:
                self._fleet = self._open()
                self._fleet.start(self.spec.pace)
            return self._fleet

    def _open(self) -> Fleet:
        resume = (self.folder / "run.json").is_file()
        if resume and not is_fleet_folder(self.folder):
            raise ConsoleError(
                409,
                f"the fleet's folder {self.folder.name} holds a run that is not a fleet's; "
                "move it away from the runs folder",
            )
        spec = self.spec
        fleet = open_fleet(spec.source, backend=spec.backend, folder=self.folder, resume=resume)
        if resume:
            left = [o.id for o in fleet.orders() if not o.state.final]
            log.warning("fleet %s continued: orders in hand %s", self.folder, left or "none")
        return fleet

    def busy(self) -> list[str]:
        """The orders in hand (not finished)."""
        fleet = self._fleet
        if fleet is None:
            return []
        return [o.id for o in fleet.orders() if not o.state.final]

    def close(self) -> None:
        with self._lock:
            fleet, self._fleet = self._fleet, None
        if fleet is not None:
            fleet.close()
