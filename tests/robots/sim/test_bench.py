"""The primitives benchmark: its table and its physics measurement (the full run is a CLI)."""

from __future__ import annotations

import argparse
import math
from dataclasses import replace

import pytest
from sim_worlds import table_world

from planner.cli.bench import primitives as cmd_bench_primitives
from robots.sim.bench import PrimitivesBench, format_table, realtime_factor


def test_table_lists_every_robot_with_units() -> None:
    row = PrimitivesBench(
        "pr2", 64.0, (6.8e-4, 7.4e-4), (1.3e-4, 1.7e-4), (6e-3, 0.12), 1.0, 20, 1e-5
    )
    table = format_table([row, replace(row, robot="little_helper")])
    lines = table.splitlines()
    assert lines[0].split()[0] == "robot" and "target" in lines[1]
    assert lines[3].startswith("pr2") and lines[4].startswith("little_helper")
    assert "64x" in lines[3] and "0.13/0.17 ms" in lines[3] and "100% 20" in lines[3]


@pytest.mark.sim
def test_realtime_factor_of_a_small_scene() -> None:
    rtf = realtime_factor(table_world("little_helper"), sim_seconds=0.5)
    assert math.isfinite(rtf) and rtf > 0  # the figure itself is the benchmark's to print


def test_cli_parser() -> None:
    parser = argparse.ArgumentParser()
    cmd_bench_primitives.add_parser(parser.add_subparsers())
    args = parser.parse_args(["primitives", "--robot", "pr2", "--queries", "3"])
    assert args.robot == ["pr2"] and args.queries == 3 and args.run is cmd_bench_primitives.run
