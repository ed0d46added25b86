"""Simulated students (lightlab/bench/student.py: the page's websocket protocol, written from
wslink's and trame's rules) against a real `lightlab serve --classroom` launcher and its
session processes: isolation, floods, bad camera messages. No timings are asserted."""
import asyncio
import json
import math

import numpy as np
import pytest

from lightlab.bench.classroom import session_pid, start_classroom
from lightlab.bench.student import ProtocolError, Student

pytest.importorskip("trame")


@pytest.fixture(scope="module")
def room():
    r = start_classroom("--max-sessions", 4, "--linger", 1, "--idle-timeout", 900)
    yield r
    r.stop()


def run(coro):
    return asyncio.run(asyncio.wait_for(coro, 600))


def scene_of(room, student) -> dict:
    """The session's scene as its own /lightlab/scene.json gives it (with its secret)."""
    import urllib.request
    port = int(student.session["ws"].rsplit(":", 1)[1].split("/")[0])
    url = f"http://127.0.0.1:{port}/lightlab/scene.json?secret={student.session['secret']}"
    with urllib.request.urlopen(url, timeout=10) as r:
        return json.loads(r.read())


def core_front(camera=None, **controls) -> bytes:
    """The default scene's front colours after `controls` seen with `camera` (a camera
    message), computed in this process."""
    from lightlab.app.lab import Lab
    from lightlab.app.scene.model import AppScene, Camera
    lab = Lab(AppScene.default(), server_render=False)
    if camera is not None:
        lab.browser_camera(Camera.from_dict(camera))
    for k, v in controls.items():
        lab.set_control(k, v)
    lab.flush()
    return lab.view.front.tobytes()


def test_two_students_are_isolated(room):
    async def scenario():
        a, b = Student("a"), Student("b")
        await asyncio.gather(a.open(room.url), b.open(room.url))
        try:
            assert a.session["ws"] != b.session["ws"]
            assert a.session["secret"] != b.session["secret"]
            pa, pb = (session_pid(room, int(s.session["ws"].rsplit(":", 1)[1].split("/")[0]))
                      for s in (a, b))
            assert pa and pb and pa != pb                       # two processes
            b_front, b_pushes = b.front, len(b.pushes)
            rev = a.colors_rev
            await a.set_state(l0_diffuse_0=0.0)
            assert await a.wait_colors(rev, 30) is not None
            assert a.front == core_front(l0_diffuse_0=0.0) != b_front
            rev = b.colors_rev
            await b.set_state(l0_diffuse_1=0.25)                # B's own change, then quiet
            assert await b.wait_colors(rev, 30) is not None
            await asyncio.sleep(1.0)
            # nothing of A's change reached B, nothing of B's reached A
            assert all("l0_diffuse_0" not in keys for _t, keys, _n in b.pushes[b_pushes:])
            assert b.front == core_front(l0_diffuse_1=0.25)
            assert scene_of(room, b)["lights"][0]["diffuse"][0] == 1.0
            assert scene_of(room, a)["lights"][0]["diffuse"][0] == 0.0
            assert scene_of(room, a)["lights"][0]["diffuse"][1] != 0.25
            # A's page cannot talk to B's session: B's websocket refuses A's secret
            intruder = Student("a-on-b")
            with pytest.raises(ProtocolError, match="uthentication"):
                await intruder.connect(b.session["ws"], a.session["secret"], timeout=30)
            await intruder.close()
            assert await b.wait_state(lambda s: True)
            assert b.front == core_front(l0_diffuse_1=0.25)      # B unchanged by the attempt
        finally:
            await a.close()
            await b.close()
    run(scenario())


def test_a_flood_is_throttled_and_the_last_value_applied(room):
    async def scenario():
        a = Student("flood")
        await a.open(room.url)
        try:
            n0 = len(a.pushes)
            values = [round(0.2 + 0.6 * ((k * 37) % 100) / 100, 3) for k in range(400)]
            values[-1] = 0.123
            # 400 slider messages as fast as the socket takes them, not waiting for answers
            await asyncio.gather(*(a.set_state(l0_diffuse_1=v) for v in values))
            cams = [{"position": [0.0, 0.5 + 0.01 * k, 4.0], "focal_point": [0.0, 0.0, 0.0],
                     "view_up": [0.0, 1.0, 0.0], "view_angle": 30.0} for k in range(300)]
            await asyncio.gather(*(a.trigger("view_camera", c) for c in cams))
            want = core_front(cams[-1], l0_diffuse_1=0.123)
            assert await a.wait_state(lambda s: a.front == want, 60), "the last value's colours"
            colour_pushes = [1 for _t, keys, _n in a.pushes[n0:] if "lab_front" in keys]
            assert 1 <= len(colour_pushes) < len(values)             # coalesced, not one each
            sc = scene_of(room, a)
            assert sc["lights"][0]["diffuse"][1] == 0.123
            assert sc["app"]["camera"]["position"] == pytest.approx(cams[-1]["position"])
            await a.set_state(l0_diffuse_1=0.6)                      # still answering
            want = core_front(cams[-1], l0_diffuse_1=0.6)
            assert await a.wait_state(lambda s: a.front == want, 60)
        finally:
            await a.close()
        assert room.health()["ok"]
    run(scenario())


BAD_CAMERAS = [
    ("not an object", [1, 2, 3]),
    ("unknown key", {"position": [0, 0, 4], "focal_point": [0, 0, 0], "view_up": [0, 1, 0],
                     "matrix": [1] * 16}),
    ("NaN", {"position": [math.nan, 0, 4], "focal_point": [0, 0, 0], "view_up": [0, 1, 0]}),
    ("infinite", {"position": [0, 0, math.inf], "focal_point": [0, 0, 0], "view_up": [0, 1, 0]}),
    ("strings", {"position": ["0", "0", "4"], "focal_point": [0, 0, 0], "view_up": [0, 1, 0]}),
    ("too short", {"position": [0, 4], "focal_point": [0, 0, 0], "view_up": [0, 1, 0]}),
    ("eye on the focal point", {"position": [0, 0, 0], "focal_point": [0, 0, 0],
                                "view_up": [0, 1, 0]}),
    ("up along the view", {"position": [0, 0, 4], "focal_point": [0, 0, 0], "view_up": [0, 0, 1]}),
    ("view angle 0", {"position": [0, 0, 4], "focal_point": [0, 0, 0], "view_up": [0, 1, 0],
                      "view_angle": 0}),
]


def test_bad_camera_messages_are_refused_with_a_message(room):
    async def scenario():
        a = Student("bad")
        await a.open(room.url)
        try:
            before = scene_of(room, a)["app"]["camera"]
            front = a.front
            for what, cam in BAD_CAMERAS:
                a.state["message"] = ""
                await a.trigger("view_camera", cam)
                assert await a.wait_state(lambda s: s.get("message"), 30), what
                assert a.state["message_kind"] == "error", what
                assert a.state["message"].startswith("Camera from the browser:"), what
                assert "nothing changed" in a.state["message"], what
                assert scene_of(room, a)["app"]["camera"] == before, what
                await a.set_state(message="")                       # the page's dismiss
            assert a.front == front
            good = {"position": [1.0, 1.0, 4.0], "focal_point": [0.0, 0.0, 0.0],
                    "view_up": [0.0, 1.0, 0.0], "view_angle": 30.0}
            await a.trigger("view_camera", good)
            assert await a.wait_state(
                lambda s: np.allclose(scene_of(room, a)["app"]["camera"]["position"], [1, 1, 4]), 30)
        finally:
            await a.close()
    run(scenario())


def test_colours_wait_for_a_page_that_has_not_drawn_them(room):
    """pacing.py: with AHEAD_MAX colour pushes not drawn, the next waits for the page's
    view_drawn (the changes coalesce, the last value kept), or HOLD_S without word."""
    from lightlab.app.serving.pacing import AHEAD_MAX, HOLD_S

    async def scenario():
        a = Student("slow-page", ack_drawn=False)
        await a.open(room.url)
        try:
            await a.trigger("view_drawn", a.colors_rev)          # the page has drawn: heard
            rev0 = a.colors_rev
            for k in range(40):                                  # a drag, nothing drawn
                await a.set_state(l0_diffuse_1=round(0.3 + 0.01 * k, 3))
                await asyncio.sleep(0.01)
            await asyncio.sleep(0.3 * HOLD_S)
            assert a.colors_rev - rev0 == AHEAD_MAX              # held: the page is behind
            await a.trigger("view_drawn", a.colors_rev)          # it caught up: the rest, at once
            assert await a.wait_state(lambda s: a.front == core_front(l0_diffuse_1=0.69), 10)
            assert a.colors_rev - rev0 <= AHEAD_MAX + 2
            # silent longer than HOLD_S: sent anyway
            for k in range(3):
                await a.set_state(l0_diffuse_1=round(0.1 + 0.05 * k, 3))
                await asyncio.sleep(0.05)
            assert await a.wait_state(lambda s: a.front == core_front(l0_diffuse_1=0.2),
                                      3 * HOLD_S + 10)
            for bad in (-1, 10 ** 9, "7", None, True, 2.5):      # refused, nothing breaks
                await a.trigger("view_drawn", bad)
                assert await a.wait_state(lambda s: "View drawn: revision" in (s.get("message") or "")
                                          and repr(str(bad))[1:-1][:10] in s["message"], 10), bad
            await a.set_state(l0_diffuse_1=0.45)
            assert await a.wait_state(lambda s: a.front == core_front(l0_diffuse_1=0.45), 30)
        finally:
            await a.close()
        assert room.health()["ok"]
    run(scenario())
