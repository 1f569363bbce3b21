"""A ground task -> a Fast Downward SAS+ task, written straight from the world model, and the
Fast Downward search binary run on it (no PDDL, no translator).

Variables: the world model knows the mutex groups, so each object's place (``on(o, *)`` or
``holding(*, o)``) and each robot's station (``robot_at(r, *)``) is one multi-valued variable
(plus a ``<none>`` value); every other atom is a binary variable. A group is used only when every
operator keeps it a group (an operator that adds one of its atoms needs and deletes another, or
the same); otherwise its atoms fall back to binary variables, so the encoding is always exact.
Operator costs are 1 (``metric 0``); ``cost`` gives other costs.
"""

from __future__ import annotations

import logging
import subprocess
import tempfile
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from importlib.util import find_spec
from pathlib import Path

from domain.predicates import Atom
from planner.planning.grounding import GroundOp, GroundTask

log = logging.getLogger(__name__)


def _package_dir(name: str) -> Path:
    """The folder of the installed package ``name``, found without importing it (importing
    up_fast_downward imports its grounder, Fast Downward's translator and unified-planning's
    engines: about 100 MB)."""
    spec = find_spec(name)
    if spec is None or spec.origin is None:
        raise ModuleNotFoundError(f"{name} is not installed; `pip install -e .` installs it")
    return Path(spec.origin).parent


DOWNWARD = _package_dir("up_fast_downward") / "downward" / "builds" / "release" / "bin" / "downward"  # fmt: skip
"""The Fast Downward search binary shipped with up-fast-downward."""
SEARCH = "let(hff, ff(), eager_greedy([hff], preferred=[hff]))"
"""Eager greedy best-first search with h_FF and preferred operators. Search time, median of 3 on
generated logistics problems (seed 1), against lazy greedy h_FF and lama-first's search:
8x20x5 0.053 / 0.059 / 0.049 s, 12x40x8 0.089 / 0.105 / 0.108 s, 20x100x15 0.64 / 1.29 /
0.90 s, with the shortest plans of the three (87 / 98 / 94 steps at 20x100x15)."""
GROUPS: dict[str, tuple[str, int]] = {"on": ("where", 0), "holding": ("where", 1), "robot_at": ("at", 0)}  # fmt: skip
"""predicate -> (group kind, index of the argument that names the group's owner)."""
SEARCH_UNSOLVABLE = {11, 12}  # proved unsolvable, incomplete search exhausted


@dataclass(frozen=True)
class Encoding:
    """Where each atom lives: (variable, value when true); binary variables are false at 0."""

    values: dict[Atom, tuple[int, int]]
    names: list[list[str]]  # per variable, its value names
    binary: list[bool]  # per variable


def encode(task: GroundTask) -> Encoding:
    groups: dict[tuple[str, str], list[Atom]] = {}
    facts = sorted(task.facts(), key=lambda a: (a.predicate, a.args))
    for atom in facts:
        key = _group_key(atom)
        if key is not None:
            groups.setdefault(key, []).append(atom)
    bad = _broken_groups(task, groups)
    values: dict[Atom, tuple[int, int]] = {}
    names: list[list[str]] = []
    binary: list[bool] = []
    for key, atoms in groups.items():
        if key in bad:
            continue
        var = len(names)
        values.update({a: (var, j) for j, a in enumerate(atoms)})
        names.append([f"Atom {a}" for a in atoms] + ["<none of those>"])
        binary.append(False)
    for atom in facts:
        if atom not in values:
            values[atom] = (len(names), 1)
            names.append([f"NegatedAtom {atom}", f"Atom {atom}"])
            binary.append(True)
    return Encoding(values, names, binary)


def _group_key(atom: Atom) -> tuple[str, str] | None:
    spec = GROUPS.get(atom.predicate)
    return None if spec is None else (spec[0], atom.args[spec[1]])


def _broken_groups(task: GroundTask, groups: dict[tuple[str, str], list[Atom]]) -> set[tuple[str, str]]:  # fmt: skip
    """The groups some atom set breaks: two true at the start, a negative condition on one,
    or an operator that could make two true (or delete one it does not need)."""
    key_of = {a: k for k, atoms in groups.items() for a in atoms}
    bad = set()
    for key in groups:
        if sum(1 for a in task.init if key_of.get(a) == key) > 1:
            bad.add(key)
    negs = set(task.neg_goal).union(*(op.neg for op in task.ops))
    bad |= {key_of[a] for a in negs if a in key_of}
    for op in task.ops:
        touched = {key_of[a] for a in op.add | op.delete if a in key_of}
        for key in touched - bad:
            pre = [a for a in op.pre if key_of.get(a) == key]
            add = [a for a in op.add if key_of.get(a) == key]
            if len(pre) != 1 or len(add) > 1 or (add and add[0] != pre[0] and pre[0] not in op.delete):  # fmt: skip
                bad.add(key)
            elif not add and pre[0] not in op.delete:
                bad.add(key)  # deletes only atoms that are false anyway: fine, but rare; keep exact
    return bad


def write_sas(
    task: GroundTask, enc: Encoding, cost: Callable[[GroundOp], int] | None = None
) -> str:
    """The SAS+ text of ``task`` (Fast Downward's translator output format, version 3)."""
    out = ["begin_version", "3", "end_version", "begin_metric", str(int(cost is not None)), "end_metric"]  # fmt: skip
    out.append(str(len(enc.names)))
    for var, values in enumerate(enc.names):
        out += ["begin_variable", f"var{var}", "-1", str(len(values)), *values, "end_variable"]
    out.append("0")  # mutex groups: optional
    state = [0 if b else len(v) - 1 for v, b in zip(enc.names, enc.binary, strict=True)]
    for atom in task.init:
        var, val = enc.values[atom]
        state[var] = val
    out += ["begin_state", *map(str, state), "end_state"]
    goal = sorted([enc.values[a] for a in task.goal] + [(enc.values[a][0], 0) for a in task.neg_goal])  # fmt: skip
    out += ["begin_goal", str(len(goal)), *(f"{v} {x}" for v, x in goal), "end_goal"]
    out.append(str(len(task.ops)))
    for op in task.ops:
        out += _operator(op, enc, 1 if cost is None else cost(op))
    out.append("0")  # axioms
    return "\n".join(out) + "\n"


def _operator(op: GroundOp, enc: Encoding, cost: int) -> list[str]:
    pre: dict[int, int] = {}
    for a in op.pre:
        var, val = enc.values[a]
        pre[var] = val
    for a in op.neg:
        pre[enc.values[a][0]] = 0
    post: dict[int, int] = {}
    for a in op.delete:
        var, _ = enc.values[a]
        post.setdefault(var, 0 if enc.binary[var] else len(enc.names[var]) - 1)
    for a in op.add:
        var, val = enc.values[a]
        post[var] = val
    prevail = sorted((v, x) for v, x in pre.items() if v not in post)
    effects = sorted((v, pre.get(v, -1), x) for v, x in post.items())
    return [
        "begin_operator",
        op.name,
        str(len(prevail)),
        *(f"{v} {x}" for v, x in prevail),
        str(len(effects)),
        *(f"0 {v} {p} {x}" for v, p, x in effects),
        str(cost),
        "end_operator",
    ]


@dataclass(frozen=True)
class SearchOutcome:
    status: str  # "solved" | "unsolvable" | "timeout" | "error"
    plan: tuple[GroundOp, ...] = ()
    message: str = ""


def search(task: GroundTask, timeout_s: float, search_options: str = SEARCH) -> SearchOutcome:
    """Run the Fast Downward search binary on ``task``."""
    if not task.goal and not task.neg_goal:
        return SearchOutcome("solved")
    text = write_sas(task, encode(task))
    by_name = {op.name: op for op in task.ops}
    with tempfile.TemporaryDirectory(prefix="skillplan-sas-") as tmp:
        cmd = [str(DOWNWARD), "--search", search_options, "--internal-plan-file", "sas_plan"]
        try:
            done = subprocess.run(cmd, input=text.encode(), cwd=tmp, capture_output=True, timeout=timeout_s, check=False)  # fmt: skip
        except subprocess.TimeoutExpired:
            return SearchOutcome("timeout", message=f"no plan within {timeout_s:g} s")
        if done.returncode in SEARCH_UNSOLVABLE:
            return SearchOutcome("unsolvable")
        plan_file = Path(tmp) / "sas_plan"
        if done.returncode != 0 or not plan_file.is_file():
            tail = done.stdout.decode(errors="replace")[-300:]
            return SearchOutcome("error", message=f"search exited {done.returncode}: {tail}")
        return SearchOutcome("solved", read_plan(plan_file.read_text(), by_name))


def read_plan(text: str, by_name: dict[str, GroundOp]) -> tuple[GroundOp, ...]:
    steps: Sequence[str] = [
        line.strip()[1:-1].strip() for line in text.splitlines() if line.strip().startswith("(")
    ]
    return tuple(by_name[s.split()[0]] for s in steps)
