"""The console in headless Chromium with one goal of each form typed into the goal box (rotor
press: one Little Helper, box1 and box2 rotor boxes and box3 a bag on the warehouse table): the
live resolution says what each means, the plan appears, and a goal no plan can meet shows the
relaxed check's refusal (the clause, the cause, the way out) before any plan."""

from __future__ import annotations

from typing import Any

import pytest
from selenium.common.exceptions import TimeoutException
from test_browser import by_css, open_console, type_goal, wait

pytestmark = pytest.mark.browser

TYPED = (  # (goal, words its live meaning shows, steps of its plan)
    ("clear the warehouse table", "nothing on warehouse_table", 18),
    ("box1 and box2 on the press table", "box1 on rotor_press_table; box2 on", 12),
    ("the little helper brings box1 to the press table", "by little_helper only", 6),
    ("box1 on the press table or the platform", "box1 on any of platform, rotor_press_table", 3),
    ("two boxes on the press table", "box2 on rotor_press_table", 12),
    ("a box on the press table and the other box on the platform", "any of box1, box2 on platform", 9),
)  # fmt: skip


READ = """return [
  Array.from(document.querySelectorAll('#resolution li.ok'), li => li.innerText).join(' '),
  document.querySelector('#plan-meta').innerText,
  document.querySelectorAll('#plan .steps li').length,
];"""  # one read of the page: the lists are redrawn as the typed goal resolves


def plan_of(driver: Any, meaning: str, steps: int) -> bool:
    shown, meta, listed = driver.execute_script(READ)
    return meaning in shown and meta.startswith("solved") and listed == steps


def test_one_goal_of_each_form_resolves_and_plans(browser: Any, server: str) -> None:
    open_console(browser, server)
    for text, meaning, steps in TYPED:
        type_goal(browser, text)
        try:
            wait(browser, lambda d, m=meaning, n=steps: plan_of(d, m, n))
        except TimeoutException:
            raise AssertionError(f"{text}: {browser.execute_script(READ)}") from None
    type_goal(browser, "a box on the platform and the other box on the platform")
    refused = wait(browser, lambda d: d.find_elements("css selector", "#resolution li.refused"))
    assert refused[0].get_attribute("data-cause") == "capacity"
    assert "platform holds one object of that size; the goal puts two there" in refused[0].text
    assert "Put some of them elsewhere" in refused[0].text
    wait(browser, lambda d: by_css(d, "#plan-meta").text.startswith("unsolvable"))
