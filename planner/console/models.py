"""The console API's models: requests in, responses out; the OpenAPI schema is made from them.

Plan and run responses are the objects `skillplan plan --json` and `skillplan run --json` print
(``PlanResult.to_json`` and ``result_json``); their models allow extra keys, so that a field the
CLI adds is served as it is.
"""

from __future__ import annotations

from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field

from planner.execution.options import RunOptions

Backend = Literal["symbolic", "sim"]  # planner.execution.backends.BACKENDS (a test checks)
Planner = Literal["auto", "pyperplan", "fast-downward", "fast-downward-opt", "temporal"]  # PLANNERS
RunStateName = Literal["queued", "running", "done"]

MAX_GOAL_CHARS = 2000


class Open(BaseModel):
    """A response model that passes on keys it does not declare."""

    model_config = ConfigDict(extra="allow")


class Scenario(BaseModel):
    name: str
    description: str
    origin: Literal["bundled", "file", "upload"]


class ScenarioList(BaseModel):
    default: str
    scenarios: list[Scenario]


class Upload(BaseModel):
    filename: str = Field("upload.toml", max_length=200, description="shown in error messages")
    toml: str = Field(description="the scenario file's text")


class GoalRequest(BaseModel):
    scenario: str
    goal: str = Field(max_length=MAX_GOAL_CHARS)
    robot: str | None = Field(None, description="the robot that may act, or a robot model")


class PlanRequest(GoalRequest):
    planner: Planner = "auto"
    timeout_s: float = Field(60.0, gt=0, le=600)
    geometry: bool = Field(
        True,
        description="check reach by IK, sight and the floor on the robots' models first, as a run"
        " does (false: `skillplan plan --no-geometry`, the models' numbers only)",
    )


class RunRequest(GoalRequest):
    backend: Backend = "symbolic"
    faults: str | None = Field(None, max_length=500, examples=["grasp_slip@2"])
    seed: int = Field(0, ge=0, le=2**31 - 1)
    planner: Planner = "auto"
    max_replans: int = Field(3, ge=0, le=20)
    video: bool = Field(False, description="record video.mp4 (sim backend)")
    perception: Literal["images", "geometric"] = Field(
        "images", description="how the sim backend's robots see (`skillplan run --perception`)"
    )

    def options(self) -> RunOptions:
        """The run options (validated: bad faults raise BadInputError, a 422), with parallel
        dispatch (the default of `skillplan run`)."""
        fields = self.model_dump(
            include={"backend", "faults", "seed", "planner", "max_replans", "perception"}
        )
        return RunOptions(**fields, concurrency="parallel")


class NameMatch(BaseModel):
    phrase: str
    tier: Literal["exact", "subset", "prefix"] | None
    ids: list[str]
    ambiguous: bool
    unresolved: bool = Field(
        False,
        description="ambiguous, and the goal as read kept only some of the candidates: the "
        "console asks which before it runs",
    )


class ClauseExplanation(BaseModel):
    text: str
    ok: bool
    meaning: str
    literals: list[str]
    error: str
    names: list[NameMatch]
    unknown: list[str]


class Refusal(BaseModel):
    """Why a goal that reads cannot be met: the clause, the cause, the reason, the way out."""

    clause: str
    cause: Literal["capacity", "reach", "contradiction"]
    reason: str
    way_out: str


class GoalExplanation(BaseModel):
    text: str
    ok: bool
    clauses: list[ClauseExplanation]
    literals: list[str]
    error: str
    refusal: Refusal | None = None
    blocking: list[str] = Field(
        default_factory=list, description="what to say before the goal is run (unresolved names)"
    )


class PlanStep(Open):
    skill: str
    args: dict[str, Any]


class RuledOut(Open):
    """A pick or place the check found one robot cannot do: ``robot``, ``object`` (a pick) or
    ``surface`` (a place), and ``reason``, as `skillplan plan --json` lists it."""

    robot: str
    reason: str


class PlanResponse(Open):
    """The `skillplan plan --json` object."""

    status: str
    planner: str
    time_s: float
    goal: list[str]
    chosen: list[str]
    plan: list[PlanStep]
    message: str
    geometry: bool
    ruled_out: list[RuledOut]


class Pddl(BaseModel):
    domain: str
    problem: str


class RunCreated(BaseModel):
    id: str


class RunState(Open):
    """The `skillplan run --json` object (its fields once the run is done) plus ``state``."""

    id: str
    state: RunStateName
    scenario: str | None = None
    goal_text: str | None = None
    backend: str | None = None
    live: bool = Field(description="run by this server (else read from its folder)")
    status: str | None = None
    goal: list[str] | None = None
    reached: list[str] | None = None
    unmet: list[str] | None = None
    replans: int | None = None
    message: str | None = None
    time_s: float | None = None
    steps: list[dict[str, Any]] | None = None
    run_dir: str | None = None
    keyframes: int = 0
    video: bool = False


class RunList(BaseModel):
    runs: list[RunState]


class WorldView(Open):
    """The robots' world model as a map (world x, y [m]) and a table of objects."""

    name: str
    floor: list[float]
    stations: list[dict[str, Any]]
    surfaces: list[dict[str, Any]]
    obstacles: list[dict[str, Any]]
    robots: list[dict[str, Any]]
    objects: list[dict[str, Any]]


class Stopped(BaseModel):
    id: str
    state: RunStateName
    message: str


class OrderRequest(BaseModel):
    """An order for the server's fleet: `skillplan order add`."""

    goal: str = Field(max_length=MAX_GOAL_CHARS, examples=["box1 on press table"])
    priority: int = Field(0, ge=-100, le=100, description="higher first")
    robot: str | None = Field(None, description="only this robot acts for it (None: any)")
    deadline_s: float | None = Field(
        None, gt=0, le=86400, description="finish within this long after submission [s]"
    )


class OrderOut(Open):
    """An order (``Order.to_json``): id, goal, priority, robot, deadline_s, state, submitted_s,
    eta_s (its planned finish), started_s, finished_s [s on the fleet's clock], reason,
    put_down."""

    id: str
    goal: str
    state: Literal["queued", "planned", "running", "done", "failed", "cancelled"]
    priority: int = 0
    eta_s: float | None = None
    reason: str | None = None


class OrderList(BaseModel):
    scenario: str
    backend: str
    now_s: float = Field(description="the fleet's clock [s]")
    orders: list[OrderOut]


class FleetState(BaseModel):
    """The fleet for a Gantt: its clock, the steps done, running and planned, its world."""

    scenario: str
    backend: str
    open: bool = Field(description="opened (by a first order, or continued at start)")
    now_s: float
    pace: float | None = Field(description="simulated s per wall s at most (None: flat out)")
    steps: list[dict[str, Any]] = Field(
        description="robot, skill, orders, start_s, end_s [s on the fleet's clock], state "
        "(done, failed, running, planned)"
    )
    world: WorldView | None = None
