"""The scenario file format as pydantic models: validation with messages naming file, key, expected
and found, and the JSON Schema that editors validate scenario files with (`skillplan schema`)."""

from __future__ import annotations

from typing import Annotated, Any

from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    Strict,
    StringConstraints,
    ValidationError,
)
from pydantic.json_schema import GenerateJsonSchema, JsonSchemaValue
from pydantic_core import core_schema

from scenarios.errors import ScenarioError
from scenarios.validation import expected_as, first_problem

Text = Annotated[str, Strict(), StringConstraints(strip_whitespace=True, min_length=1)]
Number = Annotated[float, Strict(), Field(allow_inf_nan=False)]
Positive = Annotated[float, Strict(), Field(gt=0, allow_inf_nan=False)]


Pair = Annotated[tuple[Positive, Positive], expected_as("a list of 2 positive numbers")]
Size = Annotated[
    tuple[Positive, Positive, Positive],
    expected_as("a list of 3 positive numbers"),
    Field(description="x, y, z [m]"),
]
Pose2D = Annotated[
    tuple[Number, Number, Number],
    expected_as("a list of 3 numbers"),
    Field(description="x, y [m], yaw [deg]"),
]


class _Table(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class Head(_Table):
    name: Text | None = Field(default=None, description="default: the file name")
    description: str = Field(default="", description="one line for `skillplan scenarios`")
    floor: Pair | None = Field(default=None, description="floor size [m], origin at a corner")


class StationSpec(_Table):
    """Where a robot's front edge centre stands, facing its work."""

    id: Text
    label: Text | None = None
    pose: Pose2D


class SurfaceSpec(_Table):
    id: Text
    label: Text | None = None
    kind: Text = "table"
    size: Pair = Field(description="length (x), width (y) [m]")
    height: Positive = Field(description="top face [m]")
    origin: Pose2D = Field(description="the corner frame of the top face: x, y [m], yaw [deg]")
    station: Text = Field(description="the station it is worked from")


class ObstacleSpec(_Table):
    id: Text
    label: Text | None = None
    size: Size
    pose: Pose2D


class PlatformSpec(_Table):
    id: Text
    label: Text = "platform"


class RobotSpec(_Table):
    id: Text
    label: Text | None = None
    model: Text = Field(description="a robot model: little_helper or pr2")
    start: Pose2D | None = Field(default=None, description="the start pose, or give `station`")
    station: Text | None = Field(default=None, description="start docked at this station")
    platform: PlatformSpec | None = Field(
        default=None, description="for a robot model that carries one"
    )


class ObjectSpec(_Table):
    id: Text
    label: Text | None = None
    kind: Text = "box"
    size: Size
    mass: Positive = Field(description="[kg]")
    on: Text = Field(description="the surface it rests on")
    at: Pose2D = Field(description="x, y [m] in the surface frame, yaw [deg]")


class ScenarioFile(_Table):
    """A skillplan scenario (TOML): stations, surfaces, obstacles, robots and objects."""

    scenario: Head = Head()
    stations: list[StationSpec] = Field(min_length=1)
    robots: list[RobotSpec] = Field(min_length=1)
    surfaces: list[SurfaceSpec] = Field(min_length=1)
    obstacles: list[ObstacleSpec] = []
    objects: list[ObjectSpec] = []


def parse_scenario_file(data: dict[str, Any], source: str) -> ScenarioFile:
    """Validate parsed TOML; raises ScenarioError naming the file, key, expected and found."""
    try:
        return ScenarioFile.model_validate(data)
    except ValidationError as e:
        raise ScenarioError(f"{source}: {first_problem(e, ScenarioFile)}") from None


class _TomlJsonSchema(GenerateJsonSchema):
    """Draft 7, which editors' TOML validators (Taplo) read: a fixed-length list of one kind is
    ``items`` + ``minItems``/``maxItems`` (no 2020-12 ``prefixItems``); TOML has no null, so an
    optional key is one that may be left out."""

    schema_dialect = "http://json-schema.org/draft-07/schema#"

    def tuple_schema(self, schema: core_schema.TupleSchema) -> JsonSchemaValue:
        items = [self.generate_inner(s) for s in schema["items_schema"]]
        if not items or any(i != items[0] for i in items):
            return super().tuple_schema(schema)
        return {"type": "array", "items": items[0], "minItems": len(items), "maxItems": len(items)}

    def nullable_schema(self, schema: core_schema.NullableSchema) -> JsonSchemaValue:
        return self.generate_inner(schema["schema"])

    def default_schema(self, schema: core_schema.WithDefaultSchema) -> JsonSchemaValue:
        if schema.get("default", ...) is None:
            return self.generate_inner(schema["schema"])
        return super().default_schema(schema)


def scenario_json_schema() -> dict[str, Any]:
    """The JSON Schema (draft 7) of a scenario file, as its TOML parses."""
    schema = ScenarioFile.model_json_schema(schema_generator=_TomlJsonSchema)
    return {"$schema": _TomlJsonSchema.schema_dialect, **schema}
