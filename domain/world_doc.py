"""The ``skillplan-world`` JSON document (see :mod:`domain.serialize`) as pydantic models, and the
World it describes."""

from __future__ import annotations

from typing import Annotated, Any, Literal

import numpy as np
from pydantic import AfterValidator, BaseModel, ConfigDict, Discriminator, Field, Strict, Tag
from pydantic_core import PydanticCustomError

from domain.entities import (
    BaseKind,
    Capabilities,
    InGripper,
    Location,
    Missing,
    Obstacle,
    OnSurface,
    Robot,
    Station,
    Surface,
    WorldObject,
)
from domain.pose import Pose
from domain.validation import expected_as

Text = Annotated[str, Strict(), Field(min_length=1, pattern=r"\S")]
Number = Annotated[float, Strict(), Field(allow_inf_nan=False)]
Positive = Annotated[float, Strict(), Field(gt=0, allow_inf_nan=False)]
Flag = Annotated[bool, Strict()]
Vec3 = Annotated[tuple[Number, Number, Number], expected_as("an array of 3 numbers")]
Size2 = Annotated[tuple[Positive, Positive], expected_as("an array of 2 positive numbers")]
Size3 = Annotated[
    tuple[Positive, Positive, Positive], expected_as("an array of 3 positive numbers")
]


def _non_zero(q: tuple[float, float, float, float]) -> tuple[float, float, float, float]:
    if float(np.linalg.norm(q)) < 1e-9:
        raise PydanticCustomError("expected", "a non-zero quaternion (w, x, y, z)")
    return q


Quat = Annotated[
    tuple[Number, Number, Number, Number],
    expected_as("an array of 4 numbers"),
    AfterValidator(_non_zero),
]


class _Doc(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class PoseDoc(_Doc):
    xyz: Vec3
    quat_wxyz: Quat

    def pose(self) -> Pose:
        """The pose; a quaternion that is already unit with w >= 0 is kept exactly as written."""
        pose = Pose(self.xyz, self.quat_wxyz)
        if abs(float(np.linalg.norm(self.quat_wxyz)) - 1.0) <= 1e-12 and self.quat_wxyz[0] >= 0:
            object.__setattr__(pose, "quat", self.quat_wxyz)  # renormalising would move a bit
        return pose


class OnDoc(_Doc):
    on: Text
    at: PoseDoc


class HeldDoc(_Doc):
    held_by: Text
    grasp: PoseDoc


class MissingDoc(_Doc):
    missing_from: Text
    at: PoseDoc


def _location_kind(value: Any) -> str | None:
    if isinstance(value, dict):
        for key, kind in (("held_by", "HeldDoc"), ("missing_from", "MissingDoc"), ("on", "OnDoc")):
            if value.get(key) is not None:
                return kind
    return None


LocationDoc = Annotated[
    Annotated[OnDoc, Tag("OnDoc")]
    | Annotated[HeldDoc, Tag("HeldDoc")]
    | Annotated[MissingDoc, Tag("MissingDoc")],
    Discriminator(
        _location_kind,
        custom_error_type="expected",
        custom_error_message='{"on": surface, "at": pose}, {"held_by": robot, "grasp": pose}'
        ' or {"missing_from": surface, "at": pose}',
    ),
]


class StationDoc(_Doc):
    id: Text
    label: Text
    pose: PoseDoc


class CapabilitiesDoc(_Doc):
    may_drive_holding: Flag
    has_platform: Flag
    base_kind: Annotated[BaseKind, expected_as("one of 'holonomic', 'differential'")]


class RobotDoc(_Doc):
    id: Text
    label: Text
    model: Text
    capabilities: CapabilitiesDoc
    pose: PoseDoc
    station: Text | None = None
    tool: PoseDoc | None = None


class SurfaceDoc(_Doc):
    id: Text
    label: Text
    kind: Text
    size: Size2
    height: Annotated[float, Strict(), Field(ge=0, allow_inf_nan=False)]
    origin: PoseDoc
    station: Text | None = None
    carried_by: Text | None = None


class ObstacleDoc(_Doc):
    id: Text
    label: Text
    size: Size3
    pose: PoseDoc


class ObjectDoc(_Doc):
    id: Text
    label: Text
    kind: Text
    size: Size3
    mass: Positive
    location: LocationDoc


class WorldDoc(_Doc):
    format: Literal["skillplan-world"]
    version: Literal[1]
    name: Text
    floor: Size2
    stations: list[StationDoc]
    robots: list[RobotDoc]
    surfaces: list[SurfaceDoc]
    obstacles: list[ObstacleDoc]
    objects: list[ObjectDoc]


def location(doc: OnDoc | HeldDoc | MissingDoc) -> Location:
    if isinstance(doc, HeldDoc):
        return InGripper(doc.held_by, doc.grasp.pose())
    if isinstance(doc, MissingDoc):
        return Missing(doc.missing_from, doc.at.pose())
    return OnSurface(doc.on, doc.at.pose())


def station(d: StationDoc) -> Station:
    return Station(d.id, d.label, d.pose.pose())


def robot(d: RobotDoc) -> Robot:
    c = d.capabilities
    caps = Capabilities(c.may_drive_holding, c.has_platform, c.base_kind)
    tool = None if d.tool is None else d.tool.pose()
    return Robot(d.id, d.label, d.model, caps, d.pose.pose(), d.station, tool)


def surface(d: SurfaceDoc) -> Surface:
    return Surface(
        d.id, d.label, d.kind, d.size, d.height, d.origin.pose(), d.station, d.carried_by
    )


def obstacle(d: ObstacleDoc) -> Obstacle:
    return Obstacle(d.id, d.label, d.size, d.pose.pose())


def world_object(d: ObjectDoc) -> WorldObject:
    return WorldObject(d.id, d.label, d.kind, d.size, d.mass, location(d.location))
