"""The page's edges in headless Chromium: a goal half typed gets a hint, not the grammar; a name
the reading chose for the user holds Run back; the token is asked for once, a refused one is
said so and none stays in the address; on a phone (390x844) the PDDL dialog closes, the history
is a list of cards and the map's labels can be read."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from test_browser import by_css, open_console, type_goal, wait

from conftest import serve
from planner.console import Settings, create_app

pytestmark = pytest.mark.browser


@pytest.fixture
def token_server(runs_root: Path) -> Iterator[str]:
    yield from serve(create_app(Settings(runs_root=runs_root, token="s3cret")))


def test_a_half_typed_goal_gets_a_hint_and_a_chosen_name_blocks_run(
    browser: Any, server: str
) -> None:
    open_console(browser, server)
    type_goal(browser, "box")
    hint = wait(browser, lambda d: d.find_elements("css selector", "#resolution li.typing .hint"))
    assert hint[0].text == "keep typing: 'box' is not a goal yet (e.g. full rotor box on platform)"
    grammar = by_css(browser, "#resolution .grammar pre")
    assert not grammar.is_displayed()  # folded: one line shows, not the 15-line grammar
    assert browser.find_elements("css selector", "#resolution .error-text") == []
    type_goal(browser, "box1 on press")
    said = "'press' could be rotor_press_station or rotor_press_table: say which"
    wait(browser, lambda d: said in by_css(d, "#resolution").text)
    wait(browser, lambda d: by_css(d, "#plan-meta").text.startswith("solved"))
    assert not by_css(browser, "#run").is_enabled()
    assert by_css(browser, "#run-hint").text == "say which name you mean first"
    type_goal(browser, "box1 on press table")
    wait(browser, lambda d: by_css(d, "#run").is_enabled())


def test_the_token_is_asked_once_refused_said_so_and_not_kept_in_the_address(
    browser: Any, token_server: str
) -> None:
    browser.get(token_server + "/#token=wrong")
    dialog = wait(
        browser,
        lambda d: by_css(d, "#token-dialog") if by_css(d, "#token-dialog").is_displayed() else None,
    )
    assert "#token" not in browser.current_url
    assert "refused that token" in by_css(browser, "#token-message").text  # the address's one
    opened = browser.execute_script("return document.querySelectorAll('dialog[open]').length")
    assert opened == 1  # one question for every call the page made
    by_css(browser, "#token-input").send_keys("s3cret")
    by_css(browser, "#token-ok").click()
    wait(browser, lambda d: by_css(d, "#scenario").get_attribute("value") == "rotor_press")
    assert not dialog.is_displayed()
    wait(browser, lambda d: len(d.find_elements("css selector", "#map .robot")) == 1)
    assert "s3cret" not in browser.current_url


def test_on_a_phone_the_dialog_closes_history_is_cards_labels_read(
    browser: Any, server: str
) -> None:
    browser.set_window_size(390, 844)
    open_console(browser, server)
    type_goal(browser, "box1 on press table")
    run = by_css(browser, "#run")
    wait(browser, lambda d: run.is_enabled())
    browser.execute_script("arguments[0].scrollIntoView()", run)
    run.click()
    wait(browser, lambda d: by_css(d, "#run-status").text == "succeeded")
    row = wait(browser, lambda d: d.find_elements("css selector", "#history-table tbody tr"))
    width = browser.execute_script("return document.documentElement.clientWidth")
    box = row[0].rect
    assert box["x"] >= 0 and box["x"] + box["width"] <= width  # a card, no sideways scrolling
    assert by_css(browser, "#history-table thead").is_displayed() is False
    sizes = browser.execute_script(
        """const m = document.querySelector('#map');
        return Array.from(m.querySelectorAll('.label'), t => t.getBoundingClientRect().height);"""
    )
    assert min(sizes) >= 9  # [px] on screen; 0.16 m labels were 7 px tall
    pddl = by_css(browser, "#show-pddl")
    browser.execute_script("arguments[0].scrollIntoView()", pddl)
    pddl.click()
    close = wait(
        browser,
        lambda d: by_css(d, "#close-pddl") if by_css(d, "#pddl-dialog").is_displayed() else None,
    )
    r = close.rect
    height = browser.execute_script("return window.innerHeight")
    assert (
        r["x"] >= 0
        and r["x"] + r["width"] <= width
        and r["y"] >= 0
        and r["y"] + r["height"] <= height
    )
    close.click()
    wait(browser, lambda d: not by_css(d, "#pddl-dialog").is_displayed())


@pytest.fixture
def fleet_server(runs_root: Path) -> Iterator[str]:
    yield from serve(create_app(Settings(runs_root=runs_root, pace=4.0)))  # 4x real time


ROW = """const tr = document.querySelector(`#orders-table tr[data-id="${arguments[0]}"]`);
return tr && {state: tr.dataset.state, text: tr.innerText, eta: tr.querySelector('.eta').innerText,
  priority: tr.children[3].innerText};"""  # one read: the rows are redrawn twice a second


def order_row(driver: Any, oid: str) -> dict[str, str] | None:
    found: dict[str, str] | None = driver.execute_script(ROW, oid)
    return found


def test_orders_are_submitted_shown_with_eta_and_cancelled(browser: Any, fleet_server: str) -> None:
    open_console(browser, fleet_server)
    for goal, priority in (("box1 on press table", "0"), ("box2 on press table", "3")):
        type_goal(browser, goal)
        add = by_css(browser, "#order-add")
        wait(browser, lambda d, b=add: b.is_enabled())
        by_css(browser, "#order-priority").clear()
        by_css(browser, "#order-priority").send_keys(priority)
        add.click()
    o2 = wait(browser, lambda d: (r := order_row(d, "o2")) and r["eta"].startswith("in ") and r)
    assert o2["state"] in ("planned", "running") and o2["priority"] == "3"
    read_bars = "return Array.from(document.querySelectorAll('#gantt .bar'), b => b.dataset.orders)"
    wait(browser, lambda d: "o2" in d.execute_script(read_bars))  # merged into the schedule
    read_now = "return Number(document.querySelector('#gantt .now').dataset.now)"
    now = browser.execute_script(read_now)
    wait(browser, lambda d: d.execute_script(read_now) > now)  # the now line moves
    browser.execute_script(
        "document.querySelector('#orders-table tr[data-id=\"o1\"] button').click()"
    )
    o1 = wait(browser, lambda d: (r := order_row(d, "o1")) and r["state"] == "cancelled" and r)
    assert "cancelled by the operator" in o1["text"]
