"""Nothing lost: a fleet killed with SIGKILL mid-run continues its orders when reopened."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from domain.errors import BadInputError
from planner import open_fleet, open_session
from planner.bench.orders import count_lost
from planner.orders import OrderState

CHILD = textwrap.dedent(
    """
    import sys, time
    from pathlib import Path
    from planner import open_fleet

    fleet = open_fleet("factory_trio", robot="pr2", backend="symbolic", folder=Path(sys.argv[1]))
    for goal in sys.argv[2:]:
        fleet.submit(goal)

    def hold(event):  # the second order is under way: say so, then wait to be killed
        if event.order == "o2" and event.state.value == "running":
            print("running", flush=True)
            time.sleep(120)

    fleet.subscribe(hold)
    fleet.run_until_idle()
    print("finished", flush=True)
    """
)
GOALS = [
    "full rotor box on packing table",
    "motor housing on assembly table",
    "screw box on press table",
    "finished pump on warehouse table",
]


def test_orders_queued_and_running_at_a_kill_9_all_end_done_after_a_restart(tmp_path: Path) -> None:
    folder = tmp_path / "fleet"
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)}
    child = subprocess.Popen(
        [sys.executable, "-c", CHILD, str(folder), *GOALS],
        stdout=subprocess.PIPE,
        text=True,
        env=env,
    )
    try:
        assert child.stdout is not None
        assert child.stdout.readline().strip() == "running"
        child.send_signal(signal.SIGKILL)
    finally:
        child.wait(timeout=60)
    assert child.returncode == -signal.SIGKILL

    fleet = open_fleet("factory_trio", backend="symbolic", folder=folder, resume=True)
    try:
        before = {o.id: o.state for o in fleet.orders()}
        assert sorted(before) == ["o1", "o2", "o3", "o4"]
        assert OrderState.QUEUED in before.values() and before["o2"] is OrderState.RUNNING
        fleet.run_until_idle()
        assert [o.state for o in fleet.orders()] == [OrderState.DONE] * 4
        assert count_lost(fleet) == (0, 0)
        assert fleet.submit("packing box on press table").id == "o5"  # numbering goes on
    finally:
        fleet.close()


def test_the_folder_of_a_single_run_is_not_resumed_as_a_fleet(tmp_path: Path) -> None:
    open_session("rotor_press").run("box1 on press table", backend="symbolic", run_dir=tmp_path)
    with pytest.raises(BadInputError, match="not of a fleet") as refused:
        open_fleet("rotor_press", folder=tmp_path, resume=True)
    assert f"skillplan run --resume {tmp_path}" in str(refused.value)
