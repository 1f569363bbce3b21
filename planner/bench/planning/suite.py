"""IPC-style benchmark suites: generated families -> domain files, problem files and a manifest.

Layout of a suite folder::

    domain-<tag>.pddl   one domain per capability set of the acting robots
    p01.pddl ...        one problem each, written by unified-planning's PDDLWriter
    manifest.json       per problem: its file, its domain file, the generator parameters that
                        rebuild it, whether it is solvable by construction, its ground size

Deterministic: the same (families, sizes, seed, unsolvable) give byte-identical files.
"""

from __future__ import annotations

import json
import tempfile
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from domain.errors import BadInputError
from domain.goals.parse import parse_goal
from domain.pddl.export import Export, build_problem, write_pddl
from domain.world.model import World
from planner.execution.session import MODELS
from planner.planning import ground_size
from scenarios.families import Instance, Size, generate
from skills.library import planning_schemas

MANIFEST = "manifest.json"
FORMAT = 1  # manifest format version


@dataclass(frozen=True)
class Problem:
    """One problem of a suite, as the manifest lists it (paths relative to the suite folder)."""

    id: str
    file: str
    domain: str
    family: str
    size: str
    seed: int
    unsolvable: bool
    solvable: bool
    ground_size: int
    goal: str
    robots: tuple[str, ...] = ()  # the acting robots' models, in order

    def instance(self) -> Instance:
        """The generated instance this problem was written from."""
        return instance_of(self)


@dataclass(frozen=True)
class Suite:
    folder: Path
    problems: tuple[Problem, ...]

    def path(self, name: str) -> Path:
        return self.folder / name


def instance_of(p: Problem) -> Instance:
    size = Size(*(int(f) for f in p.size.split("x")))
    return generate(p.family, size, MODELS, p.seed, p.unsolvable)


def capability_tag(world: World, acting: Sequence[str] | None) -> str:
    """The name of the domain variant the acting robots' capabilities give."""
    robots = [world.robots[r] for r in (acting if acting is not None else world.robots)]
    tags = {
        f"{r.capabilities.tag}{'-platform' if r.capabilities.has_platform else ''}" for r in robots
    }
    return "_and_".join(sorted(tags))


def export_instance(inst: Instance) -> Export:
    goal = parse_goal(inst.goal, inst.world)
    return build_problem(inst.world, goal, planning_schemas(), inst.acting)


def export_suite(
    families: Sequence[str], sizes: Sequence[Size], seed: int, out: Path, unsolvable: bool = False
) -> Suite:
    """Write a suite of every family at every size to ``out`` (which must be empty or absent).
    With ``unsolvable``, every size also gets one unsolvable instance per family."""
    _check_empty(out)
    variants = (False, True) if unsolvable else (False,)
    jobs = [(f, s, u) for f in families for s in sizes for u in variants]
    width = max(2, len(str(len(jobs))))
    texts: dict[str, str] = {}
    domains: dict[str, str] = {}
    problems = []
    for k, (fam, size, uns) in enumerate(jobs, start=1):
        inst = generate(fam, size, MODELS, seed, uns)
        export = export_instance(inst)
        tag = capability_tag(inst.world, inst.acting)
        domain_text, problem_text = _pddl_texts(export)
        dname = f"domain-{tag}.pddl"
        if domains.setdefault(dname, domain_text) != domain_text:
            raise AssertionError(f"two problems of capability set {tag!r} differ in domain")
        pid = f"p{k:0{width}d}"
        texts[f"{pid}.pddl"] = problem_text
        problems.append(
            Problem(
                pid,
                f"{pid}.pddl",
                dname,
                fam,
                size.tag,
                seed,
                uns,
                inst.solvable,
                ground_size(export),
                inst.goal,
                tuple(inst.world.robots[r].model for r in _acting(inst)),
            )
        )
    texts.update(domains)
    manifest = {"format": FORMAT, "seed": seed, "problems": [vars(p) for p in problems]}
    texts[MANIFEST] = json.dumps(manifest, indent=2, sort_keys=True) + "\n"
    out.mkdir(parents=True, exist_ok=True)
    for name in sorted(texts):
        (out / name).write_text(texts[name], encoding="utf-8")
    return Suite(out, tuple(problems))


def _check_empty(out: Path) -> None:
    if out.exists() and (not out.is_dir() or any(out.iterdir())):
        raise BadInputError(
            f"--out {out} is not an empty folder; give a new or empty folder "
            "(existing files are left as they are)"
        )


def _pddl_texts(export: Export) -> tuple[str, str]:
    with tempfile.TemporaryDirectory(prefix="skillplan-suite-") as tmp:
        d, p = write_pddl(export, Path(tmp))
        return d.read_text(encoding="utf-8"), p.read_text(encoding="utf-8")


def load_suite(folder: Path) -> Suite:
    """The suite in ``folder`` (as written by :func:`export_suite`)."""
    path = folder / MANIFEST
    if not path.is_file():
        raise BadInputError(
            f"{folder} is not a suite: it has no {MANIFEST}; write one with "
            "`skillplan bench export FAMILY --out DIR`"
        )
    data = json.loads(path.read_text(encoding="utf-8"))
    if data.get("format") != FORMAT:
        raise BadInputError(
            f"{path}: manifest format {data.get('format')!r}, expected {FORMAT}; re-export it"
        )
    problems = (Problem(**{**p, "robots": tuple(p.get("robots", ()))}) for p in data["problems"])
    return Suite(folder, tuple(problems))


def _acting(inst: Instance) -> list[str]:
    return list(inst.acting) if inst.acting is not None else list(inst.world.robots)
