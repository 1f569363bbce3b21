"""`bench render`: child runs measured by wait4, the table of ratios, the command line."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import pytest

from planner.bench.sim.render import (
    Command,
    RenderBench,
    RunFigures,
    _sim_seconds,
    format_table,
    run_child,
)


def test_a_child_run_gives_its_own_peak_memory_and_times(tmp_path: Path) -> None:
    fig = run_child(("scenarios",), "lean", tmp_path / "c")
    assert fig.exit_code == 0 and fig.peak_rss_mb > 10 and fig.wall_s > 0 and fig.cpu_s > 0
    assert fig.sim_s is None and fig.rtf is None
    assert "rotor_press" in (tmp_path / "c" / "stdout").read_text()


def test_a_failing_child_names_its_command(tmp_path: Path) -> None:
    with pytest.raises(RuntimeError, match="skillplan plan no_such_scenario"):
        run_child(("plan", "no_such_scenario", "--goal", "x"), "lean", tmp_path / "c")


def test_simulated_seconds_are_the_worlds_not_the_steps_sum() -> None:
    steps = [{"sim_time_s": 1.5}, {"sim_time_s": 2.25}]  # two robots at once
    assert _sim_seconds(json.dumps({"steps": steps, "makespan_s": 2.25})) == 2.25
    assert _sim_seconds(json.dumps({"steps": steps})) == 3.75  # no makespan: the steps' sum
    assert _sim_seconds(json.dumps({"steps": [{"sim_time_s": 0.0}]})) is None  # symbolic
    assert _sim_seconds("not json") is None


def test_table_puts_the_settings_side_by_side_with_ratios() -> None:
    def fig(rss: float, wall: float) -> RunFigures:
        return RunFigures(rss, wall, wall / 2, 100.0, (1.0, 2.0), 0)

    video = Command("f --video", ("run",), rtf_target=">= 2x")
    bench = RenderBench(runs={"f --video": [(fig(1000, 200), fig(300, 40))]})
    bench.frames = {"before": (0.1, 0.2, 0.1, 0.2), "lean": (0.02, 0.1, 0.02, 0.1)}
    table = format_table(bench, [video])
    rss = next(line for line in table.splitlines() if line.startswith("peak RSS"))
    assert rss.split()[-3:] == ["1000", "300", "0.30"]
    rtf = next(line for line in table.splitlines() if line.startswith("real-time factor"))
    assert "0.50x" in rtf and "2.50x" in rtf and "5.00" in rtf and ">= 2x" in rtf
    frame = next(line for line in table.splitlines() if "480x360, wall" in line)
    assert "100.0" in frame and "20.0" in frame and "0.20" in frame
    assert "load 1.0->2.0" in table


def test_cli_parser_and_bad_repeat() -> None:
    from planner.cli.bench import render

    parser = argparse.ArgumentParser()
    render.add_parser(parser.add_subparsers())
    args = parser.parse_args(["render", "--no-video", "--repeat", "0"])
    assert args.no_video and args.scenario == "rotor_press"
    from domain.errors import BadInputError

    with pytest.raises(BadInputError, match="--repeat must be >= 1"):
        args.run(args)
