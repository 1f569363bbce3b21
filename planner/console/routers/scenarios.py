"""/api/scenarios: the scenarios on offer, uploads, and a scenario's world as a map."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Depends

from planner.console.models import Scenario, ScenarioList, Upload, WorldView
from planner.console.state import Console, console
from planner.console.world_view import world_view

router = APIRouter(prefix="/api/scenarios", tags=["scenarios"])
Dep = Annotated[Console, Depends(console)]


@router.get("")
def list_scenarios(c: Dep) -> ScenarioList:
    """The bundled scenarios, the one given to `skillplan serve`, and uploads."""
    entries = c.catalogue.entries.values()
    return ScenarioList(
        default=c.catalogue.default,
        scenarios=[
            Scenario(name=e.name, description=e.description, origin=e.origin) for e in entries
        ],
    )


@router.post("", status_code=201)
def upload_scenario(body: Upload, c: Dep) -> Scenario:
    """Upload a scenario TOML: validated by the scenario loader (422 with the key and the fix
    when it is refused), then offered under the returned name."""
    e = c.catalogue.upload(body.filename, body.toml)
    return Scenario(name=e.name, description=e.description, origin=e.origin)


@router.get("/{name}/world")
def scenario_world(name: str, c: Dep, robot: str | None = None) -> WorldView:
    """The scenario's world model as it starts: the map and the objects table."""
    return WorldView(**world_view(c.catalogue.session(name, robot).world))
