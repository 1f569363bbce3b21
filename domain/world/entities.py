"""The things a world is made of: stations, surfaces, objects and robots.

Entities are frozen values; the :class:`~domain.world.model.World` holds them and keeps their relations
consistent. Frames follow DESIGN.md: a surface's frame sits at one corner of its top face, x along
its length, y along its width, z up.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

from domain.world.pose import Pose

BaseKind = Literal["holonomic", "differential"]


@dataclass(frozen=True)
class Capabilities:
    """What a robot can do, as the planner sees it (hardware-free).

    may_drive_holding: the robot may drive with an object in its gripper (arm tucked).
    has_platform: the robot carries a surface of its own on its deck.
    base_kind: holonomic (may move sideways) or differential (never moves sideways).
    """

    may_drive_holding: bool
    has_platform: bool
    base_kind: BaseKind

    @property
    def tag(self) -> str:
        """A short name of this capability set, used to name domain variants."""
        return "drive_holding" if self.may_drive_holding else "drive_empty"


@dataclass(frozen=True)
class Platform:
    """A carrying surface on a robot's deck: ``size`` (length, width) [m] and its corner frame
    in the robot's base frame (z at the deck top)."""

    size: tuple[float, float]
    origin: Pose


@dataclass(frozen=True)
class ArmReach:
    """Where a robot model's arm reaches, hardware-free, for checks at load and before planning.

    arm_mount: the arm's first axis in the base frame; shoulder_height: the shoulder point above
    the floor [m]; reach_min / reach_max: usable distance [m] from the shoulder point to a tool
    target; footprint: (length, width) [m] of the base, centred on the base frame.
    """

    arm_mount: Pose
    shoulder_height: float
    reach_min: float
    reach_max: float
    footprint: tuple[float, float]

    def shoulder(self, base: Pose) -> tuple[float, float, float]:
        """World position [m] of the shoulder point for a base pose."""
        p = (base @ self.arm_mount).t
        return float(p[0]), float(p[1]), self.shoulder_height


@dataclass(frozen=True)
class Payload:
    """The most a robot model lifts [kg], and why: the arm's rated payload (what it carries
    beyond its own gripper, from the datasheet named in ``source``) and what the grasp holds by
    friction (two fingers pressing with the skill's grip force, ``grip_kg``).
    """

    arm_kg: float
    grip_kg: float
    source: str

    @property
    def limit_kg(self) -> float:
        """The lighter of the two limits [kg]."""
        return min(self.arm_kg, self.grip_kg)

    def why(self, mass: float) -> str:
        """Why an object of ``mass`` [kg] is too heavy, e.g. "25.0 kg, over the 1.8 kg arm
        payload"."""
        which = "arm payload" if self.arm_kg <= self.grip_kg else "grasp's friction limit"
        return f"{mass:.1f} kg, over the {self.limit_kg:.1f} kg {which}"


@dataclass(frozen=True)
class RobotModel:
    """The hardware-free description of a robot model that worlds and plans need.

    base_in_station: the base frame in a station's frame. A station pose marks where a robot's
    front edge centre stands, facing the work surface; each model docks its base behind it.
    """

    name: str
    label: str
    capabilities: Capabilities
    base_in_station: Pose
    platform: Platform | None = None
    reach: ArmReach | None = None  # the arm's reach and the base footprint, when known
    payload: Payload | None = None  # the most it lifts, when known

    def lifts(self, mass: float) -> bool:
        """Whether an object of ``mass`` [kg] is within the model's payload (True if unknown)."""
        return self.payload is None or mass <= self.payload.limit_kg

    def base_at(self, station: Pose) -> Pose:
        """The base pose this model docks to at a station whose pose is ``station``."""
        return station @ self.base_in_station


@dataclass(frozen=True)
class Station:
    """A named base pose on the floor map: where a robot stands to work [m, rad]."""

    id: str
    label: str
    pose: Pose


@dataclass(frozen=True)
class Obstacle:
    """A fixed thing on the floor that no one works at (a machine, a pillar): a box of ``size``
    (x, y, z) [m] whose ``pose`` is its bottom-centre frame on the floor."""

    id: str
    label: str
    size: tuple[float, float, float]
    pose: Pose


@dataclass(frozen=True)
class Surface:
    """A flat top on which objects rest.

    size: (length along x, width along y) [m]; height: top-face height above its parent [m].
    origin: the corner frame of the top face in the world, or in the carrying robot's base
    frame when ``carried_by`` is set. station: the station it is worked from (None if carried).
    """

    id: str
    label: str
    kind: str
    size: tuple[float, float]
    height: float
    origin: Pose
    station: str | None = None
    carried_by: str | None = None

    def contains(self, x: float, y: float, margin: float = 0.0) -> bool:
        """Whether the point (x, y) [m] of the surface frame lies on the top, ``margin`` inside."""
        return margin <= x <= self.size[0] - margin and margin <= y <= self.size[1] - margin


@dataclass(frozen=True)
class OnSurface:
    """An object resting on a surface; ``local`` is the object's centre frame in the surface frame."""

    surface: str
    local: Pose


@dataclass(frozen=True)
class InGripper:
    """An object held by a robot; ``grasp`` is the object's centre frame in the robot's tool frame."""

    robot: str
    grasp: Pose


@dataclass(frozen=True)
class Missing:
    """An object not seen where it was last known: ``surface`` and ``local`` say where that was.
    Planners treat it as nowhere; a search (scanning other stations) may find it again."""

    surface: str
    local: Pose


Location = OnSurface | InGripper | Missing


@dataclass(frozen=True)
class WorldObject:
    """A movable object: box-shaped, ``size`` (x, y, z) [m], ``mass`` [kg]."""

    id: str
    label: str
    kind: str
    size: tuple[float, float, float]
    mass: float
    location: Location

    @property
    def names(self) -> tuple[str, ...]:
        """The ways an operator may name it: id, label and kind."""
        return (self.id, self.label, self.kind)


@dataclass(frozen=True)
class Robot:
    """A mobile manipulator: ``model`` names its robot profile (e.g. ``little_helper``, ``pr2``).

    pose: base pose in the world; station: the station it stands at, or None when elsewhere.
    tool: the tool (grasp) frame in the world, as last sensed; None when unknown.
    """

    id: str
    label: str
    model: str
    capabilities: Capabilities
    pose: Pose
    station: str | None = None
    tool: Pose | None = field(default=None, compare=False)
