"""`lightlab render`: PNGs whose pixels are the core's colours."""
import json
import os
import subprocess
import sys

import numpy as np
import pytest

import lightlab
from lightlab.app.scene.model import AppScene
from lightlab.state import LightingState

pytest.importorskip("pyvista")
from PIL import Image  # noqa: E402  (pyvista brings pillow)

ENV = {**os.environ, "PYTHONUNBUFFERED": "1"}


def _cmd(tmp_path, name, extra=(), state=None):
    out = tmp_path / f"{name}.png"
    cmd = [sys.executable, "-m", "lightlab.cli", "render", "--out", str(out), "--size", "160x120", *extra]
    if state is not None:
        sf = tmp_path / f"{name}.json"
        sf.write_text(json.dumps(state))
        cmd += ["--state", str(sf)]
    return cmd, out


def _render(tmp_path, name, *extra, state=None):
    cmd, out = _cmd(tmp_path, name, extra, state)
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=60, env=ENV)
    return r, out


def _render_many(tmp_path, jobs):
    """Run several renders at once (each is a process); [(CompletedProcess-like, png)]."""
    procs = []
    for name, extra, state in jobs:
        cmd, out = _cmd(tmp_path, name, extra, state)
        procs.append((subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                       text=True, env=ENV), out))
    res = []
    for p, out in procs:
        stdout, stderr = p.communicate(timeout=60)
        res.append((subprocess.CompletedProcess(p.args, p.returncode, stdout, stderr), out))
    return res


def _flat_state():
    s = LightingState()
    s.lighting = True
    s.lights[0].enabled = True                   # directional along the eye's +z
    s.front.diffuse = (0.5, 0.3, 0.2, 1.0)
    return s


def test_render_pixels_match_the_core(tmp_path):
    """A plane facing the camera under a directional light has one colour everywhere:
    the PNG's pixels there are exactly round(255 * c) of lightlab.shade."""
    s = _flat_state()
    r, out = _render(tmp_path, "flat", "--mesh", "plane", state=s.to_dict())
    assert r.returncode == 0, r.stderr
    assert "wrote" in r.stdout
    img = np.asarray(Image.open(out).convert("RGB"))
    assert img.shape == (120, 160, 3)
    c = lightlab.shade(s, np.array([[0.0, 0.0, -4.0]]), np.array([[0.0, 0.0, 1.0]]),
                       dtype=np.float64).front[0, :3]
    expect = np.floor(c * 255 + 0.5).astype(np.uint8)
    for y, x in ((60, 80), (40, 60), (80, 100), (60, 50)):
        assert tuple(img[y, x]) == tuple(expect), (y, x, img[y, x], expect)
    assert tuple(img[2, 2]) != tuple(expect)                # the background is not the plane


def test_render_is_deterministic_and_follows_the_state():
    from lightlab.app.view.render import render_scene
    sc = AppScene.default()
    a = render_scene(sc, (160, 120))
    b = render_scene(AppScene.from_dict(sc.to_dict()), (160, 120))
    changed = sc.copy()
    changed.state.lights[0].diffuse = (0.1, 0.9, 0.1, 1.0)
    c = render_scene(changed, (160, 120))
    assert np.array_equal(a, b)
    assert np.abs(a.astype(int) - c).sum(axis=2).astype(bool).mean() > 0.05   # >5% of pixels


def test_render_camera_orbit_and_mesh_options(tmp_path):
    (r1, a), (r2, b) = _render_many(tmp_path, [
        ("front", ("--mesh", "open_cylinder"), None),
        ("above", ("--mesh", "open_cylinder", "--camera", "0,35"), None)])
    assert r1.returncode == 0 and r2.returncode == 0, r2.stderr
    A, B = (np.asarray(Image.open(p).convert("RGB")).astype(int) for p in (a, b))
    assert not np.array_equal(A, B)
    # from above, the inside of the open cylinder shows the back material (blue-ish)
    assert (B[..., 2] > B[..., 0] + 40).mean() > (A[..., 2] > A[..., 0] + 40).mean()


@pytest.mark.parametrize("args, needle", [
    (["--size", "big"], "--size"),
    (["--camera", "a,b"], "--camera"),
    (["--mesh", "dodecahedron"], "--mesh"),
    (["--state", "/nonexistent/state.json"], "--state"),
])
def test_render_errors_are_clear(tmp_path, args, needle):
    r, out = _render(tmp_path, "bad", *args)
    assert r.returncode == 2 and needle in r.stderr, r.stderr
    assert not out.exists()


def test_render_rejects_an_invalid_state_file(tmp_path):
    d = _flat_state().to_dict()
    d["front"]["shininess"] = 500
    r, out = _render(tmp_path, "bad", state=d)
    assert r.returncode == 2 and "front.shininess" in r.stderr, r.stderr


# ---- built-in scenes: --scene, --list-scenes ----------------------------------------------
def test_render_list_scenes():
    from lightlab.app.scene import scenes
    r = subprocess.run([sys.executable, "-m", "lightlab.cli", "render", "--list-scenes"],
                       capture_output=True, text=True, timeout=60, env=ENV)
    assert r.returncode == 0, r.stderr
    lines = r.stdout.strip().splitlines()
    assert [ln.split()[0] for ln in lines] == list(scenes.NAMES)
    for (name, desc), ln in zip(scenes.describe(), lines):
        assert ln.endswith(desc) and ln.startswith(name + " ")


def test_render_scene_is_the_registry_scene_with_the_other_options(tmp_path):
    from lightlab.app.scene import scenes
    from lightlab.app.view.render import render_scene
    from lightlab.app.scene.model import orbit
    (r1, a), (r2, b) = _render_many(tmp_path, [
        ("spot", ("--scene", "spot"), None),
        ("two", ("--scene", "two-side", "--camera", "30,10", "--mesh", "mobius",
                 "--term", "light0.diffuse"), None)])
    assert r1.returncode == 0 and r2.returncode == 0, r1.stderr + r2.stderr
    assert "scene spot" in r1.stdout and "scene two-side" in r2.stdout
    A, B = (np.asarray(Image.open(p).convert("RGB")) for p in (a, b))
    assert np.array_equal(A, render_scene(scenes.build("spot"), (160, 120)))
    sc = scenes.build("two-side")
    sc.mesh, sc.resolution = "mobius", 64
    sc.camera = orbit(sc.camera, 30, 10)
    assert np.array_equal(B, render_scene(sc, (160, 120), term="light0.diffuse"))


@pytest.mark.parametrize("args, needle", [
    (["--scene", "fancy"], "--scene: unknown scene 'fancy'; choose one of: default, gl-defaults"),
    (["--scene", "spot", "--state", "x.json"], "--scene and --state cannot be combined"),
])
def test_render_scene_errors(tmp_path, args, needle):
    r, out = _render(tmp_path, "bad", *args)
    assert r.returncode == 2 and needle in r.stderr, r.stderr
    assert not out.exists()


def test_a_view_updated_again_draws_the_new_colours():
    """A LabView re-shaded in place (server render, small multiples, A/B) must draw its new
    colours, exactly as a fresh view of the new scene does: the colour arrays are written by
    compiled code, which VTK does not see unless told (plotter.to_rgb8)."""
    from lightlab.app.scene import meshes
    from lightlab.app.view.plotter import LabView
    from lightlab.app.view.render import render_scene
    sc = AppScene.default()
    mesh = meshes.builtin("sphere", 24)
    view = LabView(mesh, size=(200, 150))
    try:
        view.set_camera(sc.camera)
        view.update(sc)
        before = view.screenshot()
        sc.state.lights[0].diffuse = (0.0, 0.0, 1.0, 1.0)
        view.update(sc)
        after = view.screenshot()
    finally:
        view.close()
    assert (np.abs(before.astype(int) - after).max(axis=2) > 8).mean() > 0.1
    assert np.array_equal(after, render_scene(sc, (200, 150), mesh))
