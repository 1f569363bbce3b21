"""The scenarios this server offers: the bundled ones, the one given on the command line, and
uploads (validated by the scenario loader before they are kept).

Requests name a scenario by its catalogue name only; no path from a request reaches the file
system (an upload is written under a name the server makes).
"""

from __future__ import annotations

import re
import threading
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

from domain.errors import BadInputError
from planner.console import adapter
from planner.console.errors import ConsoleError, not_found
from planner.execution.session import Session
from scenarios.loader import bundled

Origin = Literal["bundled", "file", "upload"]
_SAFE = re.compile(r"[^a-z0-9_-]+")


@dataclass(frozen=True)
class Entry:
    name: str
    description: str
    source: str  # a bundled name or a file path, as open_session takes it
    origin: Origin


class Catalogue:
    def __init__(self, upload_dir: Path, given: str | None = None) -> None:
        self.upload_dir = upload_dir
        self._lock = threading.Lock()
        self.entries = {n: Entry(n, d, n, "bundled") for n, d in bundled().items()}
        self.default = (
            "rotor_press" if "rotor_press" in self.entries else next(iter(self.entries), "")
        )
        if given is not None:
            self.default = self._add_given(given)

    def _add_given(self, given: str) -> str:
        session = adapter.open_scenario(given)  # bad file: refused before the server starts
        if given in self.entries:
            return given
        name = self._free_name(Path(given).stem)
        self.entries[name] = Entry(name, session.scenario.description, given, "file")
        return name

    def names(self) -> list[str]:
        return list(self.entries)

    def entry(self, name: str) -> Entry:
        if name not in self.entries:
            raise not_found("scenario", name, self.names())
        return self.entries[name]

    def session(self, name: str, robot: str | None = None) -> Session:
        """A fresh session (its own world copy) of scenario ``name``."""
        return adapter.open_scenario(self.entry(name).source, robot or None)

    def upload(self, filename: str, text: str) -> Entry:
        """Validate ``text`` with the scenario loader and keep it; a refused file leaves
        nothing behind. The error names the file as the user called it."""
        shown = Path(filename).name or "upload.toml"
        with self._lock:
            name = self._free_name(Path(shown).stem)
            path = self.upload_dir / f"{name}.toml"
            path.write_text(text, encoding="utf-8")
            try:
                session = adapter.open_scenario(path)
            except BadInputError as e:
                path.unlink()
                raise ConsoleError(422, str(e).replace(str(path), shown)) from e
            entry = Entry(name, session.scenario.description, str(path), "upload")
            self.entries[name] = entry
            return entry

    def _free_name(self, stem: str) -> str:
        base = _SAFE.sub("_", stem.lower()).strip("_")[:40] or "scenario"
        name, n = base, 1
        while name in self.entries:
            n += 1
            name = f"{base}-{n}"
        return name
