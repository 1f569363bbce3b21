"""pick (paper Table I) on the symbolic backend: conditions are checked and reported by name."""

from __future__ import annotations

from skill_helpers import symbolic_ctx

from domain.world.pose import Pose
from skills.library import get_skill
from skills.results import Outcome
from skills.task_api import drive_to_station, task_session

PICK = get_skill("pick")


def _at_warehouse(session):
    ctx = symbolic_ctx(session)
    with task_session(ctx):
        drive_to_station("warehouse")
    return ctx


def test_succeeds_and_every_declared_effect_holds(rotor):
    ctx = _at_warehouse(rotor)
    result = PICK.run(ctx, PICK.bind(ctx, object="box1"))
    assert result.ok, result.describe()
    assert all(c.ok for c in result.postconditions)
    assert ctx.world.held_by("little_helper").id == "box1"
    names = {c.name for c in result.postconditions}
    assert {"object in gripper", "object not at previous location"} <= names


def test_fails_with_gripper_not_empty(rotor):
    ctx = _at_warehouse(rotor)
    assert PICK.run(ctx, PICK.bind(ctx, object="box1")).ok
    result = PICK.run(ctx, PICK.bind(ctx, object="box2"))
    assert result.outcome is Outcome.PRECONDITION_FAILED
    assert [c.name for c in result.failed_conditions] == ["gripper empty"]


def test_fails_when_robot_is_not_at_the_objects_station(rotor):
    ctx = symbolic_ctx(rotor)
    result = PICK.run(ctx, PICK.bind(ctx, object="box1"))
    assert result.outcome is Outcome.PRECONDITION_FAILED
    failed = {c.name for c in result.failed_conditions}
    assert "robot at the object's station" in failed
    assert "object within reach" in failed


def test_object_out_of_reach_is_reported_by_name(rotor):
    ctx = _at_warehouse(rotor)
    # the far corner of the 1.2 x 0.8 m warehouse table is out of the arm's reach
    for world in (ctx.world, ctx.backend.truth):
        world.put_on("box1", "warehouse_table", Pose((1.15, 0.78, 0.05)))
    result = PICK.run(ctx, PICK.bind(ctx, object="box1"))
    assert result.outcome is Outcome.PRECONDITION_FAILED
    assert [c.name for c in result.failed_conditions] == ["object within reach"]
    assert "out of the arm's reach" in result.failed_conditions[0].detail


def test_picks_from_the_robots_own_platform_without_a_station(rotor):
    ctx = symbolic_ctx(rotor)
    for world in (ctx.world, ctx.backend.truth):
        world.put_on_at("box1", "platform", 0.3, 0.55, 0.0)
    call = PICK.bind(ctx, object="box1")
    assert call.schema == "pick_from_platform"
    assert PICK.run(ctx, call).ok


def test_a_view_in_part_is_doubted_where_it_disagrees_with_the_belief():
    # 6 robots seed 4: a view in part 6 cm off; seed 7: one turned 36 deg (both empty grasps)
    import math

    from domain.world.entities import OnSurface
    from domain.world.model import World
    from planner.execution.session import open_session
    from skills.primitives import SQUARE_M, Detection, doubted

    session = open_session("factory_trio")
    world: World = session.world
    obj = next(o for o in world.objects.values() if isinstance(o.location, OnSurface))
    here = world.object_pose(obj.id)
    square = abs(obj.size[0] - obj.size[1]) < SQUARE_M

    def view(
        dx: float = 0.0, turn_deg: float = 0.0, partial: bool = True, by_self: bool = False
    ) -> Detection:
        x, y, z = here.t
        pose = Pose.from_xyz_yaw(x + dx, y, z, here.yaw + math.radians(turn_deg))
        return Detection(obj.id, pose, "s", partial, by_self)

    assert doubted(world, view(dx=0.06))
    assert doubted(world, view(turn_deg=36.0))
    assert not doubted(world, view(dx=0.01, turn_deg=5.0))  # agrees: taken as it is
    assert not doubted(world, view(turn_deg=180.0))  # a box turned half a turn looks the same
    assert doubted(world, view(turn_deg=90.0)) is not square
    assert not doubted(world, view(dx=0.06, partial=False))  # a whole view is taken
    # behind the robot's own arm (which moves away: then the view is whole), doubted at half
    # the room the open fingers leave beside the object (4 robots seed 19: 10 mm off, 9.5 mm
    # of room, an empty grasp); with room to spare it is taken (6 robots seed 2: 6-10 mm off on
    # a Little Helper's platform, 21-30 mm of room, each look again 3-5 s)
    assert doubted(world, view(dx=0.01, by_self=True), clearance_m=0.0095)
    assert not doubted(world, view(dx=0.01, by_self=True), clearance_m=0.0215)
    assert not doubted(world, view(dx=0.01, by_self=False), clearance_m=0.0095)
    assert doubted(world, view(dx=0.06, by_self=True), clearance_m=0.05)  # never past DOUBT_M
