"""The lab in real headless Chromium against a real `lightlab serve` (server-side rendering).

Image change threshold: a change counts when more than 1% of the view's pixels differ
by more than 8 (of 255) in some channel; "unchanged" means no pixel differs by more
than 8 (JPEG delivery of the same frame is stable).
"""
import time


from lightlab.bench.browser import changed_fraction, view_shot as shot

CHANGED_FRACTION = 0.01


def wait_changed(pg, before, timeout=30.0):
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        now = shot(pg)
        f = changed_fraction(before, now)
        if f > CHANGED_FRACTION:
            return now, f, time.monotonic() - t0
        time.sleep(0.1)
    raise AssertionError(f"the view did not change within {timeout}s (changed fraction {f:.4f})")


def prepare(pg, timeout=15.0):
    """Hide the timing overlay; wait for a full-size image that stays the same."""
    pg.add_style_tag(content="#lightlab-status { display: none !important; }")
    pg.evaluate("window.dispatchEvent(new Event('resize'))")   # the server renders at our size
    try:
        pg.wait_for_function("() => { const i = document.querySelector('#lightlab-view img');"
                             " return !i || Math.abs(i.naturalWidth - i.clientWidth) <= 1"
                             " && Math.abs(i.naturalHeight - i.clientHeight) <= 1 }", timeout=10000)
    except Exception:
        pass                                    # a scaled image is fine once it is stable
    t0, last = time.monotonic(), shot(pg)
    while time.monotonic() - t0 < timeout:
        time.sleep(0.3)
        now = shot(pg)
        if changed_fraction(last, now) == 0.0:
            return
        last = now
    raise AssertionError("the view never settled")


def test_slider_and_two_side_change_the_image(page, served):
    pg = page
    pg.evaluate("window.trame.state.set('mesh', 'open_cylinder')")
    pg.wait_for_function("() => window.trame.state.get('mesh') === 'open_cylinder'")
    prepare(pg)
    assert served.scene()["app"]["mesh"] == "open_cylinder"
    assert served.scene()["model"]["two_side"] is True
    cam0 = served.scene()["app"]["camera"]
    # rotate the camera with the mouse (server-side interaction) to look into the cylinder
    before = shot(pg)
    box = pg.locator("#lightlab-view canvas").bounding_box()
    cx, cy = box["x"] + box["width"] / 2, box["y"] + box["height"] * 0.6
    pg.mouse.move(cx, cy)
    pg.mouse.down()
    for k in range(1, 11):
        pg.mouse.move(cx, cy - 16 * k)
        time.sleep(0.03)
    pg.mouse.up()
    a, _, _ = wait_changed(pg, before)
    prepare(pg)
    a = shot(pg)
    assert served.scene()["app"]["camera"] != cam0
    # TWO_SIDE off: the back faces get the front colours (and the front material)
    pg.locator("#check-lm_two_side").click()
    b, frac, dt = wait_changed(pg, a)
    assert served.scene()["model"]["two_side"] is False
    print(f"\nTWO_SIDE toggle: {100 * frac:.1f}% of pixels changed, seen after {dt * 1000:.0f} ms")
    # drag the model scale sx slider: click on its track at 85%
    track = pg.locator(".v-input:has(#slider-scale_0) .v-slider__container")
    track.scroll_into_view_if_needed()
    box = track.bounding_box()
    pg.mouse.click(box["x"] + 0.85 * box["width"], box["y"] + box["height"] / 2)
    c, frac, dt = wait_changed(pg, b)
    sx = served.scene()["app"]["scale"][0]
    assert 2.0 < sx < 3.0, sx
    assert pg.locator("#field-scale_0").input_value() == f"{sx:g}"
    print(f"slider sx -> {sx:g}: {100 * frac:.1f}% of pixels changed, seen after {dt * 1000:.0f} ms")
    # type a value in a numeric field (Enter commits it)
    pg.locator("#field-lm_ambient_0").fill("1.5")
    pg.locator("#field-lm_ambient_0").press("Enter")
    t0 = time.monotonic()
    while served.scene()["model"]["ambient"][0] != 1.5 and time.monotonic() - t0 < 20:
        time.sleep(0.2)
    assert served.scene()["model"]["ambient"][0] == 1.5
    wait_changed(pg, c)


def test_invalid_values_name_the_control_and_change_nothing(page, served):
    pg = page
    prepare(pg)
    before = served.scene()
    a = shot(pg)
    msg = pg.locator("#lightlab-message")
    # text that is not a number, typed in a numeric field
    field = pg.locator("#field-scale_1")
    field.fill("abc")
    field.press("Enter")
    msg.wait_for(state="visible")
    pg.wait_for_function("() => document.querySelector('#lightlab-message').innerText"
                         ".includes('Model scale sy')")
    assert "not a number" in msg.inner_text()
    pg.wait_for_function("() => document.querySelector('#field-scale_1').value === '1'")
    # NaN, a wrong type and an out-of-range value sent straight through the trame client state
    for key, js, label in (("front_shininess", "NaN", "Front shininess"),
                           ("lm_two_side", "'yes'", "TWO_SIDE"),
                           ("l2_spot_cutoff", "95", "Light 2 spot cutoff"),
                           ("l1_att_0", "-1", "Light 1 attenuation k0")):
        pg.evaluate(f"window.trame.state.set('{key}', {js})")
        pg.wait_for_function(f"() => document.querySelector('#lightlab-message').innerText"
                             f".includes({label!r})")
        # the browser's copy of the control is put back to the last good value
        pg.wait_for_function(f"() => window.trame.state.get('{key}') === "
                             f"{_js(before, key)}")
    assert served.scene() == before                          # the state is unchanged
    assert changed_fraction(a, shot(pg)) == 0.0                 # and so is the picture
    # and the server still answers: a good value still changes the picture
    assert served.get("lightlab/health")
    pg.evaluate("window.trame.state.set('l0_diffuse_1', 0.0)")
    wait_changed(pg, a)
    assert served.scene()["lights"][0]["diffuse"][1] == 0.0
    assert served.proc.poll() is None


def _js(scene, key):
    values = {"front_shininess": scene["front"]["shininess"],
              "lm_two_side": scene["model"]["two_side"],
              "l2_spot_cutoff": scene["lights"][2]["spot_cutoff"],
              "l1_att_0": scene["lights"][1]["attenuation"][0]}
    v = values[key]
    return "true" if v is True else "false" if v is False else repr(float(v))
