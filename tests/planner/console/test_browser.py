"""The console in headless Chromium against a real server on a loopback port: a goal's
resolution and plan as it is typed, a symbolic run to "succeeded" while the map updates, a
malformed upload's error, the page on a phone. Each test leaves a screenshot in
tmp/artifacts/console/ (conftest.py)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

pytestmark = pytest.mark.browser
WAIT_S = 30


def wait(driver: Any, condition: Any) -> Any:
    """Poll ``condition(driver)`` until it is truthy; an element the page redrew between being
    found and being read (stale) is found again at the next poll."""
    from selenium.common.exceptions import StaleElementReferenceException
    from selenium.webdriver.support.ui import WebDriverWait

    return WebDriverWait(
        driver, WAIT_S, poll_frequency=0.05, ignored_exceptions=(StaleElementReferenceException,)
    ).until(condition)


def by_css(driver: Any, selector: str) -> Any:
    return driver.find_element("css selector", selector)


def open_console(driver: Any, server: str) -> None:
    driver.get(server + "/")
    wait(driver, lambda d: by_css(d, "#scenario").get_attribute("value") == "rotor_press")
    wait(driver, lambda d: len(d.find_elements("css selector", "#map .robot")) == 1)


def type_goal(driver: Any, text: str) -> None:
    box = by_css(driver, "#goal")
    box.clear()
    box.send_keys(text)


def test_typed_goal_shows_its_resolution_and_plan(browser: Any, server: str) -> None:
    open_console(browser, server)
    type_goal(browser, "box on press table and go to the wearhouse")
    bad = wait(browser, lambda d: d.find_elements("css selector", "#resolution li.bad"))
    assert "unknown word: wearhouse" in bad[0].text
    type_goal(browser, "box on press table")
    ok = wait(browser, lambda d: d.find_elements("css selector", "#resolution li.ok"))
    assert "any of box1, box2 on rotor_press_table" in ok[0].text
    assert "box → box1, box2" in ok[0].text  # the ambiguous name, with its candidates
    steps = wait(browser, lambda d: d.find_elements("css selector", "#plan .steps li"))
    assert len(steps) == 6 and steps[0].text.startswith("drive_to_station(station=warehouse")
    assert "solved" in by_css(browser, "#plan-meta").text
    routes = browser.find_elements("css selector", "#map .route")
    assert [r.get_attribute("data-robot") for r in routes] == ["little_helper"]


def test_symbolic_run_succeeds_while_the_map_updates(browser: Any, server: str) -> None:
    open_console(browser, server)
    type_goal(browser, "box1 on press table")
    run = by_css(browser, "#run")
    wait(browser, lambda d: run.is_enabled())
    robot = by_css(browser, "#map .robot")
    start = (float(robot.get_attribute("data-x")), float(robot.get_attribute("data-y")))
    renders = int(by_css(browser, "#map").get_attribute("data-renders"))
    run.click()
    wait(browser, lambda d: by_css(d, "#run-status").text == "succeeded")
    # one map update per world event: after the plan and after each of the six steps, and the end
    assert int(by_css(browser, "#map").get_attribute("data-renders")) >= renders + 8
    robot = by_css(browser, "#map .robot")
    end = (float(robot.get_attribute("data-x")), float(robot.get_attribute("data-y")))
    assert end != start and robot.get_attribute("data-station") == "rotor_press_station"
    row = by_css(browser, '#world-table tr[data-id="box1"]')
    assert "on rotor_press_table" in row.text
    log = by_css(browser, "#log").text
    assert log.count("✓ place(") == 2 and "end: succeeded goal reached" in log
    wait(browser, lambda d: by_css(d, "#history-table tbody tr .badge").text == "succeeded")


def test_malformed_upload_shows_the_error(browser: Any, server: str, tmp_path: Path) -> None:
    open_console(browser, server)
    bad = tmp_path / "broken.toml"
    bad.write_text(
        '[scenario]\nname = "broken"\n\n[[stations]]\nid = "a"\nlabel = "a"\npose = [1.0]\n'
    )
    by_css(browser, "#upload").send_keys(str(bad))
    error = wait(
        browser,
        lambda d: by_css(d, "#upload-error") if by_css(d, "#upload-error").is_displayed() else None,
    )
    assert error.text.startswith("broken.toml was refused: broken.toml")
    assert "pose" in error.text
    assert by_css(browser, "#scenario").get_attribute("value") == "rotor_press"


def test_console_reads_on_a_phone(browser: Any, server: str) -> None:
    browser.set_window_size(390, 1600)
    open_console(browser, server)
    type_goal(browser, "box on press table")
    wait(browser, lambda d: len(d.find_elements("css selector", "#plan .steps li")) == 6)
    overflow = browser.execute_script(
        "return document.documentElement.scrollWidth - document.documentElement.clientWidth"
    )
    assert overflow <= 0  # nothing wider than the screen
    goal, world_map = by_css(browser, ".goal"), by_css(browser, ".map")
    assert world_map.location["y"] > goal.location["y"]  # one column: the goal first
