"""The command line: every command's parser and entry point (the bench commands too)."""

from planner.cli.app import main

__all__ = ["main"]
