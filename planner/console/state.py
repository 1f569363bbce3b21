"""What the routers share: the settings, the scenario catalogue, the live runs, the history,
the fleet that takes orders."""

from __future__ import annotations

from dataclasses import dataclass

from fastapi import Request

from planner.console.catalogue import Catalogue
from planner.console.fleet import FleetHost
from planner.console.history import History
from planner.console.runs import RunManager
from planner.console.settings import Settings


@dataclass(frozen=True)
class Console:
    settings: Settings
    catalogue: Catalogue
    runs: RunManager
    history: History
    fleet: FleetHost


def console(request: Request) -> Console:
    """FastAPI dependency: the app's Console."""
    found: Console = request.app.state.console
    return found
