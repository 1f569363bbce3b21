"""/api/goal/explain, /api/plan, /api/pddl: what a goal means, its plan, its PDDL."""

from __future__ import annotations

from dataclasses import asdict
from typing import Annotated

from fastapi import APIRouter, Depends

from planner.console import adapter
from planner.console.models import GoalExplanation, GoalRequest, Pddl, PlanRequest, PlanResponse
from planner.console.state import Console, console
from planner.planning.reachability import check_goal

router = APIRouter(prefix="/api", tags=["plans"])
Dep = Annotated[Console, Depends(console)]


@router.post("/goal/explain")
def explain_goal(body: GoalRequest, c: Dep) -> GoalExplanation:
    """How each clause of the goal resolves against the scenario's world, as typed: its
    meaning, the names it matched (ambiguous ones with their candidates), unknown words."""
    session = c.catalogue.session(body.scenario, body.robot)
    found = adapter.explain(session, body.goal)
    data = asdict(found)
    data["blocking"] = []
    for clause, explained in zip(data["clauses"], found.clauses, strict=True):
        for name, match in zip(clause["names"], explained.names, strict=True):
            name["ambiguous"] = match.ambiguous
            reads = clause["ok"] and bool(clause["literals"])
            name["unresolved"] = (
                reads and match.ambiguous and _picked(name["ids"], clause["literals"])
            )
            if name["unresolved"]:
                data["blocking"].append(_say_which(name["phrase"], name["ids"]))
    refused = found.refusal
    if found.ok and refused is None:  # the relaxed check, as `plan` makes it before searching
        refused = check_goal(session.world, adapter.parse(session, body.goal), session.robots)
    data["refusal"] = refused.to_json() if refused is not None else None
    return GoalExplanation.model_validate(data)


def _picked(ids: list[str], literals: list[str]) -> bool:
    """Whether the goal read kept only some of an ambiguous name's candidates (it chose one
    for the user: 'press' as the table, not the station)."""
    named = set()  # every word of the literals: "any of (on(box1, t) | on(box2, t))"
    for literal in literals:
        for sep in "(),|":
            literal = literal.replace(sep, " ")
        named.update(literal.split())
    return not all(i in named for i in ids)


def _say_which(phrase: str, ids: list[str]) -> str:
    return f"'{phrase}' could be {', '.join(ids[:-1])} or {ids[-1]}: say which (e.g. '{ids[-1]}')"


@router.post("/plan")
def plan_goal(body: PlanRequest, c: Dep) -> PlanResponse:
    """The `skillplan plan --json` object: status, planner, goal literals, the chosen options
    and the plan of skill calls (an unreachable goal is status "unreachable", not an error)."""
    session = c.catalogue.session(body.scenario, body.robot)
    result = adapter.plan_goal(session, body.goal, body.planner, body.timeout_s, body.geometry)
    return PlanResponse.model_validate(result.to_json())


@router.post("/pddl")
def export_pddl(body: GoalRequest, c: Dep) -> Pddl:
    """domain.pddl and problem.pddl as `skillplan export-pddl` writes them."""
    domain, problem = adapter.export_pddl(c.catalogue.session(body.scenario, body.robot), body.goal)
    return Pddl(domain=domain, problem=problem)
