"""Real programs pasted: the Red Book's light.c, material.c, colormat.c, movelight.c and the
Python teapots (tests/programs/) give the states their calls make; hostile text is refused."""
import math
import time
from pathlib import Path

import numpy as np
import pytest

from lightlab.gl.code import CodeError, read_code

PROGRAMS = Path(__file__).parent / "programs"


def run(name):
    return read_code((PROGRAMS / name).read_text())


def test_light_c_whole_file():
    r = run("light.c")
    assert not r.python and len(r.draws) == 1
    d = r.draws[0]
    s = d.state
    assert d.name == "glutSolidSphere" and d.args == {"radius": 1, "slices": 20, "stacks": 16}
    assert s.lighting and s.lights[0].enabled and not any(L.enabled for L in s.lights[1:])
    assert s.front.specular == (1.0, 1.0, 1.0, 1.0) and s.front.shininess == 50.0
    assert s.back.specular == (0.0, 0.0, 0.0, 1.0)              # GL_FRONT only
    assert s.lights[0].position == (1.0, 1.0, 1.0, 0.0)        # identity modelview at init()
    # main -> glutMainLoop -> reshape(500, 500): glOrtho(-1.5, 1.5, -1.5, 1.5, -10, 10)
    np.testing.assert_allclose(np.diag(d.projection), [1 / 1.5, 1 / 1.5, -0.1, 1])
    assert r.clear_color == (0.0, 0.0, 0.0, 0.0) and r.shade_model == "smooth"
    for name in ("glutInit", "glutCreateWindow", "glutKeyboardFunc"):
        assert name in r.ignored
    assert r.errors == []


def test_light_c_init_alone():
    text = (PROGRAMS / "light.c").read_text()
    init = text[text.index("void init(void)"):text.index("void display(void)")]
    r = read_code(init)
    assert r.state.front.shininess == 50.0 and r.state.lighting and r.draws == []


MATERIAL_C = [  # (ambient, specular, shininess, emission) of the 12 spheres, row by row
    (a, s, sh, e) for a in ((0, 0, 0, 1), (0.7, 0.7, 0.7, 1), (0.8, 0.8, 0.2, 1))
    for s, sh, e in (((0, 0, 0, 1), 0, (0, 0, 0, 1)), ((1, 1, 1, 1), 5, (0, 0, 0, 1)),
                     ((1, 1, 1, 1), 100, (0, 0, 0, 1)), ((0, 0, 0, 1), 0, (0.3, 0.2, 0.2, 0)))]


def test_material_c_twelve_spheres():
    r = run("material.c")
    assert len(r.draws) == 12
    for k, (d, (amb, spec, shine, emi)) in enumerate(zip(r.draws, MATERIAL_C)):
        f = d.state.front
        assert (f.ambient, f.specular, f.shininess, f.emission) == (amb, spec, shine, emi), k
        assert f.diffuse == (0.1, 0.5, 0.8, 1.0)
        x, y = (-3.75, -1.25, 1.25, 3.75)[k % 4], (3.0, 0.0, -3.0)[k // 4]
        np.testing.assert_allclose(d.modelview[:3, 3], [x, y, 0])
    s = r.state
    assert s.model.ambient == (0.4, 0.4, 0.4, 1.0) and not s.model.local_viewer
    assert s.lights[0].ambient == (0.0, 0.0, 0.0, 1.0) and s.lights[0].position == (0, 3, 2, 0)
    assert r.clear_color == (0.0, 0.1, 0.1, 0.0)
    # reshape(600, 450): w > 2h is false -> glOrtho(-6, 6, -3*900/600, 3*900/600, ...)
    np.testing.assert_allclose(r.draws[0].projection[1, 1], 2 / (2 * 3.0 * 900 / 600))


def test_colormat_c_color_material_takes_the_current_colour():
    r = run("colormat.c")
    s = r.draws[0].state
    assert s.color_material.enabled and s.color_material.face == "front"
    assert s.color_material.mode == "diffuse"
    # glEnable(GL_COLOR_MATERIAL) copies the current colour (white) over the 0.5 grey
    assert s.front.diffuse == (1.0, 1.0, 1.0, 1.0) and s.back.diffuse == (0.8, 0.8, 0.8, 1.0)
    assert s.front.shininess == 25.0


@pytest.mark.parametrize("spin", [0, 30, 90])
def test_movelight_c_rotated_light(spin):
    text = (PROGRAMS / "movelight.c").read_text().replace("static int spin = 0;",
                                                          f"static int spin = {spin};")
    r = read_code(text)
    cube, torus = r.draws
    assert cube.name == "glutWireCube" and not cube.state.lighting
    assert torus.name == "glutSolidTorus" and torus.state.lighting
    a = math.radians(spin)   # lookAt = translate(0, 0, -5); rotate spin about x; (0, 0, 1.5, 1)
    np.testing.assert_allclose(torus.state.lights[0].position,
                               [0, -1.5 * math.sin(a), 1.5 * math.cos(a) - 5, 1], atol=1e-12)
    np.testing.assert_allclose(torus.modelview[:3, 3], [0, 0, -5])
    assert cube.state.current_color == (0.0, 1.0, 1.0, 1.0)


def test_teapots_py_24_materials():
    r = run("teapots.py")
    assert r.python and len(r.draws) == 24
    emerald, jade, yellow_rubber = r.draws[0], r.draws[1], r.draws[23]
    assert emerald.name == "glutSolidTeapot" and emerald.args == {"size": 1}
    assert emerald.state.front.ambient == (0.0215, 0.1745, 0.0215, 1.0)
    assert emerald.state.front.shininess == pytest.approx(0.6 * 128.0)
    assert jade.state.front.diffuse == (0.54, 0.89, 0.63, 1.0)
    assert yellow_rubber.state.front.specular == (0.7, 0.7, 0.04, 1.0)
    assert yellow_rubber.state.front.shininess == pytest.approx(0.078125 * 128.0)
    np.testing.assert_allclose(yellow_rubber.modelview[:3, 3], [14, 2, 0])
    assert all(d.front_face == "cw" for d in r.draws)
    assert r.draws[0].state.normalize
    # the display list was compiled in init() and drew nothing until glCallList
    f = [d.state.front for d in r.draws]
    assert len({(m.ambient, m.diffuse, m.specular, m.shininess) for m in f}) == 24


def test_c_syntax_pieces():
    r = read_code("""
    static const GLfloat grey[] = {0.5f, 0.5F, .5, 1};   // C99 comment
    GLdouble m[4][4] = {{1,0,0,0},{0,1,0,0},{0,0,1,0},{2,3,4,1}};
    int k = 7 / 2;          /* C integer division */
    float x = (GLfloat) k / 2;
    glLoadMatrixd((const GLdouble *) m);
    glLightfv(GL_LIGHT1, GL_DIFFUSE, grey);
    glLightf(GL_LIGHT1, GL_SPOT_CUTOFF, x * 10 + -(2 - 1) * 4);
    glLightfv(GL_LIGHT1, GL_POSITION, (GLfloat[]){0, 0, 0, 1});
    """.replace("(GLfloat[])", ""))
    L = r.state.lights[1]
    assert L.diffuse == (0.5, 0.5, 0.5, 1.0)
    assert L.spot_cutoff == 11.0                     # k = 3, x = 1.5 -> 15 - 4
    assert L.position == (2.0, 3.0, 4.0, 1.0)


def test_python_syntax_pieces():
    r = read_code("""
import OpenGL.GL as gl
white = (1.0, 1.0, 1.0, 1.0)
amb = [x for x in ()] if False else [0.1] * 3 + [1.0]
""".replace("[x for x in ()] if False else ", "") + """
def light(i, colour):
    gl.glLightfv(gl.GL_LIGHT0 + i, gl.GL_DIFFUSE, colour)
    gl.glEnable(GL_LIGHT0 + i)
for i in range(3):
    light(i, white if False else (i / 4, 0.5, 1 - i / 4, 1.0))
glLightModelfv(GL_LIGHT_MODEL_AMBIENT, amb)
""".replace("white if False else ", ""))
    s = r.state
    assert [L.enabled for L in s.lights[:4]] == [True, True, True, False]
    assert s.lights[2].diffuse == (0.5, 0.5, 0.5, 1.0)
    assert s.model.ambient == (0.1, 0.1, 0.1, 1.0)


def test_flat_shading_and_clear_colour_are_read():
    r = read_code("glShadeModel(GL_FLAT);\nglClearColor(0.2, 0.3, 1.5, 1.0);")
    assert r.shade_model == "flat" and r.clear_color == (0.2, 0.3, 1.0, 1.0)   # clamped


def test_invalid_enum_reported_with_its_line():
    with pytest.raises(CodeError, match=r"line 3: glShadeModel set GL error 0x0500 "
                                        r"\(GL_INVALID_ENUM\)"):
        read_code("glEnable(GL_LIGHTING);\n\nglShadeModel(GL_LIGHT0);\n")
    r = read_code("glShadeModel(GL_LIGHT0);", strict=False)
    assert r.errors == [(1, "glShadeModel", "GL_INVALID_ENUM")] and r.shade_model == "smooth"


def test_unreadable_line_is_named():
    with pytest.raises(CodeError, match="line 4"):
        read_code("void init(void)\n{\n  glEnable(GL_LIGHTING);\n  glEnable(GL_LIGHT0) +* 2;\n}")
    with pytest.raises(CodeError, match="line 2: .*switch"):
        read_code("glEnable(GL_LIGHTING);\nswitch (k) { case 1: break; }")


@pytest.mark.parametrize("text, why", [
    ("x" * 200_001, "longer than 200,000 characters"),
    ("glEnable(GL_LIGHTING);\n\x00\x01\x02ELF", "line 2: binary data"),
    ("glEnable(" + "(" * 100 + "1" + ")" * 100 + ")", "nested more than 64 deep"),
    ("glEnable(GL_LIGHTING)\n__import__('os').system('x')", "line 2: __import__ is refused"),
    ("glLightfv(GL_LIGHT0, GL_POSITION, ().__class__)", "attribute .__class__ is not read"),
    ("glEnable(GL_LIGHTING);\n" + "glEnable(" + "1+" * 6000 + "1);", "longer than 10,000"),
    ("int i;\nfor (i = 0; i < 10000000; i++) glEnable(GL_LIGHTING);", "more than 500,000 steps"),
    ("x = 2\nwhile 1:\n    x = x * x", "integer overflow"),
    ("a = [0.0] * 10**9", "arrays of more than 100,000"),
    ("x = 10.0 ** 400", "number too large"),
    ("a = [0] * 1000000", "arrays of more than 100,000"),
    ("def f():\n    f()\nf()", "more than 32 deep"),
    ("eval('1')", "eval() is not a GL, GLU or GLUT call"),
    ("exec('import os')", "exec() is not a GL"),
    ("glEnable(GL_LIGHTING); os.system('ls');", "line 1: os is not defined"),
])
def test_hostile_text_is_refused(text, why):
    t0 = time.perf_counter()
    with pytest.raises(CodeError, match=why.replace("(", r"\(").replace(")", r"\)")
                       .replace(".", r"\.").replace("*", r"\*")):
        read_code(text)
    assert time.perf_counter() - t0 < 20            # bounded, not a speed claim



def test_code_view_applies_a_whole_program_and_keeps_the_scene_on_error():
    from lightlab.app import codeview
    from lightlab.app.scene_model import AppScene
    sc = AppScene.default()
    out = codeview.apply_code(sc, (PROGRAMS / "material.c").read_text())
    assert out.ok, out.message
    assert "12 draw calls" in out.message and "ignored: glutInit" in out.message
    assert out.scene.background == (0.0, 0.1, 0.1) and out.scene.shade_model == "smooth"
    assert out.scene.state.model.ambient == (0.4, 0.4, 0.4, 1.0)
    flat = codeview.apply_code(sc, "glShadeModel(GL_FLAT);")
    assert flat.ok and flat.scene.shade_model == "flat"
    assert AppScene.from_dict(flat.scene.to_dict()).shade_model == "flat"
    assert AppScene.from_dict(out.scene.to_dict()).background == (0.0, 0.1, 0.1)
    bad = codeview.apply_code(sc, "glShadeModel(GL_FLAT);\nglLightf(GL_LIGHT0, GL_SPOT_CUTOFF, 95);")
    assert not bad.ok and "line 2" in bad.message and bad.scene is sc
