"""A paced sim fleet keeps its pace within a step: its clock never runs ahead of the wall."""

from __future__ import annotations

import time
from pathlib import Path

import pytest

from planner import open_fleet
from planner.orders import OrderState
from planner.orders.fleet import TICK_S

PACE = 8.0  # simulated s per wall s at most


@pytest.mark.sim
def test_a_one_robot_drive_keeps_the_pace_of_the_fleet(tmp_path: Path) -> None:
    fleet = open_fleet("rotor_press", backend="sim", folder=tmp_path / "fleet")
    ahead: list[float] = []  # simulated s beyond the pace's, at each look
    fleet.start(pace=PACE)
    try:
        fleet.submit("go to warehouse")  # one drive: one step of ~13 s
        wall0, sim0 = time.monotonic(), fleet.now_s()
        for _ in range(1200):  # at most two minutes
            if fleet.order("o1").state.final:
                break
            ahead.append(fleet.now_s() - sim0 - PACE * (time.monotonic() - wall0))
            time.sleep(0.05)
    finally:
        fleet.close()
    assert fleet.order("o1").state is OrderState.DONE
    # a loaded machine only slows the clock; flat out it ran the drive in under a second
    assert ahead and max(ahead) <= PACE * TICK_S + 0.5
