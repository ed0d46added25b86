"""A browser without WebGL (headless Chromium with --disable-webgl --disable-3d-apis) gets
a page that says so, names serve --server-render, and falls back by itself: the server
draws the view's pictures (lightlab/app/view/fallback.py). Threshold: the picture against
`lightlab render` of the same scene.json at the same size, at most 0.5 % of the pixels
off by more than 8 levels (the same VTK drawing, PNG: lossless)."""
import pytest

from lightlab.bench.browser import CHROMIUM_ARGS, chromium_path


@pytest.fixture(scope="module")
def no_webgl_browser():
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        pytest.skip("playwright not installed")
    if chromium_path() is None:
        pytest.skip("chromium not installed")
    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=chromium_path(), timeout=20000,
                              args=CHROMIUM_ARGS + ["--disable-webgl", "--disable-3d-apis"])
        yield b
        b.close()


def test_the_page_says_webgl_is_missing(no_webgl_browser, served):
    pg = no_webgl_browser.new_page(viewport={"width": 1100, "height": 800})
    try:
        pg.goto(served.url)
        assert pg.evaluate("() => !!document.createElement('canvas').getContext('webgl')") is False
        note = pg.locator("#lightlab-no-webgl")
        note.wait_for(state="visible", timeout=60000)
        text = note.inner_text()
        assert "WebGL" in text and "--server-render" in text
        pg.wait_for_function("() => window.trame && window.trame.state.get('lab_mesh')")
        assert pg.locator("#lightlab-status").count() == 1     # the rest of the lab is there
    finally:
        pg.close()


def _picture(pg, served, after=0):
    """The server's picture once a new one (beyond `after` frames) is shown and the lab is
    quiet, and `lightlab render` of scene.json at its size."""
    from lightlab.app.scene.model import AppScene
    from lightlab.app.view.render import render_scene
    pg.wait_for_function("(n) => window.lightlabFallback && window.lightlabFallback.frames > n",
                         arg=after, timeout=60000)
    _quiet(pg)
    img = _shown_picture(pg)
    H, W = img.shape[:2]
    return img, render_scene(AppScene.from_dict(served.scene()), (W, H))


def _shown_picture(pg):
    """The PNG the page shows, as its <img> holds it (the notice and the status line lie
    on top of the view: a screenshot would have them)."""
    import base64
    import io
    import numpy as np
    from PIL import Image
    b64 = pg.evaluate("""async () => {
      const img = document.getElementById('lightlab-frame');
      const blob = await (await fetch(img.src)).blob();
      const buf = new Uint8Array(await blob.arrayBuffer());
      let s = ''; for (let i = 0; i < buf.length; i += 8192) s += String.fromCharCode(...buf.subarray(i, i + 8192));
      return [btoa(s), img.naturalWidth, img.clientWidth, img.naturalHeight, img.clientHeight];
    }""")
    assert b64[1] == b64[2] and b64[3] == b64[4], f"the picture is scaled: {b64[1:]}"
    return np.asarray(Image.open(io.BytesIO(base64.b64decode(b64[0]))).convert("RGB")).astype(int)


def _quiet(pg):
    import time
    last = None
    for _ in range(100):                        # no picture asked for or arriving for 0.5 s
        now = pg.evaluate("() => [window.lightlabFallback.asked, window.lightlabFallback.frames]")
        if now == last and now[0] == now[1]:
            return
        last = now
        time.sleep(0.5)


def test_without_webgl_the_server_draws_the_view(no_webgl_browser, served):
    from lightlab.bench.browser import changed_fraction
    pg = no_webgl_browser.new_page(viewport={"width": 1100, "height": 800})
    try:
        pg.goto(served.url)
        img, ref = _picture(pg, served)
        assert img.shape[0] > 200 and img.shape[1] > 200
        assert changed_fraction(img, ref) <= 0.005
        # a slider change: a new picture of the new colours
        n = pg.evaluate("() => window.lightlabFallback.frames")
        pg.evaluate("() => window.trame.state.set('l0_diffuse_1', 0.05)")
        img2, ref2 = _picture(pg, served, n)
        assert served.scene()["lights"][0]["diffuse"][1] == 0.05
        assert changed_fraction(img2, img) > 0.05 and changed_fraction(img2, ref2) <= 0.005
        # the view's keys turn the camera, which the server draws
        n = pg.evaluate("() => window.lightlabFallback.frames")
        cam = served.scene()["app"]["camera"]["position"]
        pg.evaluate("() => window.trame.trigger('view_key', ['left'])")
        img3, ref3 = _picture(pg, served, n)
        assert served.scene()["app"]["camera"]["position"] != cam
        assert changed_fraction(img3, img2) > 0.01 and changed_fraction(img3, ref3) <= 0.005
        # a bad size is refused with a message naming it, and draws nothing
        got = pg.evaluate("() => window.trame.trigger('view_frame', ['huge', 10])")
        assert got is None
        pg.wait_for_function("() => (window.trame.state.get('message') || '').includes('width')")
        assert "huge" in pg.evaluate("() => window.trame.state.get('message')")
    finally:
        pg.close()
