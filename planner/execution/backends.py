"""The execution backends by name (an explicit registry)."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

from domain.errors import BadInputError
from domain.world.model import World
from skills.context import Backend
from skills.faults import FaultPlan
from skills.profile import RobotProfile
from skills.symbolic import SymbolicBackend

Perception = Literal["images", "geometric"]
PERCEPTION: tuple[Perception, ...] = ("images", "geometric")  # the sim backend's; images default


@dataclass(frozen=True)
class BackendOptions:
    """perception (sim): ``images``, detections from rendered depth images, or ``geometric``,
    true poses through field-of-view and occlusion checks with noise."""

    faults: FaultPlan
    seed: int = 0
    run_dir: Path | None = None
    video: Path | None = None
    perception: Perception = "images"


def check_perception(perception: str) -> Perception:
    """The perception named, or BadInputError naming the choices."""
    for p in PERCEPTION:
        if perception == p:
            return p
    raise BadInputError(f"perception {perception!r}: choose one of {', '.join(PERCEPTION)}")


Factory = Callable[[World, Mapping[str, RobotProfile], BackendOptions], Backend]


def _symbolic(truth: World, profiles: Mapping[str, RobotProfile], opts: BackendOptions) -> Backend:
    return SymbolicBackend(truth, profiles, opts.faults, opts.seed)


def _sim(truth: World, profiles: Mapping[str, RobotProfile], opts: BackendOptions) -> Backend:
    try:  # imported here: the symbolic backend needs no MuJoCo
        from robots.sim.backend import SimBackend
    except ModuleNotFoundError as e:
        raise BadInputError(
            f"the sim backend is not available ({e}); use --backend symbolic"
        ) from e
    return SimBackend(truth, profiles, opts)


BACKENDS: dict[str, Factory] = {"symbolic": _symbolic, "sim": _sim}
DEFAULT_BACKEND = "sim"


def make_backend(
    name: str, truth: World, profiles: Mapping[str, RobotProfile], opts: BackendOptions
) -> Backend:
    if name not in BACKENDS:
        raise BadInputError(f"unknown backend {name!r}; choose one of {', '.join(BACKENDS)}")
    return BACKENDS[name](truth, profiles, opts)


def check_video(name: str, video: Path | None) -> None:
    """Refuse a video that could not be recorded (the sim backend with offscreen rendering
    turned off) before anything is written; other backends record no video."""
    if video is None or name != "sim":
        return
    try:
        from robots.sim.world import offscreen
    except ModuleNotFoundError:
        return  # make_backend says the sim backend is missing
    offscreen.check_video()
