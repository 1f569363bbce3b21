"""`skillplan serve`: the operator's web console and its JSON API (FastAPI), static files."""

from planner.console.app import create_app
from planner.console.settings import Settings

__all__ = ["Settings", "create_app"]
