"""The run options: one validated model for `skillplan run`, :meth:`Session.run` and the
console (:class:`planner.console.models.RunRequest` makes one), checked once, when made."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, fields, replace
from pathlib import Path
from typing import Any

from domain.errors import BadInputError
from planner.errors import PlannerError
from planner.execution.backends import BACKENDS, DEFAULT_BACKEND, Perception, check_perception
from planner.execution.dispatch import CONCURRENCY, Concurrency
from planner.planning import PLANNERS
from skills.faults import FaultPlan, parse_faults

RUN_JSON_FIELDS = (
    "backend",
    "seed",
    "faults",
    "planner",
    "max_replans",
    "concurrency",
    "perception",
)


def check_planner(name: str) -> str:
    """``name`` when it is one of :data:`planner.planning.PLANNERS`, else a PlannerError."""
    if name not in PLANNERS:
        raise PlannerError(f"unknown planner {name!r}; choose one of {', '.join(PLANNERS)}")
    return name


@dataclass(frozen=True)
class RunOptions:
    """How a goal is run.

    backend: ``"sim"`` (MuJoCo physics) or ``"symbolic"`` (declared effects); planner: one of
    :data:`planner.planning.PLANNERS`; faults: ``KIND[@WHEN],...`` (see :mod:`skills.faults`);
    seed: faults, noise and sampling; max_replans: the replanning budget (>= 0); concurrency:
    ``"parallel"`` (robots at once, a plan of least makespan) or ``"sequential"``; run_dir: the
    run folder (empty or absent; None: runs/SCENARIO-TIME); video: an .mp4 to record (sim);
    perception (sim): ``"images"`` (detections from rendered depth images) or ``"geometric"``
    (true poses through field-of-view and occlusion checks, with noise).
    Bad values raise BadInputError (PlannerError for the planner) naming the valid ones."""

    backend: str = DEFAULT_BACKEND
    planner: str = "auto"
    faults: str | None = None
    seed: int = 0
    max_replans: int = 3
    concurrency: Concurrency = "parallel"
    run_dir: Path | None = None
    video: Path | None = None
    perception: Perception = "images"

    def __post_init__(self) -> None:
        if self.max_replans < 0:
            raise BadInputError(f"--max-replans must be >= 0, found {self.max_replans}")
        check_planner(self.planner)
        if self.concurrency not in CONCURRENCY:
            raise BadInputError(
                f"concurrency {self.concurrency!r}: choose one of {', '.join(CONCURRENCY)}"
            )
        if self.backend not in BACKENDS:
            raise BadInputError(
                f"unknown backend {self.backend!r}; choose one of {', '.join(BACKENDS)}"
            )
        self.fault_plan()  # bad faults raise now
        check_perception(self.perception)
        for name in ("run_dir", "video"):  # a str from the Python API
            value = getattr(self, name)
            if value is not None and not isinstance(value, Path):
                object.__setattr__(self, name, Path(value))

    def fault_plan(self) -> FaultPlan:
        """The faults to inject, drawn from the seed where no step is given."""
        return parse_faults(self.faults, self.seed)

    def changed(self, **changes: Any) -> RunOptions:
        """These options with some fields changed (validated again); an unknown name raises."""
        known = [f.name for f in fields(self)]
        unknown = sorted(set(changes) - set(known))
        if unknown:
            raise BadInputError(
                f"unknown run option {unknown[0]!r}; the run options are {', '.join(known)}"
            )
        return replace(self, **changes)

    def to_json(self) -> dict[str, Any]:
        """The fields run.json records (the run folder and video are where it lies)."""
        return {name: getattr(self, name) for name in RUN_JSON_FIELDS}

    @classmethod
    def from_json(cls, meta: Mapping[str, Any]) -> RunOptions:
        """The options run.json recorded (a resume); runs made before concurrency was an
        option ran sequentially, and before perception was, geometrically."""
        return cls(
            backend=str(meta["backend"]),
            planner=str(meta.get("planner", "auto")),
            faults=meta.get("faults"),
            seed=int(meta.get("seed", 0)),
            max_replans=int(meta.get("max_replans", 3)),
            concurrency=meta.get("concurrency", "sequential"),
            perception=meta.get("perception", "geometric"),
        )
