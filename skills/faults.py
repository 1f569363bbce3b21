"""Fault injection by name and seed, shared by the sim and symbolic backends.

Spec: comma-separated ``KIND[@WHEN]``. WHEN is a step number (``grasp_slip@2``: at the first step
at or after step 2 where the fault applies), a skill name (``object_displaced@pick``: at the first
call of that skill), or absent (a step drawn from the seed). Each fault fires once.
"""

from __future__ import annotations

import random
from dataclasses import dataclass, field
from typing import Literal

from domain.errors import BadInputError

FaultKind = Literal[
    "grasp_slip",
    "object_displaced",
    "object_moved",
    "place_occupied",
    "detection_miss",
    "drive_blocked",
    "object_removed",
]

FAULTS: dict[FaultKind, tuple[str, str]] = {
    # kind: (skill it applies to, what happens)
    "grasp_slip": ("pick", "the object drops back onto the surface after the lift"),
    "object_displaced": (
        "pick",
        "the object is moved elsewhere on the same surface before the pick",
    ),
    "object_moved": ("pick", "the object is moved to another station's surface before the pick"),
    "place_occupied": ("place", "an object appears at the place spot before the place"),
    "detection_miss": ("pick", "the object is not seen once"),
    "drive_blocked": ("drive_to_station", "the way to the station is blocked for a while"),
    "object_removed": ("pick", "the object is taken out of the factory before the pick"),
}

SIM_FAULTS: tuple[FaultKind, ...] = (
    "grasp_slip",
    "object_displaced",
    "place_occupied",
    "detection_miss",
    "object_removed",
)
"""The kinds the sim backend injects (the others are symbolic only)."""

SKILL_NAMES = ("drive_to_station", "pick", "place", "scan")


@dataclass
class Fault:
    kind: FaultKind
    step: int | None = None  # fire at the first applicable step >= step
    skill: str | None = None  # or at the first call of this skill
    fired: bool = False

    @property
    def applies_to(self) -> str:
        return FAULTS[self.kind][0]

    def due(self, step: int, skill: str) -> bool:
        if self.fired or skill != self.applies_to:
            return False
        if self.step is not None:
            return step >= self.step
        return self.skill is None or self.skill == skill


@dataclass
class FaultPlan:
    faults: list[Fault] = field(default_factory=list)
    spec: str = ""

    def due(self, step: int, skill: str) -> list[Fault]:
        return [f for f in self.faults if f.due(step, skill)]

    @property
    def fired(self) -> list[str]:
        return [f.kind for f in self.faults if f.fired]


def parse_faults(spec: str | None, seed: int = 0) -> FaultPlan:
    """Parse a ``--faults`` spec; a fault without ``@`` gets a step in 1..6 from ``seed``."""
    if not spec:
        return FaultPlan()
    rng = random.Random(seed)
    faults = []
    for raw in (p.strip() for p in spec.split(",")):
        if not raw:
            continue
        name, _, when = raw.partition("@")
        kind = next((k for k in FAULTS if k == name), None)
        if kind is None:
            raise BadInputError(
                f"unknown fault {name!r} in --faults {spec!r}; known: {', '.join(FAULTS)}"
            )
        if not when:
            faults.append(Fault(kind, step=rng.randint(1, 6)))
        elif when.isdigit() and int(when) >= 1:
            faults.append(Fault(kind, step=int(when)))
        elif when in SKILL_NAMES:
            faults.append(Fault(kind, skill=when))
        else:
            raise BadInputError(
                f"bad fault trigger {when!r} in {raw!r}: give a step number >= 1 or a skill name "
                f"({', '.join(SKILL_NAMES)}), e.g. grasp_slip@2 or object_displaced@pick"
            )
    return FaultPlan(faults, spec)
