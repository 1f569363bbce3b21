"""The console's HTTP errors: a status and the message a CLI user would get."""

from __future__ import annotations

from domain.errors import SkillplanError


class ConsoleError(SkillplanError):
    """A request the console refuses: ``status`` is the HTTP status, the message says why and
    what to do instead."""

    def __init__(self, status: int, message: str) -> None:
        super().__init__(message)
        self.status = status


def not_found(what: str, name: str, known: list[str]) -> ConsoleError:
    listed = ", ".join(known[:20]) or "none"
    return ConsoleError(404, f"unknown {what} {name!r}; known: {listed}")
