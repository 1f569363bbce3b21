"""The driver's speed laws and their times: the times the route estimates add up."""

from __future__ import annotations

import math

import pytest

from robots.profiles import BaseLimits
from robots.sim.base import speed
from robots.sim.world.mjcf_world import TIMESTEP

LIM = BaseLimits(forward=1.0, sideways=0.0, yaw_rate=1.0, accel=0.5, yaw_accel=1.0)


def test_the_control_period_is_the_drivers() -> None:
    assert abs(speed.SUBSTEPS * TIMESTEP - speed.CONTROL_DT) < 1e-12


def test_a_long_leg_takes_about_the_trapezoid_with_the_gentler_braking() -> None:
    """Accelerating at the limit, cruising at the cap, braking at 80 % of the limit: the
    trapezoid's time plus the slower braking's extra (v / a) (1 / 0.8 - 1) / 2; the tail and the
    end tolerance change it by less than half a second."""
    t = speed.leg_time(10.0, speed.END_TOL, False, LIM)
    trapezoid = 10.0 / 1.0 + 1.0 / 0.5
    braking = (1.0 / 0.5) * (1.0 / speed.BRAKE - 1.0) / 2.0
    assert t == pytest.approx(trapezoid + braking, abs=0.5)


def test_the_docking_leg_creeps_in_more_slowly_than_a_leg_driven_through() -> None:
    assert speed.leg_time(0.4, speed.END_TOL_FINAL, True, LIM) > speed.leg_time(
        0.4, speed.END_TOL, False, LIM
    )


def test_a_longer_leg_or_turn_takes_longer() -> None:
    legs = [speed.leg_time(d, speed.END_TOL_STOP, False, LIM) for d in (0.5, 1.0, 2.0, 4.0)]
    turns = [speed.turn_time(a, speed.TURN_STOP, LIM) for a in (0.7, 1.5, math.pi)]
    assert legs == sorted(legs) and len(set(legs)) == len(legs)
    assert turns == sorted(turns) and len(set(turns)) == len(turns)


def test_a_half_turn_takes_at_least_the_yaw_cap_time() -> None:
    t = speed.turn_time(math.pi, speed.TURN_STOP, LIM)
    assert t > (math.pi - speed.TURN_STOP) / LIM.yaw_rate + LIM.yaw_rate / LIM.yaw_accel / 2.0


def test_within_the_tolerance_nothing_is_driven() -> None:
    assert speed.leg_time(0.01, speed.END_TOL, False, LIM) == 0.0
    assert speed.turn_time(0.1, speed.TURN_STOP, LIM) == 0.0
