"""Robots' skills taking turns on one clock: in the order of their ids, one tick each a round,
their ends reported with what they returned or raised, and the ones still waiting stopped."""

from __future__ import annotations

from collections.abc import Callable

import pytest

from robots.sim.world.lockstep import Lockstep, Stopped


def _skill(lock: Lockstep, robot: str, ticks: int, log: list[str]) -> Callable[[], str]:
    def run() -> str:
        for k in range(ticks):
            log.append(f"{robot}{k}")
            lock.tick(robot)
        return f"{robot} done"

    return run


def test_turns_in_id_order_one_tick_a_round() -> None:
    lock, log = Lockstep(), list[str]()
    lock.start("b", _skill(lock, "b", 2, log))
    lock.start("a", _skill(lock, "a", 3, log))
    ends = []
    while lock.robots:
        log.append("step")
        ends.extend(lock.round())
    assert log == ["step", "a0", "b0", "step", "a1", "b1", "step", "a2", "step"]
    assert ends == [("b", "b done", None), ("a", "a done", None)]


def test_a_skill_that_raises_ends_with_its_error() -> None:
    lock = Lockstep()

    def fails() -> None:
        lock.tick("a")
        raise ValueError("gripper jammed")

    lock.start("a", fails)
    assert lock.round() == []
    [(robot, value, error)] = lock.round()
    assert robot == "a" and value is None and isinstance(error, ValueError)


def test_owns_only_inside_the_robots_skill() -> None:
    lock, seen = Lockstep(), []

    def run() -> None:
        seen.append((lock.owns("a"), lock.owns("b")))

    lock.start("a", run)
    assert not lock.owns("a")
    lock.round()
    assert seen == [(True, False)]


def test_close_stops_waiting_skills_and_never_starts_new_ones() -> None:
    lock, log = Lockstep(), list[str]()
    caught = []

    def waits() -> None:
        try:
            while True:
                lock.tick("a")
        except Stopped:
            caught.append("a")
            raise

    lock.start("a", waits)
    lock.round()
    lock.start("b", _skill(lock, "b", 1, log))
    lock.close()
    assert caught == ["a"] and log == [] and lock.robots == ()


def test_one_skill_per_robot_at_a_time() -> None:
    lock, log = Lockstep(), list[str]()
    lock.start("a", _skill(lock, "a", 1, log))
    with pytest.raises(RuntimeError, match="already runs a skill"):
        lock.start("a", _skill(lock, "a", 1, log))
