"""The console's plan pane says what the feasibility check ruled out, as `plan` lists it."""

from __future__ import annotations

from typing import Any

import pytest
from test_browser import by_css, open_console, type_goal, wait

pytestmark = pytest.mark.browser


def test_the_plan_pane_lists_what_the_check_ruled_out(browser: Any, server: str) -> None:
    from selenium.webdriver.support.ui import Select

    open_console(browser, server)
    Select(by_css(browser, "#scenario")).select_by_value("factory_small")
    wait(browser, lambda d: len(d.find_elements("css selector", "#map .robot")) == 2)
    type_goal(browser, "motor housing on packing table")
    out = wait(browser, lambda d: d.find_elements("css selector", "#plan .ruled-out"))
    assert "pr2: box4 (no IK)" in out[0].text
    robots = {
        r.get_attribute("data-robot") for r in browser.find_elements("css selector", "#map .route")
    }
    assert robots == {"little_helper"}  # the plan the run will make, not the PR2's
