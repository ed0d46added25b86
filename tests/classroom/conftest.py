"""Fixtures for the classroom tests: real `lightlab serve --classroom` launchers on
127.0.0.1 (each session its own process) and headless Chromium (Debian's package,
driven by playwright; playwright's own browser download is never used).

Without Chromium or playwright the browser tests skip locally and fail under CI."""
import os

import pytest

from classroom_helpers import Student
from lightlab.bench.browser import chromium_path, launch


def _missing(what):
    msg = (f"{what} is missing: apt-get install chromium "
           '(and pip install "lightlab[test]" for playwright)')
    if os.environ.get("CI"):
        pytest.fail(msg)
    pytest.skip(msg)


@pytest.fixture(scope="module")
def browser():
    pytest.importorskip("trame")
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
def students(browser):
    made = []

    def make(url):
        s = Student(browser, url)
        made.append(s)
        return s
    yield make
    for s in made:
        s.close()
