"""How a scan fails: scan_from_back could not return to where it stood."""

from __future__ import annotations

from dataclasses import dataclass

from skills.failures.base import Failure, FailureKind
from skills.primitives import NavigationResult


class ScanFailure(FailureKind):
    NOT_BACK = "not_back"  # after looking from a step back, the return drive failed

    @property
    def step(self) -> str:
        return "return to where it stood"


@dataclass(frozen=True)
class ScanFailed(Failure):
    """A scan of ``robot`` that failed; ``nav``: the return drive's end."""

    kind: ScanFailure
    robot: str
    nav: NavigationResult

    @property
    def message(self) -> str:
        return f"{self.nav.status.value}: {self.nav.detail}"
