"""``skillplan bench render``: what rendering costs a run, the settings before issue 13 against
the lean ones, side by side in one run.

Figures:

* peak resident memory [MB] of whole ``skillplan run`` commands, each a child process
  (``os.wait4`` gives that child's own ``ru_maxrss``; ffmpeg, a grandchild, is not counted):
  a sim run with keyframes, the same run with rendering off, a symbolic run;
* the time of one video frame (480 x 360, the camera following a robot) and one ``skillplan
  render`` picture (1280 x 720, the overview), drawn in this process with each setting;
* the real-time factor of a ``--video`` run: the world's simulated seconds (the run's
  makespan: robots working at once count once) over the command's wall time, with the 1-minute load average before and after it (the machine
  is shared: quiet it, repeat with ``repeat``); and, steadier on a busy machine, simulated
  seconds per CPU second of the run (its threads and ffmpeg included).

The settings are chosen per child with ``SKILLPLAN_RENDER`` (``before``, ``lean``, ``off``).
"""

from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from robots.sim.sensing.render import make_renderer, overview_camera
from robots.sim.sensing.video import SIZE, Recorder
from robots.sim.world.offscreen import BEFORE, ENV, LEAN, RenderSettings
from robots.sim.world.scene import Scene

Progress = Callable[[str], None]
_ENTRY = "import sys; from planner.cli import main; sys.exit(main())"
MB = 1024.0  # ru_maxrss is in KiB on Linux


@dataclass(frozen=True)
class RunFigures:
    """One child run: peak_rss_mb [MB], wall_s [s], cpu_s: user + system CPU [s] of the child,
    its threads and its waited-for children (ffmpeg), sim_s: simulated seconds (None: no
    physics), load: 1-minute load average before and after, exit_code."""

    peak_rss_mb: float
    wall_s: float
    cpu_s: float
    sim_s: float | None
    load: tuple[float, float]
    exit_code: int

    @property
    def rtf(self) -> float | None:
        """Real-time factor: simulated over wall seconds."""
        return None if self.sim_s is None else self.sim_s / self.wall_s

    @property
    def sim_per_cpu(self) -> float | None:
        """Simulated seconds per CPU second: the real-time factor one idle core would give."""
        return None if self.sim_s is None else self.sim_s / self.cpu_s


@dataclass(frozen=True)
class Command:
    """A ``skillplan`` command line whose figures the bench takes; ``{dir}`` in an argument is
    replaced by a fresh folder per run."""

    label: str
    argv: tuple[str, ...]
    modes: tuple[str, str] = ("before", "lean")  # SKILLPLAN_RENDER for the two columns
    rss_target: str = ""  # e.g. "< 400 MB", shown beside the peak memory
    rtf_target: str = ""  # e.g. ">= 2x", shown beside the real-time factor


def run_child(argv: Sequence[str], mode: str, workdir: Path) -> RunFigures:
    """Run ``skillplan ARGV`` in a child with ``SKILLPLAN_RENDER=mode``; its own peak RSS."""
    workdir.mkdir(parents=True, exist_ok=True)
    args = [a.replace("{dir}", str(workdir)) for a in argv]
    env = {**os.environ, ENV: mode}
    env.setdefault("MUJOCO_GL", "egl")
    load0 = os.getloadavg()[0]
    with (workdir / "stdout").open("wb") as out, (workdir / "stderr").open("wb") as err:
        t = time.perf_counter()
        proc = subprocess.Popen(
            [sys.executable, "-c", _ENTRY, *args], env=env, stdout=out, stderr=err
        )
        _, status, usage = os.wait4(proc.pid, 0)
        wall = time.perf_counter() - t
    proc.returncode = code = os.waitstatus_to_exitcode(status)
    if code != 0:
        tail = (workdir / "stderr").read_text(errors="replace")[-800:]
        raise RuntimeError(f"skillplan {' '.join(args)} exited with {code} ({mode}):\n{tail}")
    sim = _sim_seconds((workdir / "stdout").read_text())
    cpu = usage.ru_utime + usage.ru_stime
    return RunFigures(usage.ru_maxrss / MB, wall, cpu, sim, (load0, os.getloadavg()[0]), code)


def _sim_seconds(stdout: str) -> float | None:
    """The world's simulated seconds of a ``--json`` run result: its makespan (two robots at
    work for 10 s are 10 simulated seconds, not 20; the steps' sum when the result has no
    makespan), None if not a sim run."""
    try:
        result = json.loads(stdout)
        steps = result.get("steps", [])
    except (json.JSONDecodeError, AttributeError):
        return None
    times = [s.get("sim_time_s") for s in steps]
    if not times or any(t is None for t in times) or sum(times) <= 0.0:
        return None  # symbolic: no simulated time
    span = result.get("makespan_s")
    return float(span) if isinstance(span, int | float) and span > 0 else float(sum(times))


def frame_times(
    scene: Scene, settings: RenderSettings, frames: int = 12
) -> tuple[float, float, float, float]:
    """Median wall time [s] of a video frame (480 x 360, following the first robot, at the
    settings' video quality) and of a ``render -o`` picture (1280 x 720, the overview, still
    quality) of ``scene`` with ``settings``; then the mean CPU time [s] of each (the renderer's
    threads included: steadier than wall time on a busy machine)."""
    rec = Recorder(scene, None, None, settings)
    rec.focus = sorted(scene.robots)[0]
    out: list[float] = []
    cpu: list[float] = []
    shots = (
        (SIZE, rec.camera(), settings.video),
        ((1280, 720), overview_camera(scene, 1280, 720), settings.still),
    )
    for (w, h), cam, quality in shots:
        renderer = make_renderer(scene.model, w, h, settings, quality)
        renderer.update_scene(scene.data, camera=cam)
        renderer.render()  # the first frame compiles shaders
        times = []
        c0 = time.process_time()
        for _ in range(frames):
            t = time.perf_counter()
            renderer.update_scene(scene.data, camera=cam)
            renderer.render()
            times.append(time.perf_counter() - t)
        cpu.append((time.process_time() - c0) / frames)
        renderer.close()
        out.append(statistics.median(times))
    rec.close()
    return out[0], out[1], cpu[0], cpu[1]


@dataclass
class RenderBench:
    """Every figure, in the two columns (before, lean)."""

    runs: dict[str, list[tuple[RunFigures, RunFigures]]] = field(default_factory=dict)
    frames: dict[str, tuple[float, float, float, float]] = field(default_factory=dict)


def run_bench(
    commands: Sequence[Command],
    frame_scene: Callable[[], Scene] | None,
    repeat: int = 1,
    progress: Progress | None = None,
    workdir: Path | None = None,
) -> RenderBench:
    """Each command ``repeat`` times under its two modes (alternating, so that load drifts
    touch both columns alike), then frame times with BEFORE and LEAN on ``frame_scene()``."""
    say = progress or (lambda _msg: None)
    root = workdir or Path(tempfile.mkdtemp(prefix="skillplan-bench-render-"))
    bench = RenderBench()
    for c in commands:
        for k in range(repeat):
            pair = []
            for col, mode in enumerate(c.modes):
                say(f"{c.label} [{mode}] run {k + 1}/{repeat} (load {os.getloadavg()[0]:.1f})")
                fig = run_child(c.argv, mode, root / f"{_slug(c.label)}-{col}{mode}-{k}")
                say(
                    f"  {fig.peak_rss_mb:.0f} MB, {fig.wall_s:.1f} s, CPU {fig.cpu_s:.1f} s"
                    + _rtf_text(fig)
                )
                pair.append(fig)
            bench.runs.setdefault(c.label, []).append((pair[0], pair[1]))
    if frame_scene is not None:
        scene = frame_scene()
        for s in (BEFORE, LEAN):
            say(f"frame times [{s.name}]")
            bench.frames[s.name] = frame_times(scene, s)
    return bench


def _rtf_text(fig: RunFigures) -> str:
    return "" if fig.rtf is None else f", {fig.sim_s:.1f} simulated s, {fig.rtf:.2f}x real time"


def _slug(text: str) -> str:
    return "".join(ch if ch.isalnum() else "_" for ch in text)[:40]


def format_table(bench: RenderBench, commands: Sequence[Command]) -> str:
    """Figures per row, the two settings side by side and their ratio (medians over repeats)."""
    rows: list[tuple[str, float | None, float | None, str, str]] = []
    for c in commands:
        pairs = bench.runs.get(c.label, [])
        if not pairs:
            continue
        a, b = ([p[i] for p in pairs] for i in (0, 1))
        tag = f" [{c.modes[0]} / {c.modes[1]}]" if c.modes != ("before", "lean") else ""
        rows.append(
            (f"peak RSS [MB]: {c.label}{tag}", *_med(a, b, "peak_rss_mb"), "%.0f", c.rss_target)
        )
        rows.append((f"wall [s]: {c.label}", *_med(a, b, "wall_s"), "%.1f", ""))
        rows.append((f"CPU [s]: {c.label}", *_med(a, b, "cpu_s"), "%.1f", ""))
        if a[0].rtf is not None:
            rows.append((f"real-time factor: {c.label}", *_med(a, b, "rtf"), "%.2fx", c.rtf_target))
            rows.append(
                (f"simulated s per CPU s: {c.label}", *_med(a, b, "sim_per_cpu"), "%.2f", "")
            )
    frame_rows = (
        "video frame 480x360, wall [ms]",
        "render -o 1280x720, wall [ms]",
        "video frame 480x360, CPU [ms]",
        "render -o 1280x720, CPU [ms]",
    )
    for i, what in enumerate(frame_rows):
        if bench.frames:
            before, lean = bench.frames.get("before"), bench.frames.get("lean")
            rows.append((what, _ms(before, i), _ms(lean, i), "%.1f", ""))
    width = max(len(r[0]) for r in rows) if rows else 10
    head = f"{'figure':<{width}} {'before':>9} {'lean':>9} {'lean/before':>11}  target"
    lines = [head, "-" * len(head)]
    for name, x, y, fmt, target in rows:
        ratio = f"{y / x:.2f}" if x and y is not None else "-"
        lines.append(f"{name:<{width}} {_fmt(fmt, x):>9} {_fmt(fmt, y):>9} {ratio:>11}  {target}")
    lines.extend(_loads(bench))
    return "\n".join(lines)


def _med(a: list[RunFigures], b: list[RunFigures], attr: str) -> tuple[float | None, float | None]:
    def med(figs: list[RunFigures]) -> float | None:
        values = [getattr(f, attr) for f in figs]
        return None if None in values else statistics.median(values)

    return med(a), med(b)


def _ms(pair: tuple[float, ...] | None, i: int) -> float | None:
    return None if pair is None else 1e3 * pair[i]


def _fmt(fmt: str, value: float | None) -> str:
    return "-" if value is None else fmt % value


def _loads(bench: RenderBench) -> list[str]:
    """Per run with physics: the real-time factors and the load around each (shared machine)."""
    out = []
    for label, pairs in bench.runs.items():
        if pairs[0][0].rtf is None:
            continue
        for k, (a, b) in enumerate(pairs):
            out.append(
                f"  {label} run {k + 1}: before {a.rtf:.2f}x (load {a.load[0]:.1f}->{a.load[1]:.1f}),"
                f" lean {b.rtf:.2f}x (load {b.load[0]:.1f}->{b.load[1]:.1f})"
            )
    return (
        ["", "real-time factor per run, 1-minute load average before->after:", *out] if out else []
    )
