"""Recovery after a failed step: perceive, and search for goal objects the world model no longer
knows where to find: in every robot's gripper and on every platform first, then from a step back
at the station where each was last known (what lies under a docked robot's camera), then at the
stations not searched yet."""

from __future__ import annotations

import logging
from collections import Counter
from collections.abc import Sequence
from typing import Protocol

from domain.goals.goal import AnyOf, Goal
from domain.predicates import Atom
from domain.world.entities import Missing
from domain.world.model import World
from skills.checks import OBJECT_WITHIN_REACH
from skills.context import SkillContext
from skills.failures import OUT_OF_REACH, DriveFailed, PickFailed, PickFailure, PlaceFailed
from skills.library import get_skill
from skills.results import Outcome, SkillCall, SkillResult

log = logging.getLogger(__name__)

UNREACHABLE_PICKS = (PickFailure.NO_PREGRASP_MOTION, PickFailure.OUT_OF_SIGHT)  # at the first time
IN_THE_WAY = 2.6  # [m] an idle robot this close to a station a drive failed to reach is moved
PLACE_TRIES = 3  # spots of one surface a robot tries before the surface counts out of its reach
PICK_TRIES = 3  # the same pick failing the same way this often counts out of the robot's reach
# (the executor repeats a call once, then takes the next alternative: the next grasp)
LOOK_BACK = 0.5  # [m] a robot steps back this far to look again at the table it stands at


class StepRunner(Protocol):
    """What recovery needs of the executor: the belief, the acting robots, and running a call."""

    world: World
    robots: Sequence[str] | None  # the robots that may act (None: all)

    def context(self, robot: str) -> SkillContext: ...

    def run_call(self, call: SkillCall, attempt: int) -> SkillResult: ...


class Recovery:
    def __init__(self, executor: StepRunner) -> None:
        self.ex = executor
        self.searched: set[str] = set()  # stations searched this run
        self.last_scan_s = 0.0
        self.failures: Counter[tuple[str, ...]] = Counter()  # (skill, robot, target, how)

    # never the same failed call again ----------------------------------------------------------
    def learn(self, failed: SkillResult | None) -> str | None:
        """What a failure teaches, so that the next plan does not repeat it: a pick that no
        grasp could reach, or whose object the robot cannot bring into its camera's view, or
        that failed the same way in its execution or postconditions ``PICK_TRIES`` times, makes
        the object out of this robot's reach; a place that failed to reach its spot makes the
        next place on that surface take another spot, and after ``PLACE_TRIES`` such failures
        the surface out of this robot's reach; a drive blocked by an idle robot makes that robot park. The reason to stop when
        the same drive failed the same way twice (no alternative left), else None."""
        if failed is None:
            return None
        b, world, failure = failed.call.binding, self.ex.world, failed.failure
        robot = str(b["robot"])
        target = str(
            b.get("object") if failed.call.skill == "pick" else b.get("surface") or b.get("station")
        )
        key = (failed.call.skill, robot, target, *_how(failed))
        self.failures[key] += 1
        tried = 0 if failed.outcome is Outcome.PRECONDITION_FAILED else self.failures[key]
        conditions = {c.name for c in failed.failed_conditions}
        if failed.call.skill == "pick" and (
            (isinstance(failure, PickFailed) and failure.kind in UNREACHABLE_PICKS)
            or OBJECT_WITHIN_REACH.name in conditions
            or tried >= PICK_TRIES
        ):
            log.info("%s counts out of %s's reach: %s", target, robot, failed.describe())
            world.out_of_reach.add((robot, target))
        elif isinstance(failure, PlaceFailed) and failure.kind in OUT_OF_REACH:
            world.bad_spots.add((robot, target, float(b["x"]), float(b["y"])))  # another spot
            if self.failures[key] >= PLACE_TRIES:
                world.cannot_place.add((robot, target))  # another robot
        elif failed.call.skill == "drive_to_station":
            moved = self.make_way(failed)
            if not moved and self.failures[key] >= 2:
                return f"the same drive failed twice the same way, nothing left to change: {failed.describe()}"
        return None

    def make_way(self, failed: SkillResult) -> bool:
        """Park every idle robot in the way of the failed drive: named by its failure, or
        standing near the station it drives to (near the driver, when it could not leave its
        start pose); one that cannot get out gets room first: the driver parks, then it does.
        True if one moved."""
        driver, world, failure = str(failed.call.binding["robot"]), self.ex.world, failed.failure
        named = failure.in_way if isinstance(failure, DriveFailed) else ()
        boxed_in = isinstance(failure, DriveFailed) and failure.boxed_in
        station = world.stations.get(str(failed.call.binding["station"]))
        moved = False
        for other in sorted(world.robots):
            if other == driver or world.held_by(other) is not None:
                continue
            pose = world.robot(other).pose
            near = station is not None and pose.distance(station.pose) < IN_THE_WAY
            if boxed_in:  # no room to leave where it stands
                near = pose.distance(world.robot(driver).pose) < IN_THE_WAY
            if near or other in named:
                log.info("%s is in the way of %s: parking it", other, driver)
                moved |= self._aside(other) or (self._aside(driver) and self._aside(other))
        return moved

    def _aside(self, robot: str) -> bool:
        """Park the robot (move_aside); True when it got to a spot."""
        call = get_skill("move_aside").bind(self.ex.context(robot))
        return self.ex.run_call(call, attempt=-1).ok

    def _robots(self) -> list[str]:
        return list(self.ex.robots) if self.ex.robots is not None else sorted(self.ex.world.robots)

    def perceive(self, failed: SkillResult | None) -> None:
        """A scan by the robot that failed (or every acting robot)."""
        robots = [str(failed.call.binding["robot"])] if failed is not None else self._robots()
        for robot in robots:
            self._scan(robot)
            station = self.ex.world.robot(robot).station
            if station is not None:
                self.searched.add(station)

    def _scan(self, robot: str) -> SkillResult:
        ctx = self.ex.context(robot)
        call = get_skill("scan").bind(ctx)
        return self.ex.run_call(call, attempt=-1)

    def missing_goal_objects(self, goal: Goal) -> list[str]:
        return missing_goal_objects(self.ex.world, goal)

    def search(self, goal: Goal, attempt: int) -> bool:
        """Drive to the stations not searched yet, nearest first, and scan, until every missing
        goal object is seen again. True when something was found (replan), False otherwise."""
        missing = self.missing_goal_objects(goal)
        if not missing:
            return False
        world = self.ex.world
        if self._look_at_robots(missing) or self._look_again(missing):
            return True
        robot = next((r for r in self._robots() if world.held_by(r) is None), None)
        if robot is None:
            return False
        here = world.robot(robot).pose
        order = sorted(world.stations.values(), key=lambda s: s.pose.distance(here))
        log.info("searching for %s with %s", ", ".join(missing), robot)
        for station in order:
            if station.id in self.searched:
                continue
            self.searched.add(station.id)
            if world.robot(robot).station != station.id:
                drive = get_skill("drive_to_station").bind(
                    self.ex.context(robot), station=station.id
                )
                if not self.ex.run_call(drive, attempt).ok:
                    continue
            self._scan(robot)
            if not any(isinstance(world.object(m).location, Missing) for m in missing):
                return True
        return False

    def _look_again(self, missing: list[str]) -> bool:
        """A robot docked at the station where a missing object was last known scans from a
        step back. True when all were found."""
        world = self.ex.world
        stations = set()
        for m in missing:
            loc = world.object(m).location
            if isinstance(loc, Missing) and loc.surface in world.surfaces:
                stations.add(world.surface(loc.surface).station)
        for robot in self._robots():
            if world.robot(robot).station in stations - {None}:
                ctx = self.ex.context(robot)
                self.ex.run_call(get_skill("scan").bind(ctx, back=LOOK_BACK), attempt=-1)
                if not any(isinstance(world.object(m).location, Missing) for m in missing):
                    return True
        return False

    def _look_at_robots(self, missing: list[str]) -> bool:
        """Every robot senses its gripper and looks at its platform and around it (a scan where
        it stands): a missing object may be held or carried. True when all were found."""
        for robot in sorted(self.ex.world.robots):
            self._scan(robot)
            if not any(isinstance(self.ex.world.object(m).location, Missing) for m in missing):
                return True
        return False

    def explain(self, goal: Goal, message: str) -> str:
        missing = self.missing_goal_objects(goal)
        if not missing:
            return message
        where = ", ".join(sorted(self.searched)) or "none"
        return f"{', '.join(missing)} not found anywhere (stations searched: {where}); {message}"


def missing_goal_objects(world: World, goal: Goal) -> list[str]:
    """The objects the goal names that the world model no longer knows where to find."""
    atoms: list[Atom] = []
    for clause in goal.clauses:
        atoms += list(clause.options) if isinstance(clause, AnyOf) else [clause]
    ids = {a for atom in atoms for a in atom.args if a in world.objects}
    return sorted(i for i in ids if isinstance(world.object(i).location, Missing))


def _how(failed: SkillResult) -> tuple[str, ...]:
    """How a call failed, to count the same failure again: the step its failure happened at (the
    kinds of one step count as one way), else the names of the conditions that failed."""
    if failed.failure is not None:
        return (failed.failure.step,)
    return tuple(c.name for c in failed.failed_conditions)
