"""Fault injection by name and seed, shared by the sim and symbolic backends.

Spec: comma-separated ``KIND[@WHEN]``. WHEN is a step number (``grasp_slip@2``: at the first step
at or after step 2 where the fault applies), a skill name (``object_displaced@pick``: at the first
call of that skill), or absent (a step drawn from the seed). Each fault fires once.

A fault that fires is a :class:`Disturbance`: what it did (the kind, the object, where it put it),
at which step, to which robot's call. The backend hands it to its :data:`FaultJournal` (the run's
trace, written to disk) *before* it changes the truth, so a crash cannot lose a change that was
made; a resumed run applies the lasting ones (:data:`LASTING`) again to the truth it restores.
"""

from __future__ import annotations

import random
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any, Literal, NamedTuple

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

LASTING: frozenset[FaultKind] = frozenset(
    ("object_displaced", "object_moved", "object_removed", "place_occupied")
)
"""The kinds whose change to the world outlasts the step they fire at (an outside hand moved or
took an object): a resume applies them again. The others belong to the step in flight (a grasp
that slips, a miss of the camera, a blocked aisle) and go with it."""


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

    def index(self, fault: Fault) -> int:
        """The position of ``fault`` in this plan (as the spec lists it, from 0)."""
        return next(k for k, f in enumerate(self.faults) if f is fault)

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


@dataclass(frozen=True)
class Spot:
    """Where a fault put an object: on ``surface`` at (x, y) in its frame [m], turned by yaw
    [rad]."""

    surface: str
    x: float
    y: float
    yaw: float = 0.0


class Change(NamedTuple):
    """What a fault is about to do to an object: put it at ``put`` (None: take it out of the
    factory, or leave it where it is), described by ``what``."""

    object: str
    put: Spot | None
    what: str


@dataclass(frozen=True)
class Disturbance:
    """A fault as it fired. fault: its position in the run's fault plan; step: the run's step
    number (as ``KIND@STEP`` counts) of ``robot``'s call of ``skill`` it fired at; object: the
    object it changed; put: where it put that object (None: it did not move it, or, with
    ``object_removed``, it took it out of the factory); what: the sentence for people."""

    kind: FaultKind
    fault: int
    step: int
    robot: str
    skill: str
    object: str | None = None
    put: Spot | None = None
    what: str = ""

    @property
    def lasting(self) -> bool:
        """Whether a resume applies it again (see :data:`LASTING`)."""
        return self.kind in LASTING

    @property
    def removes(self) -> bool:
        """It took ``object`` out of the factory."""
        return self.kind == "object_removed"

    def to_json(self) -> dict[str, Any]:
        put = None if self.put is None else {**vars(self.put)}
        return {
            "kind": self.kind,
            "fault": self.fault,
            "step": self.step,
            "robot": self.robot,
            "skill": self.skill,
            "object": self.object,
            "put": put,
            "what": f"{self.kind}: {self.what}",
        }

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> Disturbance | None:
        """The disturbance a trace record holds, or None when it holds none (a record of an
        older version: only ``what``)."""
        kind = next((k for k in FAULTS if k == data.get("kind")), None)
        if kind is None or not isinstance(data.get("fault"), int):
            return None
        put = data.get("put")
        spot = None
        if isinstance(put, Mapping):
            spot = Spot(str(put["surface"]), float(put["x"]), float(put["y"]), float(put["yaw"]))
        what = str(data.get("what", "")).removeprefix(f"{kind}: ")
        obj = data.get("object")
        return cls(
            kind,
            int(data["fault"]),
            int(data.get("step", 0)),
            str(data.get("robot", "")),
            str(data.get("skill", "")),
            None if obj is None else str(obj),
            spot,
            what,
        )


FaultJournal = Callable[[Disturbance], None]
"""Where a backend writes a disturbance before it applies it (durably: it returns once the
record is on disk)."""
