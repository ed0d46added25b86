"""Image and state helpers for the classroom browser tests (see tests/app/test_browser.py
for the thresholds: a change is > 1% of the view's pixels off by > 8 of 255)."""
import json
import time

from lightlab.bench.browser import changed_fraction, view_shot as shot  # noqa: F401
from lightlab.bench.classroom import IMAGE_JS, session_get, session_of, session_scene  # noqa: F401

TETRA_PLY = """ply
format ascii 1.0
element vertex 4
property float x
property float y
property float z
element face 4
property list uchar int vertex_indices
end_header
0 0 0
1 0 0
0 1 0
0 0 1
3 0 2 1
3 0 1 3
3 0 3 2
3 1 2 3
"""

CHANGED_FRACTION = 0.01


def wait_changed(pg, before, timeout=20.0):
    t0, f = time.monotonic(), 0.0
    while time.monotonic() - t0 < timeout:
        now = shot(pg)
        f = changed_fraction(before, now)
        if f > CHANGED_FRACTION:
            return now
        time.sleep(0.15)
    raise AssertionError(f"the view did not change within {timeout}s (changed fraction {f:.4f})")


def settle(pg, timeout=20.0):
    """Hide the timing overlay; wait for an image that stays the same; return it."""
    pg.add_style_tag(content="#lightlab-status { display: none !important; }")
    try:        # first a frame of the view's own size (not one scaled into it) ...
        pg.wait_for_function("() => { const i = document.querySelector('#lightlab-view img');"
                             " return !i || Math.abs(i.naturalWidth - i.clientWidth) <= 1"
                             " && Math.abs(i.naturalHeight - i.clientHeight) <= 1 }",
                             timeout=timeout * 1000)
    except Exception:
        pass                                    # a scaled image is fine once it is stable
    # ... then the same picture three times over 1.2 s (the server re-pushes its last
    # frame a few times after a page connects: serve.py's _fresh_image)
    t0, last, same = time.monotonic(), shot(pg), 0
    while time.monotonic() - t0 < timeout:
        time.sleep(0.4)
        now = shot(pg)
        same = same + 1 if changed_fraction(last, now) == 0.0 else 0
        if same >= 3:
            return now
        last = now
    raise AssertionError("the view never settled")


def set_state(pg, key, value_js):
    pg.evaluate(f"() => window.trame.state.set({json.dumps(key)}, {value_js})")


def wait_health(launcher, pred, timeout=30.0):
    t0 = time.monotonic()
    h = None
    while time.monotonic() - t0 < timeout:
        h = launcher.health()
        if pred(h):
            return h
        time.sleep(0.25)
    raise AssertionError(f"launcher health never matched: {h}")


class Student:
    """One browser context = one student = one session."""

    def __init__(self, browser, url):
        self.ctx = browser.new_context(viewport={"width": 1100, "height": 760})
        self.page = self.ctx.new_page()
        self.page.set_default_timeout(20000)
        self.errors, self.bad = [], []
        self.page.on("pageerror", lambda e: self.errors.append(str(e)))
        self.page.on("response", lambda r: r.status >= 400 and self.bad.append((r.status, r.url)))
        self.url = url

    def open(self, timeout=90000):
        self.page.goto(self.url)
        self.page.wait_for_function(IMAGE_JS, timeout=timeout)
        self.info = session_of(self.page)
        return self

    def close(self):
        try:
            self.ctx.close()
        except Exception:
            pass


