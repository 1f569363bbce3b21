"""Fixtures of the console tests: the app under FastAPI's test client, and a real server on a
free loopback port driven by headless Chromium (Debian's chromium + chromium-driver, through
selenium). Without a browser the browser tests are skipped, except in CI (CI=true), where a
missing browser is a failure."""

from __future__ import annotations

import os
import shutil
import socket
import tempfile
import threading
import time
from collections.abc import Iterator
from pathlib import Path

import pytest
from fastapi.testclient import TestClient

from planner.console import Settings, create_app

ARTIFACTS = Path(__file__).resolve().parents[3] / "tmp" / "artifacts" / "console"
CHROMIUM_FLAGS = (
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--disable-dev-shm-usage",
)


@pytest.fixture
def runs_root(tmp_path: Path) -> Path:
    return tmp_path / "runs"


@pytest.fixture
def client(runs_root: Path) -> TestClient:
    return TestClient(create_app(Settings(runs_root=runs_root)))


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@pytest.fixture
def loopback_port() -> int:
    """A port free on 127.0.0.1 now."""
    return free_port()


class Gate:
    """A step gate that holds a run before plan step ``at`` (None: never) until released."""

    def __init__(self, at: int | None = None) -> None:
        self.at, self.reached, self.release = at, threading.Event(), threading.Event()

    def __call__(self, run_id: str, k: int) -> None:
        if k == self.at and not self.reached.is_set():
            self.reached.set()
            assert self.release.wait(60), "the test never released the run"


def serve(app: object) -> Iterator[str]:
    """A real uvicorn server of ``app`` on 127.0.0.1 (a free port) in a thread; yields its URL."""
    import uvicorn

    port = free_port()
    config = uvicorn.Config(
        app,  # type: ignore[arg-type]
        host="127.0.0.1",
        port=port,
        log_level="warning",
        timeout_graceful_shutdown=1,  # the page's open event streams are cut
    )
    srv = uvicorn.Server(config)
    thread = threading.Thread(target=srv.run, daemon=True)
    thread.start()
    deadline = time.monotonic() + 20
    while not srv.started:
        if time.monotonic() > deadline or not thread.is_alive():
            pytest.fail("the console server did not start")
        time.sleep(0.05)
    yield f"http://127.0.0.1:{port}"
    srv.should_exit = True
    thread.join(timeout=10)


@pytest.fixture
def server(runs_root: Path) -> Iterator[str]:
    """The console on a real server; yields its base URL."""
    yield from serve(create_app(Settings(runs_root=runs_root)))


@pytest.fixture
def gate() -> Iterator[Gate]:
    """The step gate of ``gated_server`` (set ``gate.at`` before a run starts)."""
    held = Gate()
    yield held
    held.release.set()


@pytest.fixture
def gated_server(runs_root: Path, gate: Gate) -> Iterator[str]:
    """The console on a real server whose runs pass ``gate`` before each step."""
    yield from serve(create_app(Settings(runs_root=runs_root), step_gate=gate))


def _binaries() -> tuple[str, str] | None:
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    driver = shutil.which("chromedriver")
    return (chromium, driver) if chromium and driver else None


@pytest.fixture
def browser(request: pytest.FixtureRequest) -> Iterator[object]:
    """Headless Chromium (selenium); saves a screenshot named after the test at teardown."""
    found = _binaries()
    if found is None:
        message = "chromium and chromium-driver are not installed (apt-get install chromium chromium-driver)"
        if os.environ.get("CI") == "true":
            pytest.fail(message)
        pytest.skip(message)
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    options.binary_location = found[0]
    for flag in CHROMIUM_FLAGS:
        options.add_argument(flag)
    profile = tempfile.mkdtemp(prefix="skillplan-chromium-")
    options.add_argument(f"--user-data-dir={profile}")
    options.add_argument("--window-size=1400,1100")
    driver = webdriver.Chrome(options=options, service=Service(found[1]))
    driver.implicitly_wait(0)
    try:
        yield driver
    finally:
        ARTIFACTS.mkdir(parents=True, exist_ok=True)
        driver.save_screenshot(str(ARTIFACTS / f"{request.node.name}.png"))
        driver.quit()
        shutil.rmtree(profile, ignore_errors=True)
