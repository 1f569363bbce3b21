"""A run in headless Chromium, held at a step by the server's step gate: Run is not offered
again while it goes on, a reload reattaches to it (Stop works), the plan's step marks and the
robot cards follow each robot's own steps by plan index, the summary on top says how it ended,
and the routes are gone once it has."""

from __future__ import annotations

import re
from typing import Any

import pytest
from test_browser import by_css, open_console, type_goal, wait

from conftest import Gate

pytestmark = pytest.mark.browser
TWO_ROBOTS = "box1 on assembly table and box2 on packing table"  # factory_small: 10 steps


def classes(driver: Any, selector: str) -> dict[str, str]:
    """data-step -> class of the plan's step items."""
    script = f"""return Object.fromEntries(Array.from(document.querySelectorAll('{selector}'),
        li => [li.dataset.step, li.className]));"""
    found: dict[str, str] = driver.execute_script(script)
    return found


def test_reload_during_a_run_reattaches_and_stop_works(
    browser: Any, gated_server: str, gate: Gate
) -> None:
    gate.at = 3
    open_console(browser, gated_server)
    type_goal(browser, "box1 on press table")
    run = by_css(browser, "#run")
    wait(browser, lambda d: run.is_enabled())
    run.click()
    assert gate.reached.wait(30)
    wait(browser, lambda d: by_css(d, "#stop").is_enabled())
    assert not by_css(browser, "#run").is_enabled()  # no second run while this one goes on
    browser.refresh()
    wait(browser, lambda d: by_css(d, "#run-status").text == "running")
    assert by_css(browser, "#goal").get_attribute("value") == "box1 on press table"
    marks = wait(browser, lambda d: (m := classes(d, "#plan .steps li")).get("2") and m)
    assert [marks[k] for k in ("1", "2")] == ["done", "done"]  # replayed from the first event
    assert not by_css(browser, "#run").is_enabled()
    by_css(browser, "#stop").click()
    wait(browser, lambda d: "stop requested" in by_css(d, "#log").text)
    gate.release.set()
    wait(browser, lambda d: by_css(d, "#run-status").text == "stopped")
    summary = by_css(browser, "#run-summary").text
    assert "stopped by the operator after step 2" in summary
    assert "not met: on(box1, rotor_press_table)" in summary
    # the run has ended: its routes go (the map redraws on the run's last event)
    wait(browser, lambda d: d.find_elements("css selector", "#map .route") == [])
    wait(browser, lambda d: by_css(d, "#history-table tbody tr .badge").text == "stopped")


def test_two_robots_marks_follow_plan_index_per_robot(
    browser: Any, gated_server: str, gate: Gate
) -> None:
    # the plan: Little Helper 1-4, 8, 9; PR2 5-7, 10 (its drive in waits for the Little Helper to
    # leave the warehouse). Held before 9 (at 68.3 s): 1-6 and 8 have ended, the PR2's 7 runs
    gate.at = 9
    open_console(browser, gated_server)
    select = by_css(browser, "#scenario")
    browser.execute_script(
        "arguments[0].value = 'factory_small'; arguments[0].dispatchEvent(new Event('change'))",
        select,
    )
    wait(browser, lambda d: len(d.find_elements("css selector", "#map .robot")) == 2)
    type_goal(browser, TWO_ROBOTS)
    run = by_css(browser, "#run")
    wait(browser, lambda d: run.is_enabled())
    run.click()
    assert gate.reached.wait(30)
    # the events reach the page after the gate holds: wait for step 8's end, not only its start
    lh_step_8_ended = re.compile(r"step 5/6: .*succeeded", re.S)
    wait(
        browser,
        lambda d: lh_step_8_ended.search(by_css(d, '.robot-now[data-robot="little_helper"]').text),
    )
    done = {k for k, c in classes(browser, "#plan .steps li").items() if c == "done"}
    assert done == {"1", "2", "3", "4", "5", "6", "8"}  # by plan index, not by how many ended
    pr2 = wait(browser, lambda d: by_css(d, '.robot-now[data-robot="pr2"]').text)
    helper = wait(browser, lambda d: by_css(d, '.robot-now[data-robot="little_helper"]').text)
    assert "step 3/4: drive_to_station(station=assembly" in pr2
    assert "step 5/6: pick(object=box2" in helper and "succeeded" in helper
    gate.release.set()
    wait(browser, lambda d: by_css(d, "#run-status").text == "succeeded")
    marks = classes(browser, "#plan .steps li")
    assert set(marks.values()) == {"done"} and len(marks) == 10
    assert "succeeded" in by_css(browser, '.robot-now[data-robot="pr2"]').text
    assert "step 4/4" in by_css(browser, '.robot-now[data-robot="pr2"]').text
    wait(browser, lambda d: d.find_elements("css selector", "#map .route") == [])


def test_a_failed_step_stays_in_the_summary_after_the_replan(browser: Any, server: str) -> None:
    open_console(browser, server)
    type_goal(browser, "box1 on press table")
    run = by_css(browser, "#run")
    wait(browser, lambda d: run.is_enabled())
    by_css(browser, "#faults").send_keys("grasp_slip@2")
    by_css(browser, "#seed").clear()
    by_css(browser, "#seed").send_keys("1")
    run.click()
    wait(browser, lambda d: by_css(d, "#run-status").text == "succeeded")
    summary = by_css(browser, "#run-summary").text
    assert "1 fault · 1 replan" in summary and "goal reached" in summary
    assert "✗ [little_helper] pick(object=box1" in summary  # the plan card shows the new plan
