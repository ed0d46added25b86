"""Fixtures for the app tests: a real `lightlab serve` on 127.0.0.1 and headless Chromium.

Chromium comes from the system (Debian's package, `apt-get install chromium`), driven by
the playwright Python package from PyPI; playwright's own browser download is never used.
Without Chromium the browser tests skip locally and fail under CI (env CI set).
"""
import os
import subprocess
import urllib.request

import pytest

from browserkit import wait_for_image  # noqa: F401  (used by the page fixture)

from lightlab.bench.browser import chromium_path, launch  # noqa: E402


def _missing(what):
    msg = (f"{what} is missing: apt-get install chromium "
           '(and pip install "lightlab[test]" for playwright)')
    if os.environ.get("CI"):
        pytest.fail(msg)
    pytest.skip(msg)


class Served:
    def __init__(self, proc, url, lines):
        self.proc, self.url, self.lines = proc, url, lines

    def get(self, path, timeout=10):
        with urllib.request.urlopen(self.url + path.lstrip("/"), timeout=timeout) as r:
            return r.read()

    def scene(self):
        import json
        return json.loads(self.get("lightlab/scene.json"))


def start_server(*extra, timeout=60):
    from lightlab.bench.classroom import spawn_serve
    return Served(*spawn_serve(*extra, timeout=timeout))


def stop_server(served):
    served.proc.terminate()
    try:
        served.proc.wait(timeout=10)
    except subprocess.TimeoutExpired:
        served.proc.kill()
        served.proc.wait(timeout=5)


@pytest.fixture(scope="module")
def served():
    pytest.importorskip("trame")
    s = start_server()
    yield s
    stop_server(s)


@pytest.fixture(scope="module")
def browser():
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        _missing("playwright")
    path = chromium_path()
    if path is None:
        _missing("chromium")
    with sync_playwright() as p:
        b = launch(p, timeout=20000)
        yield b
        b.close()


@pytest.fixture
def page(browser, served):
    ctx = browser.new_context(viewport={"width": 1280, "height": 860})
    pg = ctx.new_page()
    pg.set_default_timeout(15000)
    pg.goto(served.url)
    wait_for_image(pg)
    yield pg
    ctx.close()
