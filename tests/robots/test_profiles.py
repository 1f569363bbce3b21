"""Robot profiles: pure data, consistent with the MJCF models and the hardware facts."""

from __future__ import annotations

import math
import subprocess
import sys

import pytest

from domain.errors import BadInputError
from robots.profiles import LITTLE_HELPER, PR2, PROFILES, get_profile


def test_known_profiles_are_pr2_and_little_helper() -> None:
    assert set(PROFILES) == {"pr2", "little_helper"}
    assert get_profile("pr2") is PR2


def test_unknown_profile_lists_the_known_names() -> None:
    with pytest.raises(BadInputError, match="little_helper, pr2"):
        get_profile("r2d2")


def test_profiles_do_not_import_mujoco() -> None:
    code = "import sys, robots.profiles; sys.exit('mujoco' in sys.modules)"
    assert subprocess.run([sys.executable, "-c", code], check=False).returncode == 0


def test_capabilities_differ_as_on_the_real_robots() -> None:
    lh, pr2 = LITTLE_HELPER.skill.model.capabilities, PR2.skill.model.capabilities
    assert (lh.may_drive_holding, lh.has_platform, lh.base_kind) == (False, True, "differential")
    assert (pr2.may_drive_holding, pr2.has_platform, pr2.base_kind) == (True, False, "holonomic")
    assert LITTLE_HELPER.base_limits.sideways == 0.0
    assert (PR2.base_limits.forward, PR2.base_limits.sideways, PR2.base_limits.yaw_rate) == (
        0.55,
        0.1,
        1.0,
    )


def test_platform_holds_the_rotor_cap_place_point() -> None:
    platform = LITTLE_HELPER.skill.model.platform
    assert platform is not None
    assert platform.size[0] >= 0.6 and platform.size[1] >= 0.7
    x, y = 0.30, 0.55
    assert 0 <= x <= platform.size[0] and 0 <= y <= platform.size[1]
    corner = platform.origin.t
    far = platform.origin.apply((*platform.size, 0.0))
    half = (LITTLE_HELPER.footprint[0] / 2, LITTLE_HELPER.footprint[1] / 2)
    assert abs(corner[0]) <= half[0] + 1e-9 and abs(far[0]) <= half[0] + 1e-9
    assert abs(corner[1]) <= half[1] + 1e-9 and abs(far[1]) <= half[1] + 1e-9
    assert far[0] <= LITTLE_HELPER.skill.arm_mount.position[0] - 0.07  # clear of the arm base


@pytest.mark.parametrize("profile", [PR2, LITTLE_HELPER], ids=["pr2", "little_helper"])
def test_docking_puts_the_front_edge_at_the_station(profile) -> None:
    offset = profile.skill.model.base_in_station.position
    assert offset[0] == pytest.approx(-profile.footprint[0] / 2)
    assert offset[1] == 0.0


@pytest.mark.parametrize("profile", [PR2, LITTLE_HELPER], ids=["pr2", "little_helper"])
def test_gripper_width_maps_to_two_symmetric_joints(profile) -> None:
    g = profile.gripper
    q = g.joint_from_width(0.07)
    assert g.width_from_joints(q, q) == pytest.approx(0.07)
    assert g.clamp_width(1.0) == g.max_width and g.clamp_width(-1.0) == g.min_width
    assert g.max_width == profile.skill.gripper_max_width


@pytest.mark.parametrize("profile", [PR2, LITTLE_HELPER], ids=["pr2", "little_helper"])
def test_postures_name_every_arm_joint(profile) -> None:
    for name in ("home", "transport"):
        assert len(profile.arm_posture(name)) == len(profile.arm_joints) == 7
    with pytest.raises(BadInputError, match="home"):
        profile.posture("dance")


def test_footprint_radii() -> None:
    assert LITTLE_HELPER.footprint_radius == pytest.approx(math.hypot(1.2, 0.72) / 2)
    assert min(PR2.footprint) / 2 == pytest.approx(0.325)  # inscribed radius


@pytest.mark.sim
@pytest.mark.parametrize("profile", [PR2, LITTLE_HELPER], ids=["pr2", "little_helper"])
def test_turn_radius_is_what_the_base_sweeps_with_the_arm_in_transport(world, profile) -> None:
    from scene_probes import set_posture

    from robots.sim.base.navigation import sweep_radius
    from robots.sim.world.scene import build_scene

    scene = build_scene(world)
    rid = next(r for r in world.robots.values() if r.model == profile.name).id
    set_posture(scene, rid, "transport")
    assert sweep_radius(scene, rid) == pytest.approx(profile.skill.turn_radius, abs=0.01)
    assert profile.skill.turn_radius >= profile.footprint_radius - 0.01
