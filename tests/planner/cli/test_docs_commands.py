"""The commands README.md and the docs site show are commands the CLI accepts.

Every ``skillplan ...`` line of a ``bash`` block, and every ``$ skillplan ...`` line of any block,
parses with the real parser; every ``--option`` of a command synopsis (a plain block's
``skillplan ...`` line) is in that command's ``--help``. A renamed or dropped option fails here
until the pages say the new name.
"""

from __future__ import annotations

import re
import shlex
from pathlib import Path

import pytest

from planner.cli.app import build_parser

ROOT = Path(__file__).resolve().parents[3]
PAGES = (ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md")))
_FENCE = re.compile(r"^```(\w*)\n(.*?)^```", re.MULTILINE | re.DOTALL)
_WORD = re.compile(r"[a-z][a-z-]*")
_OPTION = re.compile(r"--[a-z][a-z-]*")


def _lines(kind: str) -> list[tuple[str, str]]:
    """(page, line) of every shown command (``kind="command"``) or synopsis (``"synopsis"``)."""
    found = []
    for page in PAGES:
        for fence in _FENCE.finditer(page.read_text(encoding="utf-8")):
            for raw in fence.group(2).splitlines():
                line = _shown(kind, fence.group(1), raw.strip())
                if line is not None:
                    found.append((page.name, line))
    return found


def _shown(kind: str, lang: str, line: str) -> str | None:
    """The command of ``line`` in a block of language ``lang`` if it is one of ``kind``."""
    if kind == "command" and line.startswith("$ skillplan "):
        return line[2:]
    wanted = "bash" if kind == "command" else ""
    return line if lang == wanted and line.startswith("skillplan ") else None


def _ids(cases: list[tuple[str, str]]) -> list[str]:
    return [f"{page}: {line[10:60]}" for page, line in cases]


COMMANDS = _lines("command")
SYNOPSES = _lines("synopsis")


def test_the_pages_show_commands_and_synopses() -> None:
    assert len(COMMANDS) >= 20, COMMANDS
    assert len(SYNOPSES) >= 20, SYNOPSES
    assert {page for page, _ in COMMANDS} >= {"README.md", "usage.md", "console.md"}


@pytest.mark.parametrize(("page", "line"), COMMANDS, ids=_ids(COMMANDS))
def test_every_shown_command_parses(page: str, line: str) -> None:
    argv = shlex.split(line, comments=True)[1:]
    try:
        build_parser().parse_args(argv)
    except SystemExit as e:
        pytest.fail(f"{page} shows a command the CLI refuses (exit {e.code}): {line}")


@pytest.mark.parametrize(("page", "line"), SYNOPSES, ids=_ids(SYNOPSES))
def test_every_option_of_a_synopsis_is_in_its_help(
    page: str, line: str, capsys: pytest.CaptureFixture[str]
) -> None:
    words = line.split()[1:]
    path = []
    for word in words[:2]:
        if not _WORD.fullmatch(word):
            break
        path.append(word)
    with pytest.raises(SystemExit) as exit_info:
        build_parser().parse_args([*path, "--help"])
    assert exit_info.value.code == 0, f"{page}: 'skillplan {' '.join(path)}' is no command"
    shown = set(_OPTION.findall(capsys.readouterr().out))
    missing = sorted(set(_OPTION.findall(line)) - shown)
    assert not missing, f"{page}: 'skillplan {' '.join(path)}' has no {', '.join(missing)}"
