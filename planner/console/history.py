"""Run folders under the runs root, found by id: the folder's name, looked up in a listing of
the root, so that no text from a request is ever joined into a path."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from planner.console.errors import ConsoleError
from planner.console.fleet import is_fleet_folder

MAX_LISTED = 100


class History:
    def __init__(self, runs_root: Path) -> None:
        self.root = runs_root

    def folders(self) -> dict[str, Path]:
        """Run id -> folder, for every folder of the root that has a run.json (the fleet's
        folder aside: its orders are served by /api/orders)."""
        if not self.root.is_dir():
            return {}
        return {
            p.name: p
            for p in self.root.iterdir()
            if (p / "run.json").is_file() and not is_fleet_folder(p)
        }

    def folder(self, run_id: str) -> Path:
        found = self.folders().get(run_id)
        if found is None:
            raise ConsoleError(404, f"no run {run_id!r} on this server; GET /api/runs lists them")
        return found

    def recent(self) -> list[str]:
        """Run ids, newest first (by run.json's modification time), at most MAX_LISTED."""
        folders = self.folders()
        ids = sorted(folders, key=lambda i: (folders[i] / "run.json").stat().st_mtime)
        return ids[::-1][:MAX_LISTED]

    def summary(self, run_id: str) -> dict[str, Any]:
        """run.json's fields and result.json's (the `run --json` object) of a finished run; a
        run continued by `skillplan run --resume` whose trace has no end since is "running"."""
        folder = self.folder(run_id)
        meta = _read_json(folder / "run.json")
        result = _read_json(folder / "result.json")
        trace = self.trace(run_id)
        state = "done"
        if _resumed_since_end(trace):
            state = "running"
            steps = [r for r in trace if r.get("event") == "step"]
            result = {
                "status": None,
                "message": f"continued by skillplan run --resume: {len(steps)} steps committed "
                "so far (no end in the trace yet: running, or interrupted again)",
                "steps": steps,
            }
        elif not result:
            result = {
                "status": "interrupted",
                "message": "the run ended without result.json (crashed or killed); "
                f"continue it with: skillplan run --resume {folder}",
            }
        return {
            "id": run_id,
            "state": state,
            "scenario": meta.get("scenario"),
            "goal_text": meta.get("goal"),
            "backend": meta.get("backend"),
            **result,
            "keyframes": len(self.keyframes(run_id)),
            "video": self.video(run_id) is not None,
        }

    def trace(self, run_id: str) -> list[dict[str, Any]]:
        path = self.folder(run_id) / "trace.jsonl"
        if not path.is_file():
            return []
        lines = path.read_text(encoding="utf-8").splitlines()
        out = []
        for line in lines:
            try:
                out.append(json.loads(line))
            except json.JSONDecodeError:  # a line cut by a crash
                continue
        return out

    def keyframes(self, run_id: str) -> list[Path]:
        folder = self.folder(run_id) / "keyframes"
        return sorted(folder.glob("*.png")) if folder.is_dir() else []

    def keyframe(self, run_id: str, index: int) -> Path:
        frames = self.keyframes(run_id)
        if not 0 <= index < len(frames):
            raise ConsoleError(
                404, f"run {run_id!r} has {len(frames)} keyframes; ask for 0..{len(frames) - 1}"
            )
        return frames[index]

    def video(self, run_id: str) -> Path | None:
        return next(iter(sorted(self.folder(run_id).glob("*.mp4"))), None)


def _resumed_since_end(trace: list[dict[str, Any]]) -> bool:
    """Whether the trace's last resume came after its last end (a resume under way)."""
    last: dict[str, int] = {}
    for k, record in enumerate(trace):
        last[str(record.get("event"))] = k
    return last.get("resume", -1) > last.get("end", -1)


def _read_json(path: Path) -> dict[str, Any]:
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError):
        return {}
    return data if isinstance(data, dict) else {}
