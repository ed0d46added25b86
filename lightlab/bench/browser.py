"""Headless Chromium for the browser benches and tests: Debian's /usr/bin/chromium driven
by the playwright package (playwright's own browser download is never used)."""
from __future__ import annotations

import io
import os
import shutil

import numpy as np

CHROMIUM_ARGS = ["--no-sandbox", "--disable-gpu", "--disable-background-networking",
                 "--disable-component-update", "--disable-sync", "--no-first-run"]
CHANGED_LEVEL = 8            # a pixel "changed" when a channel moved by more than this
# The lab's view as the page shows it: the browser-drawn canvas, or the server's image
# (lightlab serve --server-render).
VIEW = "#lightlab-view canvas, #lightlab-view img"
VIEW_READY_JS = """() => {
  const v = window.lightlabView;
  if (v && v.ready && v.drawn.length) return true;
  const i = document.querySelector('#lightlab-view img');
  return !!(i && i.complete && i.naturalWidth > 0);
}"""


def chromium_path():
    """The system Chromium, or None."""
    for name in ("chromium", "chromium-browser"):
        p = shutil.which(name)
        if p:
            return p
    return "/usr/bin/chromium" if os.path.exists("/usr/bin/chromium") else None


def launch(playwright, **kw):
    """A headless Chromium browser from a started sync or async playwright."""
    return playwright.chromium.launch(executable_path=chromium_path(), args=CHROMIUM_ARGS, **kw)


def png_array(png: bytes) -> np.ndarray:
    """PNG bytes -> (H, W, 3) int array."""
    from PIL import Image
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).astype(int)


def view_shot(pg, selector=VIEW) -> np.ndarray:
    """The element as the page shows it (a Playwright screenshot), as an int array."""
    return png_array(pg.locator(selector).screenshot(animations="disabled"))


def changed_fraction(a, b, level=CHANGED_LEVEL) -> float:
    """Fraction of pixels where some channel differs by more than `level` (1.0 when
    the sizes differ)."""
    if a.shape != b.shape:
        return 1.0
    return float((np.abs(a - b).max(axis=2) > level).mean())
