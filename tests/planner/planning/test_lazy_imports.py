"""What planning a goal loads: the fleet model's solver only when it plans; the plan
validator (unified-planning's engines) for every plan.

OR-Tools' cp_model imports pandas (about 50 MB of a run's memory); a goal that ``auto`` grounds
and searches itself does not need it. Every plan is checked by unified-planning's validator,
whose engines import ConfigSpace and scipy.stats. Each case runs in a fresh interpreter: the
test process has imported them all.
"""

from __future__ import annotations

import json
import subprocess
import sys

HEAVY = ("ortools.sat.python.cp_model", "pandas", "unified_planning.engines", "scipy.stats")

PLAN = """
import json, sys
from planner import open_session
result = open_session({scenario!r}).plan({goal!r})
print(json.dumps({{"planner": result.planner, "solved": result.solved,
                  "loaded": [m for m in {heavy!r} if m in sys.modules]}}))
"""


def _plan_in_fresh_process(scenario: str, goal: str) -> dict[str, object]:
    code = PLAN.format(scenario=scenario, goal=goal, heavy=HEAVY)
    done = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=300, check=True
    )
    return dict(json.loads(done.stdout.strip().splitlines()[-1]))


def test_a_goal_auto_searches_itself_loads_no_solver_library_but_the_validator() -> None:
    # "box" is any box: an existential clause, which the fleet model does not plan
    out = _plan_in_fresh_process("rotor_press", "box on press table")
    assert out["solved"] and out["planner"] == "auto:gbf-hff"
    assert out["loaded"] == ["unified_planning.engines", "scipy.stats"]


def test_a_transport_goal_loads_the_fleet_model_and_its_validator() -> None:
    out = _plan_in_fresh_process("rotor_press", "box1 on press table")
    assert out["solved"] and out["planner"] == "fleet-cpsat"
    assert {"ortools.sat.python.cp_model", "unified_planning.engines"} <= set(out["loaded"])
