"""The unified-planning names the exports build with, without ``unified_planning.shortcuts``.

Importing ``shortcuts`` imports ``unified_planning.engines``, and with it ConfigSpace and
scipy.stats (about 75 MB of a process's memory). The model classes here come from
``unified_planning.model``, the types and constants from the global environment, as the
shortcuts make them. The environment (and with it the engines) is made at the first call: a run
whose planner grounds the world model itself (``auto``) never makes one. It is made under a lock:
making it takes about a second, and threads that plan at once (the console's runs) would
otherwise each make one, and mix objects of different environments in a problem.
"""

from __future__ import annotations

import threading
from fractions import Fraction

from unified_planning.environment import Environment, get_environment
from unified_planning.model import (
    ClosedTimeInterval,
    DurativeAction,
    EndTiming,
    Fluent,
    FNode,
    InstantaneousAction,
    MinimizeActionCosts,
    Object,
    StartTiming,
    Type,
)

__all__ = [
    "BoolType",
    "ClosedTimeInterval",
    "DurativeAction",
    "EndTiming",
    "Fluent",
    "InstantaneousAction",
    "Int",
    "IntType",
    "MinimizeActionCosts",
    "Object",
    "Real",
    "RealType",
    "StartTiming",
    "UserType",
    "environment",
]

_MAKING = threading.Lock()


def environment() -> Environment:
    """unified-planning's global environment, made on the first call (once, whichever threads
    ask at the same time)."""
    with _MAKING:
        return get_environment()


def BoolType() -> Type:
    return environment().type_manager.BoolType()


def IntType(lower: int | None = None, upper: int | None = None) -> Type:
    return environment().type_manager.IntType(lower, upper)


def RealType(lower: Fraction | int | None = None, upper: Fraction | int | None = None) -> Type:
    return environment().type_manager.RealType(lower, upper)


def UserType(name: str, father: Type | None = None) -> Type:
    return environment().type_manager.UserType(name, father)


def Int(value: int) -> FNode:
    return environment().expression_manager.Int(value)


def Real(value: Fraction) -> FNode:
    return environment().expression_manager.Real(value)
