"""Shared CLI pieces: argument helpers, output, the scenario/goal loading every command does."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

from domain.goals.grammar import grammar_table
from domain.goals.limits import MAX_GOAL_CHARS

if TYPE_CHECKING:  # the session loads the planning and simulation libraries: imported
    # where a command opens one, not by `skillplan --help`
    from planner.execution.session import Session

EXIT_OK, EXIT_BAD_INPUT, EXIT_FAILED = 0, 2, 3
EXIT_INTERRUPTED, EXIT_TERMINATED = 130, 143  # 128 + SIGINT, 128 + SIGTERM
EPILOG = (
    "exit codes: 0 success, 2 bad input (message on stderr), 3 goal unreachable or execution "
    "failed, 130 interrupted (Ctrl-C), 143 terminated (SIGTERM); a planner child process ends "
    "with skillplan"
)
GOAL_EPILOG = f"{grammar_table()}\n\n{EPILOG}"
"""The epilog of commands that take --goal: the goal grammar table, then the exit codes."""


def command(
    sub: argparse._SubParsersAction, name: str, about: str, doc: str | None
) -> argparse.ArgumentParser:
    """The parser of command ``name``: ``about`` in the list of commands, ``doc`` (a module
    docstring, its line breaks kept) on its --help page."""
    parser: argparse.ArgumentParser = sub.add_parser(
        name, help=about, description=doc, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    return parser


def add_scenario(p: argparse.ArgumentParser, optional: bool = False) -> None:
    p.add_argument(
        "scenario",
        metavar="SCENARIO",
        nargs="?" if optional else None,
        help="a bundled scenario name (see `skillplan scenarios`) or a path to a .toml file",
    )
    p.add_argument(
        "--robot",
        metavar="NAME",
        help="the robot that may act, or a robot model (pr2, little_helper) that takes the place of a single-robot scenario's robot",
    )


def add_goal(p: argparse.ArgumentParser, optional: bool = False) -> None:
    p.add_argument(
        "--goal",
        required=not optional,
        metavar="TEXT",
        help='what the operator wants, e.g. "box on press table", "bring the full rotor box to the press table"'
        f" (at most {MAX_GOAL_CHARS} characters; the forms are listed below)",
    )


def add_json(p: argparse.ArgumentParser) -> None:
    p.add_argument("--json", action="store_true", help="print one JSON object instead of text")


def session_of(args: argparse.Namespace) -> Session:
    """The session of a command's SCENARIO and --robot."""
    from planner.execution.session import open_session

    return open_session(args.scenario, args.robot)


def emit_json(obj: Any) -> None:
    json.dump(obj, sys.stdout, indent=2, default=str)
    sys.stdout.write("\n")


def say(text: str) -> None:
    """Human-readable progress on stderr (stdout stays clean for results)."""
    sys.stderr.write(text + "\n")
    sys.stderr.flush()


def add_video(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--video",
        type=Path,
        metavar="FILE.mp4",
        help="record a video of the run (sim backend); keyframe PNGs go to the run folder",
    )
