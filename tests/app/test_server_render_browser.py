"""`lightlab serve --server-render` in real headless Chromium: the server's pictures follow a
slider change with one render per change and no stale frame left on screen.

Threshold: the page's picture (JPEG) against `lightlab render` of the same scene.json at
its size: at most 2 % of the pixels off by more than 24 levels, mean |difference| under 3.
"""
import json
import time
import urllib.request

import numpy as np
import pytest


class Served:
    def __init__(self, proc, url, _lines):
        self.proc, self.url = proc, url

    def get(self, path):
        with urllib.request.urlopen(self.url + path, timeout=10) as r:
            return r.read()


@pytest.fixture(scope="module")
def server_render():
    pytest.importorskip("trame")
    from lightlab.bench.classroom import spawn_serve
    s = Served(*spawn_serve("--server-render"))
    yield s
    s.proc.terminate()
    try:
        s.proc.wait(timeout=10)
    except Exception:
        s.proc.kill()


def health(served):
    with urllib.request.urlopen(served.url + "lightlab/health", timeout=10) as r:
        return json.loads(r.read())


def quiet_picture(pg, served, timeout=30.0):
    """The picture once the server rendered nothing new for 1 s and the image is stable."""
    from lightlab.bench.browser import view_shot
    t0, last, seen = time.monotonic(), None, None
    while time.monotonic() - t0 < timeout:
        h = health(served)
        img = view_shot(pg, "#lightlab-view img")
        if not h["pending"] and h["renders"] == seen and last is not None \
                and np.array_equal(img, last):
            return img, h["renders"]
        last, seen = img, h["renders"]
        time.sleep(1.0)
    raise AssertionError("the server's picture never settled")


def as_rendered(served, img):
    from lightlab.app.scene.model import AppScene
    from lightlab.app.view.render import render_scene
    H, W = img.shape[:2]
    ref = render_scene(AppScene.from_dict(json.loads(served.get("lightlab/scene.json"))),
                       (W, H)).astype(int)
    d = np.abs(img.astype(int) - ref)
    return float((d.max(axis=2) > 24).mean()), float(d.mean())


def test_a_change_is_one_render_and_the_picture_is_the_new_one(browser, server_render):
    served = server_render
    ctx = browser.new_context(viewport={"width": 1100, "height": 800})
    pg = ctx.new_page()
    try:
        pg.goto(served.url)
        pg.wait_for_selector("#lightlab-view img", timeout=60000)
        pg.add_style_tag(content="#lightlab-status { display: none !important; }")
        before, r0 = quiet_picture(pg, served)
        pg.evaluate("() => window.trame.state.set('l0_diffuse_1', 0.05)")
        deadline = time.monotonic() + 30
        while json.loads(served.get("lightlab/scene.json"))["lights"][0]["diffuse"][1] != 0.05:
            assert time.monotonic() < deadline, "the change never reached the server"
            time.sleep(0.1)
        after, r1 = quiet_picture(pg, served)
        assert r1 - r0 == 1, f"{r1 - r0} renders for one change"
        assert float((np.abs(after.astype(int) - before).max(axis=2) > 8).mean()) > 0.05
        off, mean = as_rendered(served, after)
        print(f"\nserver picture vs lightlab render: {100 * off:.2f}% off by > 24, mean {mean:.2f}")
        assert off <= 0.02 and mean < 3.0
    finally:
        ctx.close()
