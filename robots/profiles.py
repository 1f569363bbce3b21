"""Robot profiles: everything the skills and the simulation need to know about a robot model.

Pure data: this module must not import mujoco (the planner imports it for symbolic runs). Names
of joints, actuators, sites, cameras and sensors are those of the MJCF files in robots/models/;
in a scene they carry the robot id as a prefix (``little_helper/lwr_j1``).

Gripper convention (both robots): the two finger joints are slides measured from the gripper's
centre line to the inner face of each pad, so the fingertip gap is ``width = q_left + q_right``
and each joint sits at ``width / 2``. The actuator named ``gripper`` drives the tendon whose
length is that gap: its ctrl is the target gap [m] and its forcerange the grip force [N].

Arm actuators: per joint a position servo (``arm_actuators``, ctrl = target angle [rad]) and a
velocity servo (``arm_velocity_actuators``, ctrl = desired joint velocity [rad/s] as a
feed-forward; 0 holds still with pure damping). The sum is clamped to the joint's effort limit.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType

from domain.errors import BadInputError
from domain.world.entities import ArmReach, Capabilities, Payload, Platform, RobotModel
from domain.world.pose import Pose
from skills.durations import SkillDurations
from skills.profile import RobotProfile

MODELS_DIR = Path(__file__).parent / "models"
G = 9.81  # [m/s^2]
FINGER_PAD_FRICTION = 1.5  # sliding friction of both models' fingertip pads (models/*.xml)
GRIP_SAFETY = 2.0  # modelling choice: hold twice the weight (accelerations, off-centre grasps)

Posture = Mapping[str, float]


@dataclass(frozen=True)
class GripperSpec:
    """A parallel gripper: gap limits [m], grip force limits [N], finger speed [m/s]."""

    min_width: float
    max_width: float
    min_force: float
    max_force: float
    max_speed: float

    @staticmethod
    def width_from_joints(q_left: float, q_right: float) -> float:
        """Fingertip gap [m] from the two finger joint positions [m]."""
        return q_left + q_right

    @staticmethod
    def joint_from_width(width: float) -> float:
        """Each finger joint's position [m] for a fingertip gap ``width`` [m]."""
        return width / 2.0

    def clamp_width(self, width: float) -> float:
        """``width`` [m] clamped to the gripper's range."""
        return min(self.max_width, max(self.min_width, width))


@dataclass(frozen=True)
class BaseLimits:
    """Base speed caps: forward and sideways [m/s], yaw rate [rad/s], accelerations
    [m/s^2, rad/s^2]. A differential base has ``sideways == 0``."""

    forward: float
    sideways: float
    yaw_rate: float
    accel: float
    yaw_accel: float


MEASURED_BY = (
    "skillplan bench fleet --backend sim --robots 2 --seeds 16 --first-seed 100; "
    "--robots 4 --seeds 8 --first-seed 100 (the duration figures table, pooled)"
)


@dataclass(frozen=True)
class DepthSensor:
    """A structured-light depth camera (Kinect class; both robots' perception cameras).

    width x height [px] (the MJCF camera's ``fovy`` gives the focal length); near .. far: the
    measuring range [m]; sigma_k: depth noise coefficient [1/m], the standard deviation of a depth
    being ``sigma_k * z**2`` (Khoshelham and Elberink 2012: about 1.5 mm at 1 m, 4 cm at 5 m);
    grazing_start .. grazing_end [deg]: angles between the viewing ray and the surface normal
    over which a pixel's dropout probability rises from 0 to 1 (the projected pattern is lost).
    """

    width: int = 640
    height: int = 480
    near: float = 0.4  # modelling choice: Kinect v1 near mode
    far: float = 5.0
    sigma_k: float = 1.6e-3
    grazing_start: float = 70.0
    grazing_end: float = 85.0


KINECT = DepthSensor()
# the wrist cameras (modelling choice): a short-range stereo depth camera (RealSense D405 class:
# 7 cm minimum range, sub-millimetre error at 15 cm), for the close look after a place, when the
# arm hides the object from the head or mast camera
CLOSE_RANGE = DepthSensor(width=320, height=240, near=0.07, far=1.0, sigma_k=4e-3)


@dataclass(frozen=True)
class SimProfile:
    """A robot model for the simulation: the skill-facing profile plus MJCF names and data.

    footprint: (length, width) [m] of the base, centred on the base frame.
    postures: named joint configurations ``{"home": {...}, "transport": {...}}`` [rad or m],
    over arm joints and, for the PR2, torso and head joints.
    arm_velocity_limits / arm_effort_limits: per arm joint [rad/s] / [N m].
    """

    skill: RobotProfile
    mjcf: str
    footprint: tuple[float, float]
    base_limits: BaseLimits
    gripper: GripperSpec
    base_joints: tuple[str, str, str]
    base_actuators: tuple[str, str, str]
    arm_joints: tuple[str, ...]
    arm_actuators: tuple[str, ...]
    arm_velocity_actuators: tuple[str, ...]
    arm_velocity_limits: tuple[float, ...]
    arm_effort_limits: tuple[float, ...]
    gripper_joints: tuple[str, str]
    gripper_actuator: str
    extra_joints: tuple[str, ...]
    extra_actuators: tuple[str, ...]
    base_body: str
    arm_root_body: str
    gripper_body: str
    tool_site: str
    ft_site: str
    ft_force_sensor: str
    ft_torque_sensor: str
    camera: str
    wrist_camera: str
    postures: Mapping[str, Posture] = field(default_factory=dict)
    depth_sensor: DepthSensor = KINECT
    wrist_sensor: DepthSensor = CLOSE_RANGE

    @property
    def name(self) -> str:
        return self.skill.model.name

    @property
    def durations(self) -> SkillDurations:
        """The robot's measured skill durations (on its skill-facing profile)."""
        return self.skill.durations

    @property
    def mjcf_path(self) -> Path:
        """Absolute path of the robot's MJCF file."""
        return MODELS_DIR / self.mjcf

    @property
    def footprint_radius(self) -> float:
        """Circumscribed radius [m] of the footprint (what turning in place sweeps)."""
        return math.hypot(self.footprint[0], self.footprint[1]) / 2.0

    @property
    def holonomic(self) -> bool:
        return self.skill.model.capabilities.base_kind == "holonomic"

    def posture(self, name: str) -> Posture:
        """The named joint configuration; raises BadInputError for an unknown name."""
        if name not in self.postures:
            raise BadInputError(
                f"robot {self.name!r} has no posture {name!r}. Known: {', '.join(self.postures)}"
            )
        return self.postures[name]

    def arm_posture(self, name: str) -> tuple[float, ...]:
        """The named posture's arm joint values [rad], in ``arm_joints`` order."""
        p = self.posture(name)
        return tuple(p[j] for j in self.arm_joints)


def _frozen(postures: dict[str, dict[str, float]]) -> Mapping[str, Posture]:
    return MappingProxyType({k: MappingProxyType(v) for k, v in postures.items()})


# PR2 ---------------------------------------------------------------------------------------------
_PR2_ARM = (
    "r_shoulder_pan_joint",
    "r_shoulder_lift_joint",
    "r_upper_arm_roll_joint",
    "r_elbow_flex_joint",
    "r_forearm_roll_joint",
    "r_wrist_flex_joint",
    "r_wrist_roll_joint",
)
_PR2_ACT = tuple(j.removesuffix("_joint") for j in _PR2_ARM)
_PR2_HEAD = {"torso_lift_joint": 0.0, "head_pan_joint": 0.0, "head_tilt_joint": 0.75}
# home: arm raised to the right side, out of the head camera's view (elbow 0.33 m beside the base)
_PR2_HOME = (-1.2, 0.0, 0.0, -1.9, 0.0, -1.0, 0.0)
# transport: gripper pointing down above the front of the base (tool at about (0.19, 0, 1.0)
# in the base frame), so a held box is carried upright inside the footprint
_PR2_TRANSPORT = (-0.035, -0.457, -0.6, -1.777, -0.56, -2.005, 0.0)

# top-down grasps (tool z down) solved by IK straight ahead: 0.29 .. 0.79 m at z = 0.8,
# 0.40 .. 0.83 m at z = 0.65 (fully stretched: 0.1 + 0.4 + 0.321 + 0.18 = 1.001)
_PR2_REACH = ArmReach(
    arm_mount=Pose((-0.05, -0.188, 0.790675)),  # shoulder pan axis, torso down
    shoulder_height=0.790675,
    reach_min=0.32,
    reach_max=0.78,
    footprint=(0.65, 0.65),
)


def grip_kg(force: float) -> float:
    """The mass [kg] two fingertips pressing with ``force`` [N] hold by friction: 2 mu F / g,
    with the fingertip pads' friction (``FINGER_PAD_FRICTION``; MuJoCo takes the larger of two
    touching geoms' coefficients, so any object's is at least this) and a safety factor
    ``GRIP_SAFETY`` for accelerations and off-centre grasps."""
    return 2.0 * FINGER_PAD_FRICTION * force / G / GRIP_SAFETY


_PR2_GRIP_N = 25.0  # the pick's grip force [N] (robot-facts: software defaults 10-25 N)

PR2_MODEL = RobotModel(
    name="pr2",
    label="PR2",
    capabilities=Capabilities(may_drive_holding=True, has_platform=False, base_kind="holonomic"),
    # the base frame is the centre of the 0.65 x 0.65 base: front edge at the station point
    base_in_station=Pose((-0.325, 0.0, 0.0)),
    reach=_PR2_REACH,
    payload=Payload(
        arm_kg=1.8,
        grip_kg=grip_kg(_PR2_GRIP_N),
        source="PR2 specification (Willow Garage): payload 1.8 kg per arm; robot-facts.md",
    ),
)

PR2 = SimProfile(
    skill=RobotProfile(
        model=PR2_MODEL,
        arm_mount=_PR2_REACH.arm_mount,
        shoulder_height=_PR2_REACH.shoulder_height,
        reach_min=_PR2_REACH.reach_min,
        reach_max=_PR2_REACH.reach_max,
        gripper_max_width=0.09,
        finger_length=0.08,
        grip_force=_PR2_GRIP_N,
        turn_radius=0.56,  # the elbow, 0.1 m beyond the footprint's corners (tests/robots)
        # The means over 24 generated floors no bench table has (`skillplan bench fleet
        # --backend sim --robots 2 --seeds 16 --first-seed 100` and `--robots 4 --seeds 8
        # --first-seed 100`: its duration figures table, pooled; on a67847a): pick 8.34 s, place
        # 8.70 s (37 calls each); drive extra over the route estimate 5.74 s from a station (37;
        # the arm's fold holding the part, each segment of its path timed from rest to rest),
        # 2.74 s from the start (32). Means, not medians: a plan adds the durations along each
        # robot's chain, and the figures are skewed (medians 7.63, 8.90, 4.79 and 1.85 s; the
        # medians before, of the bundled scenarios and of the floors of seeds 0-5, had 4 and
        # 6 robots' floors run 9% over their plans on average). leave_s: 9.4 s from assembly on
        # factory_trio's bundled goal, 9.7 s on factory_small's (bench makespan --backend sim
        # --bundled-only), 1 m from the dock.
        durations=SkillDurations(8.35, 8.7, 5.75, MEASURED_BY, leave_s=9.5, start_extra_s=2.75),
    ),
    mjcf="pr2.xml",
    footprint=_PR2_REACH.footprint,
    base_limits=BaseLimits(forward=0.55, sideways=0.1, yaw_rate=1.0, accel=0.5, yaw_accel=1.5),
    gripper=GripperSpec(
        min_width=0.0, max_width=0.09, min_force=1.0, max_force=50.0, max_speed=0.2
    ),
    base_joints=("base_x", "base_y", "base_yaw"),
    base_actuators=("base_x", "base_y", "base_yaw"),
    arm_joints=_PR2_ARM,
    arm_actuators=_PR2_ACT,
    arm_velocity_actuators=tuple(f"{a}_vel" for a in _PR2_ACT),
    arm_velocity_limits=(2.088, 2.082, 3.27, 3.3, 3.6, 3.078, 3.6),
    arm_effort_limits=(30.0, 30.0, 30.0, 30.0, 30.0, 10.0, 10.0),
    gripper_joints=("r_gripper_l_finger_joint", "r_gripper_r_finger_joint"),
    gripper_actuator="gripper",
    extra_joints=("torso_lift_joint", "head_pan_joint", "head_tilt_joint"),
    extra_actuators=("torso_lift", "head_pan", "head_tilt"),
    base_body="base",
    arm_root_body="r_shoulder_pan_link",
    gripper_body="r_gripper_palm_link",
    tool_site="r_tool",
    ft_site="r_ft_site",
    ft_force_sensor="r_ft_force",
    ft_torque_sensor="r_ft_torque",
    camera="head_camera",
    wrist_camera="r_wrist_camera",
    postures=_frozen(
        {
            "home": {**dict(zip(_PR2_ARM, _PR2_HOME, strict=True)), **_PR2_HEAD},
            "transport": {**dict(zip(_PR2_ARM, _PR2_TRANSPORT, strict=True)), **_PR2_HEAD},
        }
    ),
)

# Little Helper -------------------------------------------------------------------------------------
_LH_ARM = tuple(f"lwr_j{i}" for i in range(1, 8))
# home: folded, tool pointing down at about (0.46, 0.28, 1.09) in the base frame, turned to the
# left so that the mast camera (right side) sees the table in front
_LH_HOME = (1.2, 0.2, 0.0, 1.6, 0.0, -1.74, 0.0)
# transport: folded over the front half of the deck (tool at about (0.53, 0, 1.02), pointing
# down), clear of the platform
_LH_TRANSPORT = (0.0, 0.55, 0.0, 2.0, 0.0, -1.69, 0.0)
LH_DECK_HEIGHT = 0.55  # deck top above the floor [m] (robot-facts: about 0.55)

# top-down grasps (tool z down) solved by IK straight ahead: 0.37 .. 0.77 m at z = 0.8,
# 0.45 .. 0.82 m at z = 0.65 (fully stretched: 0.4 + 0.39 + 0.078 + 0.155 = 1.023)
_LH_REACH = ArmReach(
    arm_mount=Pose((0.35, 0.0, LH_DECK_HEIGHT)),  # J1 axis on the deck (modelling choice)
    shoulder_height=LH_DECK_HEIGHT + 0.3105,  # J2 axis
    reach_min=0.40,
    reach_max=0.76,
    footprint=(1.2, 0.72),
)

_LH_GRIP_N = 40.0  # the pick's grip force [N] (WSG-50: 5 .. 80 N)

LITTLE_HELPER_MODEL = RobotModel(
    name="little_helper",
    label="Little Helper",
    capabilities=Capabilities(may_drive_holding=False, has_platform=True, base_kind="differential"),
    # base frame at the centre of the 1.2 x 0.72 footprint: front edge at the station point
    base_in_station=Pose((-0.6, 0.0, 0.0)),
    # the free rear half of the deck (modelling choice): corner at the rear right, x forward,
    # 0.6 x 0.7 m, so that (0.30, 0.55) of its frame lies on it
    platform=Platform(size=(0.6, 0.7), origin=Pose((-0.6, -0.35, LH_DECK_HEIGHT))),
    reach=_LH_REACH,
    payload=Payload(
        arm_kg=7.0 - 1.2,
        grip_kg=grip_kg(_LH_GRIP_N),
        source="KUKA LWR 4+ datasheet: payload 7 kg, less the 1.2 kg Schunk WSG-50 gripper "
        "(WSG-50 datasheet); robot-facts.md",
    ),
)

LITTLE_HELPER = SimProfile(
    skill=RobotProfile(
        model=LITTLE_HELPER_MODEL,
        arm_mount=_LH_REACH.arm_mount,
        shoulder_height=_LH_REACH.shoulder_height,
        reach_min=_LH_REACH.reach_min,
        reach_max=_LH_REACH.reach_max,
        gripper_max_width=0.11,
        finger_length=0.078,
        grip_force=_LH_GRIP_N,
        turn_radius=0.70,  # the footprint's corners: the folded arm stays inside (tests/robots)
        # The means over the same 24 generated floors as the PR2's (27 calls each): pick 7.04 s
        # from a table, 8.75 s from its platform (the arm reaches back over the base); place
        # 11.32 s onto a table, 10.18 s onto its platform; drive extra over the route estimate
        # 4.95 s from a station (the arm's fold), 1.66 s from the start. leave_s: 9.2 / 9.4 s
        # from warehouse and press on factory_trio's bundled goal (bench makespan --backend sim
        # --bundled-only), 1 m from the dock.
        durations=SkillDurations(
            7.05,
            11.3,
            4.95,
            MEASURED_BY,
            leave_s=9.3,
            start_extra_s=1.65,
            pick_platform_s=8.75,
            place_platform_s=10.2,
        ),
    ),
    mjcf="little_helper.xml",
    footprint=_LH_REACH.footprint,
    base_limits=BaseLimits(forward=1.0, sideways=0.0, yaw_rate=1.0, accel=0.6, yaw_accel=1.5),
    gripper=GripperSpec(
        min_width=0.0054, max_width=0.11, min_force=5.0, max_force=80.0, max_speed=0.42
    ),
    base_joints=("base_x", "base_y", "base_yaw"),
    base_actuators=("base_x", "base_y", "base_yaw"),
    arm_joints=_LH_ARM,
    arm_actuators=_LH_ARM,
    arm_velocity_actuators=tuple(f"{a}_vel" for a in _LH_ARM),
    arm_velocity_limits=(1.92, 1.92, 2.234, 2.234, 3.56, 3.211, 3.211),
    arm_effort_limits=(176.0, 176.0, 100.0, 100.0, 100.0, 38.0, 38.0),
    gripper_joints=("wsg_left_joint", "wsg_right_joint"),
    gripper_actuator="gripper",
    extra_joints=(),
    extra_actuators=(),
    base_body="base",
    arm_root_body="lwr_link1",
    gripper_body="wsg_link",
    tool_site="tool",
    ft_site="ft_site",
    ft_force_sensor="ft_force",
    ft_torque_sensor="ft_torque",
    camera="mast_camera",
    wrist_camera="wrist_camera",
    postures=_frozen(
        {
            "home": dict(zip(_LH_ARM, _LH_HOME, strict=True)),
            "transport": dict(zip(_LH_ARM, _LH_TRANSPORT, strict=True)),
        }
    ),
)

PROFILES: dict[str, SimProfile] = {"pr2": PR2, "little_helper": LITTLE_HELPER}

MODELS: dict[str, RobotModel] = {name: p.skill.model for name, p in PROFILES.items()}
"""Hardware-free robot models by name, for ``scenarios.loader.load_world``."""


def get_profile(name: str) -> SimProfile:
    """The profile of robot model ``name``; raises BadInputError listing the known models."""
    if name not in PROFILES:
        raise BadInputError(
            f"unknown robot model {name!r}. Known models: {', '.join(sorted(PROFILES))}"
        )
    return PROFILES[name]
