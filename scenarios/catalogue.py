"""The scenario catalogue: bundled scenarios with goals and their expected outcomes.

Every suite runs over it (planning, symbolic execution, and, where physics matters, sim).
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Case:
    scenario: str
    goal: str
    robot: str | None = None
    solvable: bool = True
    steps: int | None = None  # the length of the shortest plan, when known


CATALOGUE: tuple[Case, ...] = (
    Case("rotor_press", "box on press table", steps=6),
    Case("rotor_press", "the full rotor box on the rotor press table", steps=6),
    Case("rotor_press", "box on press table", robot="pr2", steps=4),
    Case("rotor_press", "little helper at the rotor press station", steps=1),
    Case("rotor_press", "holding box3", steps=2),
    Case("rotor_press", "box1 on platform and box2 on rotor press table", steps=9),
    Case("rotor_press", "box on press table and box on platform", steps=9),
    Case(
        "rotor_press",
        "box1 on press table and box on platform and box on warehouse table",
        solvable=False,
    ),
    Case("pr2_tabletop", "put the red box on table 2", steps=3),
    Case("pr2_tabletop", "all boxes on table 2"),
    Case("edge_of_view", "near part on shelf and right part on shelf", steps=7),
    Case("factory_small", "finished pump on packing table and full rotor box on assembly table"),
    Case("factory_small", "bring the screw box to the packing station"),
    Case("factory_small", "box1 on platform", robot="pr2", solvable=False),
    Case(
        "factory_trio",
        "finished pump on packing table and full rotor box on assembly table "
        "and motor housing on warehouse table",
    ),
    Case(
        "factory_trio", "helper a at warehouse and helper b at press and pr2 at assembly", steps=3
    ),
)
