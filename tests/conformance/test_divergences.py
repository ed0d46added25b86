"""Mesa 22.3 llvmpipe divergences from the spec, pinned: each test asserts what Mesa does AND
that lightlab does what the spec says, so docs/conformance.md stays true. The comparison
suites steer around every one of these.

Documented in lighting-notes.md: shininess 0 under two-sided lighting, shininess 0 with
attenuation / spot, distant lights (float32 overflow), glLightModelf(AMBIENT) (in
test_errors_gets.py), integer getters (test_errors_gets.py); in mesa.py: separate specular
through feedback and vertex w (test_oracle.py).
Found by this suite: the rest (marked "found").
"""
import math

import numpy as np
import pytest

from .compare import LightlabGL

# every test here runs once per evaluator (tests/conftest.py)
pytestmark = pytest.mark.usefixtures("kernel")

O = [0.0, 0.0, -2.0]


def both(mesa, setup, vertices, normals, colors=None):
    """((mesa front, back), (lightlab front, back)) after the same setup calls."""
    out = []
    for g in (mesa, LightlabGL()):
        g.glEnable(g.GL_LIGHTING)
        g.glEnable(g.GL_LIGHT0)
        setup(g)
        c = None if colors is None else np.asarray(colors, float)
        out.append(g.lit_colors(np.asarray(vertices, float), np.asarray(normals, float), c))
    return out


def grey(v, a=1.0):
    return [v, v, v, a]


# --- documented ---------------------------------------------------------------------------

# n.L > 0 but n.h < 0: the spec's (n (.) h)^0 = 0^0 = 1 wherever f_i = 1
_L = np.array([1.0, 0.0, -0.2]) / math.hypot(1.0, 0.2)
_N = np.array([0.3, 0.0, -0.95]) / math.hypot(0.3, 0.95)


@pytest.mark.parametrize("zero_face", ["front", "back"])
def test_divergence_two_side_one_face_shininess_zero(mesa, zero_face):
    """Documented: TWO_SIDE with exactly one face at shininess 0 -> Mesa takes pow(0, 0) = 0
    on that face (specular lost where n.h <= 0 < n.L); spec and lightlab: 0^0 = 1."""
    def setup(g):
        g.glLightModeli(g.GL_LIGHT_MODEL_TWO_SIDE, 1)
        g.glLightfv(g.GL_LIGHT0, g.GL_POSITION, list(_L) + [0])
        g.glMaterialfv(g.GL_FRONT_AND_BACK, g.GL_SPECULAR, [0.5, 0.5, 0.5, 1])
        g.glMaterialf(g.GL_FRONT, g.GL_SHININESS, 0 if zero_face == "front" else 10)
        g.glMaterialf(g.GL_BACK, g.GL_SHININESS, 10 if zero_face == "front" else 0)
    (mf, mb), (of, ob) = both(mesa, setup, [O, O], [_N, -_N])
    spec = 0.04 + 0.8 * float(_N @ _L) + 0.5                 # ambient + diffuse + 0.5 * 0^0
    side_m, side_o, k = (mf, of, 0) if zero_face == "front" else (mb, ob, 1)
    np.testing.assert_allclose(side_o[k], grey(spec), atol=1e-6)
    np.testing.assert_allclose(side_m[k], grey(spec - 0.5), atol=1e-5)
    # single-sided, or both faces at 0: Mesa agrees
    def setup1(g):
        setup(g)
        g.glMaterialf(g.GL_FRONT_AND_BACK, g.GL_SHININESS, 0)
    (mf, mb), (of, ob) = both(mesa, setup1, [O, O], [_N, -_N])
    np.testing.assert_allclose(mf, of, atol=1e-5)
    np.testing.assert_allclose(mb, ob, atol=1e-5)


def test_divergence_shininess_zero_with_attenuation_and_spot(mesa):
    """Documented: at shininess exactly 0 Mesa scales the specular term wrongly by attenuation
    and spot (off-axis vertices); lightlab: att * spot * s_cm * s_cl, as the spec."""
    def att(g):
        g.glLightfv(g.GL_LIGHT0, g.GL_POSITION, [0, 0, 0, 1])
        g.glLightf(g.GL_LIGHT0, g.GL_CONSTANT_ATTENUATION, 2)
        g.glMaterialfv(g.GL_FRONT, g.GL_SPECULAR, [0.5, 0.5, 0.5, 1])
        g.glMaterialfv(g.GL_FRONT, g.GL_DIFFUSE, [0.1, 0.1, 0.1, 1])
    V = [[1.0, 0.0, -4.0]]
    (mf, _), (of, _) = both(mesa, att, V, [[0, 0, 1]])
    nl = 4 / math.sqrt(17)
    np.testing.assert_allclose(of[0], grey(0.04 + 0.5 * (0.1 * nl + 0.5)), atol=1e-6)
    assert abs(mf[0, 0] - of[0, 0]) > 1e-3

    def spot(g):
        g.glLightfv(g.GL_LIGHT0, g.GL_POSITION, [0, 0, 0, 1])
        g.glLightf(g.GL_LIGHT0, g.GL_SPOT_CUTOFF, 45)
        g.glLightf(g.GL_LIGHT0, g.GL_SPOT_EXPONENT, 4)
        g.glMaterialfv(g.GL_FRONT, g.GL_SPECULAR, [0.5, 0.5, 0.5, 1])
    (mf, _), (of, _) = both(mesa, spot, [[1.0, 0.0, -2.0]], [[0, 0, 1]])
    x = 2 / math.sqrt(5)
    np.testing.assert_allclose(of[0], grey(0.04 + x ** 4 * (0.8 * x + 0.5)), atol=1e-6)
    assert abs(mf[0, 0] - of[0, 0]) > 1e-2


def test_divergence_distant_light_overflows_float32(mesa):
    """Documented: a light at 1e20 lights nothing in Mesa (d^2 overflows float32); the spec
    (and lightlab) light a surface facing it."""
    def setup(g):
        g.glLightfv(g.GL_LIGHT0, g.GL_POSITION, [0, 0, 1e20, 1])
    (mf, _), (of, _) = both(mesa, setup, [[0, 0, 0], [1, 1, -3]], [[0, 0, 1]] * 2)
    np.testing.assert_allclose(of, [grey(0.84)] * 2, atol=1e-6)
    np.testing.assert_allclose(mf, [grey(0.04)] * 2, atol=1e-6)


# --- found by this suite ------------------------------------------------------------------

def test_found_unnormalised_normal_power_overflows_float32(mesa):
    """Found: with an unnormalised eye normal (no NORMALIZE) n.h can exceed 1; Mesa's float32
    (n.h)^128 overflows to inf for n.h >= 2, and inf * 0 (a zero spot factor) is NaN, which
    clamps to white. The spec's product is 0 (spot 0), lightlab gives it."""
    def setup(g):
        g.glLightf(g.GL_LIGHT0, g.GL_SPOT_CUTOFF, 30)
        g.glLightfv(g.GL_LIGHT0, g.GL_SPOT_DIRECTION, [1, 0, 0])   # x = 0: outside the cone
        g.glMaterialfv(g.GL_FRONT, g.GL_SPECULAR, [0.5, 0.5, 0.5, 1])
        g.glMaterialf(g.GL_FRONT, g.GL_SHININESS, 128)
    (mf, _), (of, _) = both(mesa, setup, [O], [[0, 0, 2.5]])
    np.testing.assert_allclose(of[0], grey(0.04), atol=1e-7)
    np.testing.assert_allclose(mf[0], grey(1.0), atol=1e-7)


@pytest.mark.parametrize("mode", ["GL_AMBIENT", "GL_DIFFUSE", "GL_AMBIENT_AND_DIFFUSE"])
def test_found_color_material_back_face_loses_green_and_blue(mesa, mode):
    """Found: glColorMaterial(GL_BACK, ...) with per-vertex colours: Mesa's back colour gets
    the right red and alpha but wrong green and blue (0 or saturated: the G/B of the tracked
    colour are not used); FRONT and FRONT_AND_BACK are right. lightlab follows the spec."""
    col = [0.2, 0.4, 0.6, 0.5]

    def setup(g):
        g.glLightModeli(g.GL_LIGHT_MODEL_TWO_SIDE, 1)
        g.glLightfv(g.GL_LIGHT0, g.GL_DIFFUSE, [0.5, 0.5, 0.5, 1])
        g.glColorMaterial(g.GL_BACK, getattr(g, mode))
        g.glEnable(g.GL_COLOR_MATERIAL)
    # the vertex faces away (normal -z), so its back side faces light 0 (+z)
    (mf, mb), (of, ob) = both(mesa, setup, [O], [[0, 0, -1]], [col])
    amb = col if "AMBIENT" in mode else [0.2, 0.2, 0.2]
    dif = col if "DIFFUSE" in mode else [0.8, 0.8, 0.8]
    want = [min(1.0, 0.2 * a + 0.5 * d) for a, d in zip(amb[:3], dif[:3])]
    alpha = col[3] if "DIFFUSE" in mode else 1.0
    np.testing.assert_allclose(ob[0], want + [alpha], atol=1e-6)
    np.testing.assert_allclose(mb[0, [0, 3]], ob[0, [0, 3]], atol=1e-5)      # R and A right
    assert np.all(np.abs(mb[0, 1:3] - ob[0, 1:3]) > 0.1)                    # G and B wrong
    np.testing.assert_allclose(mf, of, atol=1e-5)                            # front fine


def test_found_color_material_not_applied_at_enable(mesa):
    """Found: glEnable(GL_COLOR_MATERIAL) does not copy the current colour into the tracked
    material in Mesa (glGetMaterialfv shows the old value until the next glColor); the spec
    ("the indicated parameters always track the current color") and lightlab copy it."""
    for g in (mesa, LightlabGL()):
        g.glColor4f(0.1, 0.2, 0.3, 0.4)
        g.glColorMaterial(g.GL_FRONT, g.GL_AMBIENT)
        g.glEnable(g.GL_COLOR_MATERIAL)
        got = g.glGetMaterialfv(g.GL_FRONT, g.GL_AMBIENT).tolist()
        want = [0.2, 0.2, 0.2, 1.0] if g is mesa else [0.1, 0.2, 0.3, 0.4]
        np.testing.assert_allclose(got, want, rtol=1e-6)
        g.glColor4f(0.5, 0.6, 0.7, 0.8)                       # from here on both track it
        np.testing.assert_allclose(g.glGetMaterialfv(g.GL_FRONT, g.GL_AMBIENT),
                                   [0.5, 0.6, 0.7, 0.8], rtol=1e-6)


@pytest.mark.parametrize("call,pname,value,mesa_first", [
    ("glLightf", "GL_POSITION", 3.0, 3.0),
    ("glLightf", "GL_SPOT_DIRECTION", 2.0, 2.0),
    ("glLightf", "GL_DIFFUSE", 0.5, 0.5),
    ("glLighti", "GL_AMBIENT", 7, 15 / (2 ** 32 - 1)),
])
def test_found_scalar_light_call_with_vector_pname_accepted(mesa, call, pname, value, mesa_first):
    """Found: Mesa accepts glLightf/glLighti with a vector pname and sets (x, 0, 0, 0) (its
    glLightf forwards to glLightfv); the spec (glLightf takes single-valued pnames only) and
    lightlab: INVALID_ENUM, nothing stored."""
    L = mesa.GL_LIGHT1
    o = LightlabGL()
    for g in (mesa, o):
        getattr(g, call)(L, getattr(g, pname), value)
    assert mesa.glGetError() == 0
    assert o.glGetError() == o.GL_INVALID_ENUM
    m = mesa.glGetLightfv(L, getattr(mesa, pname))
    assert m[0] == pytest.approx(mesa_first, rel=1e-6)
    default = {"GL_POSITION": [0, 0, 1, 0], "GL_SPOT_DIRECTION": [0, 0, -1],
               "GL_DIFFUSE": [0, 0, 0, 1], "GL_AMBIENT": [0, 0, 0, 1]}[pname]
    assert o.glGetLightfv(L, getattr(o, pname)).tolist() == default


def test_found_scalar_material_call_with_vector_pname_accepted(mesa):
    """Found: Mesa accepts glMaterialf(GL_FRONT, GL_DIFFUSE, x): no error, first component x and
    the other three read from beyond the single value (undefined). lightlab: INVALID_ENUM."""
    o = LightlabGL()
    for g in (mesa, o):
        g.glMaterialf(g.GL_FRONT, g.GL_DIFFUSE, 0.5)
    assert mesa.glGetError() == 0
    assert mesa.glGetMaterialfv(mesa.GL_FRONT, mesa.GL_DIFFUSE)[0] == 0.5
    assert o.glGetError() == o.GL_INVALID_ENUM
    np.testing.assert_allclose(o.glGetMaterialfv(o.GL_FRONT, o.GL_DIFFUSE), [.8, .8, .8, 1])


@pytest.mark.parametrize("pname,value,stored", [("GL_SPOT_CUTOFF", 90.000001, 90.0),
                                                ("GL_QUADRATIC_ATTENUATION", -1e-50, 0.0),
                                                ("GL_SPOT_EXPONENT", 128.000001, 128.0)])
def test_found_glfloat_parameter_rounding(mesa, pname, value, stored):
    """Found (a precision difference, not a bug on either side): Mesa's glLightf takes a
    GLfloat, so 90.000001 arrives as 90.0 and is accepted; lightlab keeps float64 parameters
    (the spec's float is "at least 32 bits") and rejects it with INVALID_VALUE."""
    L = mesa.GL_LIGHT2
    o = LightlabGL()
    for g in (mesa, o):
        g.glLightf(L, getattr(g, pname), value)
    assert mesa.glGetError() == 0
    assert mesa.glGetLightfv(L, getattr(mesa, pname)).tolist() == [stored]
    assert o.glGetError() == o.GL_INVALID_VALUE
