"""Plan validation with unified-planning's sequential plan validator, on the suite's PDDL files.

Every plan a benchmark records goes through here: the domain and problem files are read with
``PDDLReader``, the plan text ("(action arg ...)" lines, ';' comments) with
``PDDLReader.parse_plan_string``, and ``PlanValidator(name="sequential_plan_validator")`` says
whether it reaches the goal. A plan naming an unknown action or object is invalid, not an error.

Also a command, for runs outside the harness (the Downward Lab experiment):
``python -m planner.bench.planning.validate DOMAIN PROBLEM PLAN OUT.json``.
"""

from __future__ import annotations

import json
import logging
import sys
import threading
from collections.abc import Sequence
from functools import lru_cache
from pathlib import Path

import unified_planning.model as upm
from unified_planning.engines import ValidationResultStatus
from unified_planning.io import PDDLReader
from unified_planning.shortcuts import PlanValidator, get_environment

log = logging.getLogger(__name__)
get_environment().credits_stream = None
_LOCK = threading.Lock()  # unified-planning's environment is not thread-safe


@lru_cache(maxsize=8)
def _problem(domain: Path, problem: Path) -> upm.Problem:
    return PDDLReader().parse_problem(str(domain), str(problem))


def plan_steps(text: str) -> list[str]:
    """The action lines of a plan text (comments and blank lines dropped)."""
    lines = (line.split(";")[0].strip() for line in text.splitlines())
    return [line for line in lines if line.startswith("(")]


def validate(domain: Path, problem: Path, plan_text: str) -> bool:
    """Whether the plan in ``plan_text`` solves the problem of the PDDL files (sequentially)."""
    with _LOCK:
        prob = _problem(domain.resolve(), problem.resolve())
        try:
            plan = PDDLReader().parse_plan_string(prob, "\n".join(plan_steps(plan_text)))
        except Exception as e:  # an unknown action or object: the plan is wrong
            log.info("plan not readable against %s: %s", problem, e)
            return False
        with PlanValidator(name="sequential_plan_validator") as validator:
            result = validator.validate(prob, plan)
    return result.status is ValidationResultStatus.VALID


def main(argv: Sequence[str]) -> int:
    """``DOMAIN PROBLEM PLAN OUT.json``: write {"valid": bool|null, "plan_length": int|null}
    (null when there is no plan file)."""
    domain, problem, plan_file, out = (Path(a) for a in argv)
    result: dict[str, object] = {"valid": None, "plan_length": None}
    if plan_file.is_file():
        text = plan_file.read_text(encoding="utf-8")
        result = {"valid": validate(domain, problem, text), "plan_length": len(plan_steps(text))}
    out.write_text(json.dumps(result) + "\n", encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
