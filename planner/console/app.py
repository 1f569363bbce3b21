"""The console's ASGI app: the JSON API (one router per resource) and the single page.

Errors: a deliberate skillplan error is a 4xx with its message (the one the CLI prints), a
request that does not fit the models is a 422 naming the field, and anything else is a 500 with
a one-line message (the traceback goes to the server log only).
"""

from __future__ import annotations

import logging
import tempfile
from collections.abc import AsyncIterator
from contextlib import asynccontextmanager
from pathlib import Path

from fastapi import Depends, FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import FileResponse, JSONResponse
from fastapi.staticfiles import StaticFiles

from domain.errors import SkillplanError
from planner.console.catalogue import Catalogue
from planner.console.errors import ConsoleError
from planner.console.fleet import FleetHost, FleetSpec
from planner.console.history import History
from planner.console.routers import orders, plans, runs, scenarios
from planner.console.runs import RunManager, StepGate
from planner.console.security import BodyLimit, require_token
from planner.console.settings import Settings
from planner.console.state import Console

log = logging.getLogger(__name__)
STATIC = Path(__file__).parent / "static"


def create_app(settings: Settings, step_gate: StepGate | None = None) -> FastAPI:
    """The app; ``step_gate(run_id, k)`` is called before each step of a run (tests use it
    to hold a run at a step)."""
    # uploaded scenarios live as long as the app: removed at shutdown, or when the app is
    # collected or the process exits (a test's app that never starts its lifespan)
    uploads = tempfile.TemporaryDirectory(prefix="skillplan-uploads-")
    upload_dir = Path(uploads.name)
    catalogue = Catalogue(upload_dir, settings.scenario)
    first = catalogue.entry(catalogue.default)
    spec = FleetSpec(first.name, first.source, settings.fleet_backend, settings.pace)
    fleet = FleetHost(settings.runs_root, spec)

    @asynccontextmanager
    async def lifespan(_: FastAPI) -> AsyncIterator[None]:
        yield
        fleet.close()  # the running steps finish and commit
        uploads.cleanup()

    app = FastAPI(
        title="skillplan console",
        version="1",
        description="State a goal, see the plan, run it, watch the robots and the world; "
        "give orders to the fleet while it works. The same JSON as the CLI's --json.",
        openapi_url=None,  # served below, behind the token like every other /api call
        docs_url=None,  # the Swagger and ReDoc pages load scripts from a CDN: not here
        redoc_url=None,
        lifespan=lifespan,
    )
    fleet.resume_if_there()  # a server restarted after a crash continues the orders it had
    app.state.settings = settings
    app.state.uploads = uploads  # kept with the app: its collection removes the folder
    app.state.console = Console(
        settings,
        catalogue,
        RunManager(settings.runs_root, step_gate, fleet),
        History(settings.runs_root),
        fleet,
    )
    guard = [Depends(require_token)]
    for router in (scenarios.router, plans.router, runs.router, orders.router):
        app.include_router(router, dependencies=guard)

    @app.get("/api/openapi.json", include_in_schema=False, dependencies=guard)
    def openapi() -> JSONResponse:
        return JSONResponse(app.openapi())

    _add_error_handlers(app)
    app.add_middleware(BodyLimit, limit=settings.max_upload_bytes)

    @app.get("/", include_in_schema=False)
    def index() -> FileResponse:
        return FileResponse(STATIC / "index.html", headers={"Cache-Control": "no-cache"})

    app.mount("/static", StaticFiles(directory=STATIC), name="static")
    return app


def _add_error_handlers(app: FastAPI) -> None:
    @app.exception_handler(ConsoleError)
    async def console_error(_: Request, e: ConsoleError) -> JSONResponse:
        return JSONResponse({"detail": str(e)}, status_code=e.status)

    @app.exception_handler(SkillplanError)
    async def bad_input(_: Request, e: SkillplanError) -> JSONResponse:
        return JSONResponse({"detail": str(e)}, status_code=422 if e.exit_code == 2 else 409)

    @app.exception_handler(RequestValidationError)
    async def invalid(_: Request, e: RequestValidationError) -> JSONResponse:
        problems = [
            f"{'.'.join(str(p) for p in err['loc'] if p != 'body') or 'body'}: {err['msg']}"
            for err in e.errors()
        ]
        return JSONResponse({"detail": "; ".join(problems)}, status_code=422)

    @app.exception_handler(Exception)
    async def bug(request: Request, e: Exception) -> JSONResponse:
        log.error("%s %s failed", request.method, request.url.path, exc_info=e)
        message = f"internal error ({type(e).__name__}); the server log has the details"
        return JSONResponse({"detail": message}, status_code=500)
