"""Errors of scenario files."""

from __future__ import annotations

from domain.errors import BadInputError


class ScenarioError(BadInputError):
    """A scenario file is missing, malformed or inconsistent. The message names the file, the key,
    what was expected and what was found."""
