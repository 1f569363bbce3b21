"""The `skillplan` command line: an explicit registry of subcommands."""

from __future__ import annotations

import argparse
import importlib
import logging
import os
import signal
import sys
import threading
from collections.abc import Sequence

from domain.errors import SkillplanError
from planner.cli.common import (
    EPILOG,
    EXIT_BAD_INPUT,
    EXIT_INTERRUPTED,
    EXIT_OK,
    EXIT_TERMINATED,
)

COMMANDS = {  # name -> the module that makes its parser (add_parser) and runs it, its line
    "scenarios": ("planner.cli.scenarios", "list the bundled scenarios"),
    "plan": ("planner.cli.plan", "plan a goal (no execution)"),
    "export-pddl": ("planner.cli.export", "write the PDDL domain and problem"),
    "run": ("planner.cli.run", "plan and execute a goal"),
    "task": ("planner.cli.task", "run a task script"),
    "render": ("planner.cli.render", "render the scenario's MuJoCo scene to a PNG"),
    "serve": (
        "planner.cli.serve",
        "the web console: goal, plan, live run, map, world table, history, orders",
    ),
    "order": ("planner.cli.order", "orders for the fleet of a running `skillplan serve`"),
    "bench": ("planner.cli.bench", "run a benchmark"),
    "schema": (
        "planner.cli.schema",
        "print the JSON Schema of the scenario file format (for editors)",
    ),
}


def build_parser(
    argv: Sequence[str] | None = None, *, brief: bool = False
) -> argparse.ArgumentParser:
    """The whole command line; given ``argv`` that names a command, only that command's module
    is imported (the others get a bare entry): a run does not load the console's web stack,
    the benchmarks' plotting or Downward Lab (about 40 MB of a sim run's memory). ``brief``:
    when ``argv`` names no command (``skillplan --help``), no command's module is imported
    either, each listed by its line in :data:`COMMANDS` (the modules load the planning and
    simulation libraries: 3 s of imports to print the list)."""
    parser = argparse.ArgumentParser(
        prog="skillplan",
        description="Task-level programming of mobile manipulators: say what you want "
        '("box on press table"), get a plan of skills, run it on a simulated robot.',
        epilog=EPILOG,
    )
    parser.add_argument("-v", "--verbose", action="store_true", help="log what happens inside")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    wanted = _command_of(argv)
    for name, (module, about) in COMMANDS.items():
        if name == wanted or (wanted is None and not brief):
            importlib.import_module(module).add_parser(sub)
        elif wanted is None:
            sub.add_parser(name, help=about)
        else:
            sub.add_parser(name)
    return parser


def _command_of(argv: Sequence[str] | None) -> str | None:
    """The command ``argv`` names (its first word that is not an option), when it names one."""
    words = [a for a in (sys.argv[1:] if argv is None else argv) if not a.startswith("-")]
    return words[0] if words and words[0] in COMMANDS else None


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised where the program is, so that it unwinds as for Ctrl-C: planner child
    processes are ended (planner.planning.children) and the run folder keeps what committed."""


def _terminate(signum: int, _frame: object) -> None:
    raise Terminated(signum)


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser(argv, brief=True)
    args = parser.parse_args(argv)
    before = None
    if threading.current_thread() is threading.main_thread():
        before = signal.signal(signal.SIGTERM, _terminate)
    try:
        return _main(args)
    finally:  # a caller's own handler back (main is also called from Python: tests, scripts)
        if before is not None:
            signal.signal(signal.SIGTERM, before)


def _main(args: argparse.Namespace) -> int:
    logging.basicConfig(
        level=logging.INFO if args.verbose else logging.WARNING,
        format="%(levelname)s %(name)s: %(message)s",
    )
    try:
        code = int(args.run(args))
        sys.stdout.flush()  # a reader that went away shows here, not at exit
        return code
    except SkillplanError as e:
        sys.stderr.write(f"skillplan {args.command}: error: {e}\n")
        return e.exit_code
    except BrokenPipeError:  # the reader of stdout went away (`| head`): not an error of ours
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())  # no error at exit
        return EXIT_OK
    except OSError as e:
        sys.stderr.write(
            f"skillplan {args.command}: error: {e.strerror or e}: {e.filename or ''}\n"
        )
        return EXIT_BAD_INPUT
    except KeyboardInterrupt as e:
        sys.stderr.write("interrupted; the run folder keeps every committed step\n")
        return EXIT_TERMINATED if isinstance(e, Terminated) else EXIT_INTERRUPTED


if __name__ == "__main__":
    sys.exit(main())
