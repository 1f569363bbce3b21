"""The Skill base class: parameters + preconditions + execution + postconditions.

``run()`` is the template method (never overridden): perceive, check preconditions, execute,
perceive, check postconditions. Conditions are data: symbolic literals (the schema's ``pre`` and
``effects``, exported to PDDL as well) and named geometric runtime checks.
"""

from __future__ import annotations

import time
from abc import ABC, abstractmethod
from collections.abc import Callable, Mapping
from dataclasses import dataclass, replace
from typing import Any, ClassVar, final

from domain.actions import ActionSchema, Lit
from domain.errors import SkillplanError
from domain.world.model import World
from domain.world.pose import Pose
from skills.context import SkillContext
from skills.durations import RouteModel
from skills.profile import RobotProfile
from skills.results import ConditionResult, Outcome, SkillCall, SkillResult, StepOutcome

CheckFn = Callable[[SkillContext, Mapping[str, Any]], tuple[bool, str]]


@dataclass(frozen=True)
class Check:
    """A named runtime check (geometric, or on sensing); ``fn`` returns (ok, detail)."""

    name: str
    fn: CheckFn

    def evaluate(self, ctx: SkillContext, binding: Mapping[str, Any]) -> ConditionResult:
        ok, detail = self.fn(ctx, binding)
        return ConditionResult(self.name, f"check: {self.name}", ok, "" if ok else detail)


@dataclass(frozen=True)
class Timing:
    """What a skill's duration model is asked: the call's ``binding`` (world ids), the robot's
    ``profile``, the ``world`` the call starts from, and the ``routes`` base drives are timed
    by."""

    binding: Mapping[str, object]
    profile: RobotProfile
    world: World
    routes: RouteModel

    def on_platform(self) -> bool:
        """Whether the call's ``surface`` is a platform (a surface a robot carries)."""
        surface = self.world.surfaces.get(str(self.binding.get("surface", "")))
        return surface is not None and surface.carried_by is not None


class Skill(ABC):
    """Subclasses declare ``name``, ``schemas``, ``pre_checks``, ``post_checks`` and implement
    ``bind`` (task-script arguments -> a call) and ``execute`` (primitives); a skill a planner
    may choose also declares its duration model (``duration_s``, resting on the measured
    ``figures`` it names, and the ``duration_params`` it depends on): the skill library refuses
    to load a planned skill without one."""

    name: ClassVar[str]
    schemas: ClassVar[tuple[ActionSchema, ...]]
    pre_checks: ClassVar[tuple[Check, ...]] = ()
    post_checks: ClassVar[tuple[Check, ...]] = ()
    # labels of preconditions the skill may wait for during its execution when the executor
    # gives it a guard (ctx.guard); checked at the start otherwise
    guards: ClassVar[tuple[str, ...]] = ()
    # the measured figures (skills.durations.SkillDurations fields) the duration model rests on
    figures: ClassVar[tuple[str, ...]] = ()
    # the parameters the duration depends on (the others do not change it)
    duration_params: ClassVar[tuple[str, ...]] = ("robot",)

    def schema(self, name: str) -> ActionSchema:
        for s in self.schemas:
            if s.name == name:
                return s
        raise SkillplanError(f"skill {self.name!r} has no variant {name!r}")

    @final
    def run(self, ctx: SkillContext, call: SkillCall) -> SkillResult:
        start, sim0 = time.perf_counter(), ctx.backend.sim_time()
        schema, binding = self.schema(call.schema), call.binding

        def done(outcome: Outcome, **kw: Any) -> SkillResult:
            return SkillResult(
                call,
                outcome,
                duration_s=time.perf_counter() - start,
                sim_time_s=ctx.backend.sim_time() - sim0,
                **kw,
            )

        ctx.backend.perceive(ctx, call, "pre")
        pre = self._conditions(ctx, schema.pre, self.pre_checks, binding)
        if ctx.guard is not None:  # waited for in the execution (see SkillContext.guard)
            pre = tuple(
                replace(c, ok=True, detail="not yet: the skill waits for it")
                if not c.ok and c.name in self.guards
                else c
                for c in pre
            )
        if not all(c.ok for c in pre):
            return done(Outcome.PRECONDITION_FAILED, preconditions=pre)
        step = ctx.backend.execute(self, ctx, call)
        if not step.ok:
            return done(
                Outcome.EXECUTION_FAILED,
                preconditions=pre,
                failure=step.failure,
            )
        ctx.backend.perceive(ctx, call, "post")
        post = self._conditions(ctx, schema.effects, self.post_checks, binding)
        lits = schema.effects  # the first results, then the named checks
        post = tuple(
            replace(c, ok=True, detail="undone by another robot since")
            if k < len(lits) and not c.ok and self.undone_by_others(ctx, lits[k], binding)
            else c
            for k, c in enumerate(post)
        )
        outcome = Outcome.SUCCEEDED if all(c.ok for c in post) else Outcome.POSTCONDITION_FAILED
        return done(outcome, preconditions=pre, postconditions=post)

    def undone_by_others(self, ctx: SkillContext, lit: Lit, binding: Mapping[str, Any]) -> bool:
        """Whether an effect ``lit`` observed false was made so by another robot after this
        skill made it true (robots act at once); never, unless a skill says so."""
        return False

    def duration_s(self, t: Timing) -> float:
        """Estimated simulated seconds [s] of the call ``t`` asks of (see :class:`Timing`)."""
        raise SkillplanError(
            f"skill {self.name!r} has no duration model: give it a duration_s method resting on "
            "the measured figures of its robots (skills.durations.SkillDurations)"
        )

    def cost_s(self, t: Timing) -> float:
        """What a call costs a cost-optimal search [s]: its duration, unless a skill says
        otherwise."""
        return self.duration_s(t)

    def plan_binding(
        self, binding: Mapping[str, object], world: World, memo: dict[str, str]
    ) -> dict[str, object]:
        """``binding`` as a step of one plan from ``world``; ``memo`` keeps what this skill's
        earlier steps of the same plan left behind (empty at the plan's start). As is, unless a
        skill says otherwise."""
        return dict(binding)

    def base_route(
        self, binding: Mapping[str, object], profile: RobotProfile, world: World
    ) -> tuple[Pose, Pose] | None:
        """The base poses a call drives from and to (None: its base does not drive from one
        station to another)."""
        return None

    @staticmethod
    def _conditions(
        ctx: SkillContext,
        lits: tuple[Lit, ...],
        checks: tuple[Check, ...],
        binding: Mapping[str, Any],
    ) -> tuple[ConditionResult, ...]:
        out = []
        for lit in lits:
            atom = lit.ground(binding)
            ok = atom.holds(ctx.world)
            detail = "" if ok else f"observed {'false' if atom.positive else 'true'}"
            out.append(ConditionResult(lit.label, str(atom), ok, detail))
        out.extend(c.evaluate(ctx, binding) for c in checks)
        return tuple(out)

    @abstractmethod
    def bind(self, ctx: SkillContext, **inputs: Any) -> SkillCall:
        """The call a task script means by ``inputs`` (context parameters from the world)."""

    @abstractmethod
    def execute(self, ctx: SkillContext, call: SkillCall) -> StepOutcome:
        """The skill's execution, built from ``ctx.primitives`` only."""
