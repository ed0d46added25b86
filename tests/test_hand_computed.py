"""The lighting equation on cases worked out by hand (lighting-notes.md, GL 2.1 section 2.14).

Every expected value below is arithmetic written out in the test, never a call to
lightlab.reference_shade. Scenes are set up through the GL API (gl.Context + glXxx) and read
back with ctx.lit_colors (float64, checked to 1e-12); where the modelview is the identity
(object = eye coordinates) the same state is also run through lightlab.shade in float32
(checked to 3e-5).
"""
from __future__ import annotations

import math

import numpy as np
import pytest

import lightlab
from lightlab import gl

# every test here runs once per evaluator (tests/conftest.py)
pytestmark = pytest.mark.usefixtures("kernel")

EXACT = 1e-12
F32 = 3e-5
SQ2, SQ3 = math.sqrt(2.0), math.sqrt(3.0)


# ---------------------------------------------------------------------------- helpers
def lit_ctx(*lights, scene_ambient=(0.0, 0.0, 0.0, 1.0)):
    """Lighting on, the given lights enabled, scene ambient (default here: black, so
    each case isolates its own term; None keeps GL's (0.2, 0.2, 0.2, 1))."""
    c = gl.Context()
    c.glEnable(gl.GL_LIGHTING)
    for i in lights:
        c.glEnable(gl.GL_LIGHT0 + i)
    if scene_ambient is not None:
        c.glLightModelfv(gl.GL_LIGHT_MODEL_AMBIENT, scene_ambient)
    return c


def rgba(*v):
    """An expected colour: 3 values get alpha 1."""
    return list(v) + [1.0] if len(v) == 3 else list(v)


def check(ctx, vertices, normals, front, back=None, colors=None, f32=True):
    """lit_colors == expected to 1e-12; lightlab.shade float32 to 3e-5 (identity modelview)."""
    assert ctx.glGetError() == gl.GL_NO_ERROR, "the scene setup itself raised a GL error"
    V = np.asarray(vertices, dtype=np.float64).reshape(-1, 3)
    N = np.asarray(normals, dtype=np.float64).reshape(-1, 3)
    exp_front = np.broadcast_to(np.asarray(front, dtype=np.float64), (len(V), 4))
    f, b = ctx.lit_colors(V, N, colors)
    np.testing.assert_allclose(f, exp_front, rtol=0, atol=EXACT)
    if back is not None:
        exp_back = np.broadcast_to(np.asarray(back, dtype=np.float64), (len(V), 4))
        np.testing.assert_allclose(b, exp_back, rtol=0, atol=EXACT)
    if f32:
        assert np.array_equal(ctx.glGetDoublev(gl.GL_MODELVIEW_MATRIX), np.eye(4).ravel())
        s = ctx.state()
        use_colors = colors if s.color_material.enabled else None
        r = lightlab.shade(s, V, N, dtype=np.float32, colors=use_colors)
        assert r.front.dtype == np.float32
        np.testing.assert_allclose(r.front, exp_front, rtol=0, atol=F32)
        if back is not None:
            np.testing.assert_allclose(r.back, exp_back, rtol=0, atol=F32)
    return f, b


def shade_terms(ctx, vertices, normals, dtype=np.float64, **kw):
    s = ctx.state()
    for k, v in kw.items():
        setattr(s, k, v)
    return lightlab.shade(s, np.asarray(vertices, float).reshape(-1, 3),
                          np.asarray(normals, float).reshape(-1, 3), dtype=dtype, terms=True)


O, Z = (0.0, 0.0, 0.0), (0.0, 0.0, 1.0)
BLACK = (0.0, 0.0, 0.0, 1.0)


# ---------------------------------------------------------------------------- RGBA terms
def test_emission_alone():
    # no light enabled, scene ambient black: c = e_cm; alpha = d_cm alpha (1), not e_cm's 0.2
    c = lit_ctx()
    c.glMaterialfv(gl.GL_FRONT, gl.GL_EMISSION, (0.3, 0.5, 0.1, 0.2))
    check(c, [O], [Z], rgba(0.3, 0.5, 0.1))


def test_default_scene_ambient_times_default_material_ambient():
    # GL defaults: a_cs = 0.2, a_cm = 0.2 -> 0.04, whatever the normal
    c = lit_ctx(scene_ambient=None)
    check(c, [O, O], [Z, (0, 0, -1)], rgba(0.04, 0.04, 0.04))


def test_scene_ambient_negative_and_above_one_then_clamped():
    # a_cm = 0.4; a_cs = (0.5, -0.5, 3.0): a_cm*a_cs = (0.2, -0.2, 1.2) -> clamp (0.2, 0, 1)
    c = lit_ctx(scene_ambient=(0.5, -0.5, 3.0, 1.0))
    c.glMaterialfv(gl.GL_FRONT, gl.GL_AMBIENT, (0.4, 0.4, 0.4, 1.0))
    check(c, [O], [Z], rgba(0.2, 0.0, 1.0))
    r = shade_terms(c, [O], [Z])
    np.testing.assert_allclose(r.unclamped("front")[0], [0.2, -0.2, 1.2, 1.0], atol=EXACT)
    np.testing.assert_allclose(r.terms("front")["scene_ambient"], [0.2, -0.2, 1.2], atol=EXACT)
    assert r.clamp_map("front")[0].tolist() == [False, True, True]


def test_light_ambient_independent_of_normal():
    # LIGHT1 has black diffuse/specular by default; a_cli = (0.5, 0.25, 1), a_cm = (0.2, 0.4, 0.6)
    # -> (0.1, 0.1, 0.6), also for a normal facing away from the light
    c = lit_ctx(1)
    c.glLightfv(gl.GL_LIGHT1, gl.GL_AMBIENT, (0.5, 0.25, 1.0, 1.0))
    c.glMaterialfv(gl.GL_FRONT, gl.GL_AMBIENT, (0.2, 0.4, 0.6, 1.0))
    check(c, [O, O], [Z, (0, 0, -1)], rgba(0.1, 0.1, 0.6))


def test_diffuse_lambert_at_60_degrees():
    # P = (sqrt3, 0, 1, 0), |P| = 2 -> VP^ = (sqrt3/2, 0, 1/2); n = z: n.VP^ = cos 60 = 1/2
    # d_cm*d_cli = (0.8, 0.6, 0.4)*(1, 0.5, 1) = (0.8, 0.3, 0.4); * 1/2 = (0.4, 0.15, 0.2)
    # second normal (-sqrt3/2, 0, 1/2): n.VP^ = -3/4 + 1/4 = -1/2 -> 0 (black)
    c = lit_ctx(0)
    c.glLightfv(gl.GL_LIGHT0, gl.GL_POSITION, (SQ3, 0.0, 1.0, 0.0))
    c.glLightfv(gl.GL_LIGHT0, gl.GL_DIFFUSE, (1.0, 0.5, 1.0, 1.0))
    c.glMaterialfv(gl.GL_FRONT, gl.GL_DIFFUSE, (0.8, 0.6, 0.4, 1.0))
    f, _ = check(c, [O, O], [Z, (-SQ3 / 2, 0, 0.5)], [rgba(0.4, 0.15, 0.2), rgba(0, 0, 0)])
    assert f.shape == (2, 4)


def _specular_scene(shininess, light_dir, s_cm=(1.0, 1.0, 1.0, 1.0)):
    c = lit_ctx(0)
    c.glLightfv(gl.GL_LIGHT0, gl.GL_POSITION, tuple(light_dir) + (0.0,))
    c.glMaterialfv(gl.GL_FRONT, gl.GL_DIFFUSE, BLACK)        # isolate the specular term
    c.glMaterialfv(gl.GL_FRONT, gl.GL_SPECULAR, s_cm)
    c.glMaterialf(gl.GL_FRONT, gl.GL_SHININESS, shininess)
    return c


def test_specular_half_vector_infinite_viewer():
    # VP^ = (sqrt3/2, 0, 1/2) (60 deg from z), infinite viewer: h = VP^ + (0,0,1)
    # = (sqrt3/2, 0, 3/2), |h| = sqrt(3/4 + 9/4) = sqrt3, h^ = (1/2, 0, sqrt3/2): 30 deg
    # n.h^ = sqrt3/2; ^10 = (3/4)^5 = 243/1024 = 0.2373046875; times s_cm = (1, 0.5, 0.25)
    c = _specular_scene(10.0, (SQ3 / 2, 0.0, 0.5), s_cm=(1.0, 0.5, 0.25, 1.0))
    k = 243.0 / 1024.0
    check(c, [O], [Z], rgba(k, 0.5 * k, 0.25 * k))


def test_specular_gate_f_i_surface_facing_away_from_light():
    # VP^ = (1,0,0); h^ = (1,0,1)/sqrt2; shininess 1, normals unnormalised (no GL_NORMALIZE)
    # n1 = (-0.1, 0, 1): n.VP^ = -0.1 <= 0 -> f_i = 0 -> no highlight, although n.h^ = 0.9/sqrt2 > 0
    # n2 = ( 0.1, 0, 1): n.VP^ =  0.1 >  0 -> (n.h^)^1 = 1.1/sqrt2
    c = _specular_scene(1.0, (1.0, 0.0, 0.0))
    g = 1.1 / SQ2
    check(c, [O, O], [(-0.1, 0, 1), (0.1, 0, 1)], [rgba(0, 0, 0), rgba(g, g, g)])


def test_shininess_zero_gives_one_wherever_f_is_one():
    # s_rm = 0: (n.h^)^0 = 1 where n.VP^ > 0; VP^ at 60 deg -> specular = s_cm = 0.3;
    # a normal facing away (n.VP^ < 0) -> 0
    c = _specular_scene(0.0, (SQ3 / 2, 0.0, 0.5), s_cm=(0.3, 0.3, 0.3, 1.0))
    check(c, [O, O], [Z, (0, 0, -1)], [rgba(0.3, 0.3, 0.3), rgba(0, 0, 0)])


def test_local_viewer_changes_the_highlight():
    # light along z (directional), n = z, s_rm = 4, s_cm = 0.5, vertex V = (1, 0, -1)
    # infinite viewer: h^ = z, n.h^ = 1 -> 0.5
    # local viewer: VP^_e = -V^ = (-1, 0, 1)/sqrt2 (45 deg), h^ bisects z and VP^_e: 22.5 deg
    # cos^4(22.5) = ((1 + cos 45)/2)^2 = ((2 + sqrt2)/4)^2 = (3 + 2 sqrt2)/8; * 0.5
    c = _specular_scene(4.0, (0.0, 0.0, 1.0), s_cm=(0.5, 0.5, 0.5, 1.0))
    V = [(1.0, 0.0, -1.0)]
    check(c, V, [Z], rgba(0.5, 0.5, 0.5))
    c.glLightModeli(gl.GL_LIGHT_MODEL_LOCAL_VIEWER, gl.GL_TRUE)
    k = 0.5 * (3 + 2 * SQ2) / 8
    check(c, V, [Z], rgba(k, k, k))


def test_attenuation_at_distance_five():
    # positional light P = (0, 4, 3, 1), vertex at the origin: VP = (0,4,3), d = 5,
    # VP^ = (0, 0.8, 0.6), n = z: n.VP^ = 0.6; k = (1, 0.5, 0.25): 1 + 2.5 + 6.25 = 9.75
    # ambient a_cm*a_cli = 0.2*0.5 = 0.1; diffuse 0.8*1*0.6 = 0.48 -> (0.1 + 0.48)/9.75
    c = lit_ctx(0)
    c.glLightfv(gl.GL_LIGHT0, gl.GL_POSITION, (0.0, 4.0, 3.0, 1.0))
    c.glLightfv(gl.GL_LIGHT0, gl.GL_AMBIENT, (0.5, 0.5, 0.5, 1.0))
    c.glLightf(gl.GL_LIGHT0, gl.GL_CONSTANT_ATTENUATION, 1.0)
    c.glLightf(gl.GL_LIGHT0, gl.GL_LINEAR_ATTENUATION, 0.5)
    c.glLightf(gl.GL_LIGHT0, gl.GL_QUADRATIC_ATTENUATION, 0.25)
    v = 0.58 / 9.75
    check(c, [O], [Z], rgba(v, v, v))
    t = shade_terms(c, [O], [Z]).terms("front")
    np.testing.assert_allclose(t["light0.attenuation"], [1 / 9.75], rtol=0, atol=EXACT)
    np.testing.assert_allclose(t["light0.ambient"], [[0.1 / 9.75] * 3], rtol=0, atol=EXACT)
    np.testing.assert_allclose(t["light0.diffuse"], [[0.48 / 9.75] * 3], rtol=0, atol=EXACT)


def test_spot_inside_outside_and_exponent():
    # light at (0,0,5), spot direction -z, cutoff 60 (cos = 0.5), exponent 2, n = z
    # A = origin:  -VP^ = -z, x = 1 -> spot 1; n.VP^ = 1 -> 0.8
    # B = (5,0,0): VP = (-5,0,5), VP^ = (-1,0,1)/sqrt2, x = 1/sqrt2 >= 0.5 -> spot (1/sqrt2)^2 = 1/2
    #              n.VP^ = 1/sqrt2 -> 0.8 * 1/sqrt2 * 1/2 = 0.2 sqrt2
    # C = (10,0,0): VP = (-10,0,5), x = 5/sqrt125 = 1/sqrt5 = 0.447 < 0.5 -> outside: 0,
    #              though n.VP^ = 1/sqrt5 > 0 would light it
    c = lit_ctx(0)
    c.glLightfv(gl.GL_LIGHT0, gl.GL_POSITION, (0.0, 0.0, 5.0, 1.0))
    c.glLightfv(gl.GL_LIGHT0, gl.GL_SPOT_DIRECTION, (0.0, 0.0, -1.0))
    c.glLightf(gl.GL_LIGHT0, gl.GL_SPOT_CUTOFF, 60.0)
    c.glLightf(gl.GL_LIGHT0, gl.GL_SPOT_EXPONENT, 2.0)
    b = 0.2 * SQ2
    check(c, [O, (5, 0, 0), (10, 0, 0)], [Z, Z, Z],
          [rgba(0.8, 0.8, 0.8), rgba(b, b, b), rgba(0, 0, 0)])
    t = shade_terms(c, [O, (5, 0, 0), (10, 0, 0)], [Z, Z, Z]).terms("front")
    np.testing.assert_allclose(t["light0.spot"], [1.0, 0.5, 0.0], rtol=0, atol=EXACT)


def test_directional_spot_light():
    # P = (0,0,1,0): VP^ = z everywhere; spot direction (1,0,-1) (normalised: /sqrt2)
    # x = (-z).(1,0,-1)/sqrt2 = 1/sqrt2; cutoff 60: inside, exponent 2 -> spot 1/2 everywhere
    # ambient 0.2*0.5 = 0.1 and diffuse 0.8*1 (n = z), both * 1/2 -> 0.45 at any vertex
    # cutoff 30 (cos = 0.866 > 0.707): outside -> 0, ambient included
    c = lit_ctx(0)
    c.glLightfv(gl.GL_LIGHT0, gl.GL_AMBIENT, (0.5, 0.5, 0.5, 1.0))
    c.glLightfv(gl.GL_LIGHT0, gl.GL_SPOT_DIRECTION, (1.0, 0.0, -1.0))
    c.glLightf(gl.GL_LIGHT0, gl.GL_SPOT_CUTOFF, 60.0)
    c.glLightf(gl.GL_LIGHT0, gl.GL_SPOT_EXPONENT, 2.0)
    verts = [O, (100.0, -50.0, -30.0)]
    check(c, verts, [Z, Z], rgba(0.45, 0.45, 0.45))
    c.glLightf(gl.GL_LIGHT0, gl.GL_SPOT_CUTOFF, 30.0)
    check(c, verts, [Z, Z], rgba(0, 0, 0))


def test_two_sided_back_material_with_reversed_normal():
    # TWO_SIDE on, GL default scene ambient 0.2 and material ambient 0.2 (0.04 each side)
    # back diffuse (0.2, 0.4, 0.6, 0.5); light 0 default: direction z, white
    # n = -z: front n.L = -1 -> 0.04; back uses -n = z: (0.2, 0.4, 0.6) + 0.04, alpha 0.5
    # n = +z: front 0.8 + 0.04 = 0.84; back -n = -z -> 0.04, alpha 0.5
    c = lit_ctx(0, scene_ambient=None)
    c.glLightModeli(gl.GL_LIGHT_MODEL_TWO_SIDE, gl.GL_TRUE)
    c.glMaterialfv(gl.GL_BACK, gl.GL_DIFFUSE, (0.2, 0.4, 0.6, 0.5))
    check(c, [O, O], [(0, 0, -1), Z],
          front=[rgba(0.04, 0.04, 0.04), rgba(0.84, 0.84, 0.84)],
          back=[rgba(0.24, 0.44, 0.64, 0.5), rgba(0.04, 0.04, 0.04, 0.5)])


def test_alpha_is_the_diffuse_alpha():
    # every other alpha differs; the result's alpha is d_cm's 0.3 (then clamped to [0,1])
    c = lit_ctx(0, scene_ambient=(0.2, 0.2, 0.2, 0.5))
    c.glLightfv(gl.GL_LIGHT0, gl.GL_DIFFUSE, (1.0, 1.0, 1.0, 0.1))
    c.glMaterialfv(gl.GL_FRONT, gl.GL_EMISSION, (0.0, 0.0, 0.0, 0.9))
    c.glMaterialfv(gl.GL_FRONT, gl.GL_AMBIENT, (0.2, 0.2, 0.2, 0.7))
    c.glMaterialfv(gl.GL_FRONT, gl.GL_DIFFUSE, (0.5, 0.5, 0.5, 0.3))
    # rgb: 0.2*0.2 + 0.5*1 = 0.54
    check(c, [O], [Z], rgba(0.54, 0.54, 0.54, 0.3))
    c.glMaterialfv(gl.GL_FRONT, gl.GL_DIFFUSE, (0.5, 0.5, 0.5, 1.5))
    check(c, [O], [Z], rgba(0.54, 0.54, 0.54, 1.0))


def test_clamping_of_a_sum_above_one():
    # emission 0.7 + diffuse 0.8 (n = L) = 1.5 -> 1; the blue channel 0 + 0.8 stays 0.8
    c = lit_ctx(0)
    c.glMaterialfv(gl.GL_FRONT, gl.GL_EMISSION, (0.7, 0.7, 0.0, 1.0))
    check(c, [O], [Z], rgba(1.0, 1.0, 0.8))
    r = shade_terms(c, [O], [Z])
    np.testing.assert_allclose(r.unclamped("front")[0], [1.5, 1.5, 0.8, 1.0], atol=EXACT)
    assert r.clamp_map("front")[0].tolist() == [True, True, False]


def test_separate_specular_clamps_primary_and_secondary_separately():
    # emission (-0.5, 0.2, 1.4), scene ambient black, d_cm = 0; specular: light along n, so
    # n.h^ = 1 -> s_cm*s_cli = 0.6. primary = (-0.5, 0.2, 1.4), secondary = 0.6
    # single:   clamp(primary + secondary) = clamp(0.1, 0.8, 2.0) = (0.1, 0.8, 1)
    # separate: clamp(clamp(p) + clamp(s)) = clamp(0 + 0.6, 0.2 + 0.6, 1 + 0.6) = (0.6, 0.8, 1)
    c = _specular_scene(10.0, (0.0, 0.0, 1.0), s_cm=(0.6, 0.6, 0.6, 1.0))
    c.glMaterialfv(gl.GL_FRONT, gl.GL_EMISSION, (-0.5, 0.2, 1.4, 1.0))
    check(c, [O], [Z], rgba(0.1, 0.8, 1.0))
    c.glLightModeli(gl.GL_LIGHT_MODEL_COLOR_CONTROL, gl.GL_SEPARATE_SPECULAR_COLOR)
    check(c, [O], [Z], rgba(0.6, 0.8, 1.0))
    # the unclamped sum is the same in both modes
    np.testing.assert_allclose(shade_terms(c, [O], [Z]).unclamped("front")[0],
                               [0.1, 0.8, 2.0, 1.0], atol=EXACT)


def test_color_material_diffuse_tracks_glcolor_and_per_vertex_colors():
    # glColorMaterial(FRONT, DIFFUSE): d_cm = current colour; a_cm stays 0.2 (0.04 ambient)
    # glColor4f(0.5, 0.25, 1, 0.6), n = L: (0.5 + 0.04, 0.25 + 0.04, 1 + 0.04 -> 1), alpha 0.6
    c = lit_ctx(0, scene_ambient=None)
    c.glColorMaterial(gl.GL_FRONT, gl.GL_DIFFUSE)
    c.glEnable(gl.GL_COLOR_MATERIAL)
    c.glColor4f(0.5, 0.25, 1.0, 0.6)
    check(c, [O], [Z], rgba(0.54, 0.29, 1.0, 0.6))
    np.testing.assert_allclose(c.glGetMaterialfv(gl.GL_FRONT, gl.GL_DIFFUSE), [0.5, 0.25, 1.0, 0.6])
    np.testing.assert_allclose(c.glGetMaterialfv(gl.GL_BACK, gl.GL_DIFFUSE), [0.8, 0.8, 0.8, 1.0])
    # per-vertex colours= replace d_cm vertex by vertex
    cols = np.array([[0.1, 0.2, 0.3, 0.4], [1.0, 0.0, 0.5, 1.0]])
    check(c, [O, O], [Z, Z], [rgba(0.14, 0.24, 0.34, 0.4), rgba(1.0, 0.04, 0.54, 1.0)],
          colors=cols)


def test_color_material_ambient_and_diffuse_default_mode():
    # default glColorMaterial(FRONT_AND_BACK, AMBIENT_AND_DIFFUSE); colour (0.5, 0.5, 0.5, 1)
    # a_cs 0.2 * 0.5 = 0.1 plus light ambient 0.4 * 0.5 = 0.2, diffuse 0.5 * n.L (1/2 at 60 deg)
    # = 0.25 -> 0.55
    c = lit_ctx(0, scene_ambient=(0.2, 0.2, 0.2, 1.0))
    c.glLightfv(gl.GL_LIGHT0, gl.GL_AMBIENT, (0.4, 0.4, 0.4, 1.0))
    c.glLightfv(gl.GL_LIGHT0, gl.GL_POSITION, (SQ3, 0.0, 1.0, 0.0))
    c.glEnable(gl.GL_COLOR_MATERIAL)
    c.glColor3f(0.5, 0.5, 0.5)
    check(c, [O], [Z], rgba(0.55, 0.55, 0.55))


# ---------------------------------------------------------------------------- colour index
def _index_ctx(diffuse, specular, indexes, shininess=10.0):
    c = gl.Context(index_mode=True)
    c.glEnable(gl.GL_LIGHTING)
    c.glEnable(gl.GL_LIGHT0)
    c.glLightfv(gl.GL_LIGHT0, gl.GL_DIFFUSE, diffuse)
    c.glLightfv(gl.GL_LIGHT0, gl.GL_SPECULAR, specular)
    c.glMaterialfv(gl.GL_FRONT, gl.GL_COLOR_INDEXES, indexes)
    c.glMaterialf(gl.GL_FRONT, gl.GL_SHININESS, shininess)
    assert c.glGetError() == gl.GL_NO_ERROR
    return c


def _check_index(c, normals, expected):
    V = np.zeros((len(normals), 3))
    N = np.asarray(normals, float)
    f, b = c.lit_indices(V, N)
    assert f.shape == (len(normals),) and f.dtype == np.float64
    np.testing.assert_allclose(f, expected, rtol=0, atol=EXACT)
    r = lightlab.shade(c.state(), V, N, dtype=np.float32)
    np.testing.assert_allclose(r.front, expected, rtol=F32, atol=F32)


def test_color_index_formula():
    # d_l = .30*1 + .59*0.5 + .11*0 = 0.595; s_l = (.30 + .59 + .11)*0.5 = 0.5
    # n = L = z: n.VP^ = 1, n.h^ = 1 -> d = 0.595, s = 0.5 = s'
    # (a_m, d_m, s_m) = (10, 50, 200): c = 10 + 0.595*(1-0.5)*40 + 0.5*190 = 10 + 11.9 + 95 = 116.9
    # n = -z: d = s = 0 -> c = a_m = 10
    c = _index_ctx((1.0, 0.5, 0.0, 1.0), (0.5, 0.5, 0.5, 1.0), (10.0, 50.0, 200.0))
    _check_index(c, [Z, (0, 0, -1)], [116.9, 10.0])


def test_color_index_clamps_c_to_s_m_and_s_to_one():
    # d_l = 1 (white), s_l = 0: indexes (0, 100, 50): c = 0 + 1*1*100 = 100 -> c' = min(100, 50) = 50
    c = _index_ctx((1.0, 1.0, 1.0, 1.0), (0.0, 0.0, 0.0, 1.0), (0.0, 100.0, 50.0))
    _check_index(c, [Z], [50.0])
    # s_l = 3 -> s = 3, s' = min(3, 1) = 1: c = a_m + d*0*(..) + 1*(s_m - a_m) = s_m = 200
    c = _index_ctx((1.0, 1.0, 1.0, 1.0), (3.0, 3.0, 3.0, 1.0), (10.0, 50.0, 200.0))
    _check_index(c, [Z], [200.0])


# ---------------------------------------------------------------------------- man page reading
def test_manpage_specular_reading_differs_from_the_spec():
    # VP^ at 60 deg from z, infinite viewer VP^_e = z, n = z, s_rm = 10, s_cm = 1, d_cm = 0
    # spec: n.h^ = cos 30 -> (3/4)^5 = 243/1024
    # man page literally: (VP^_e . VP^)^10 = (cos 60)^10 = 1/1024
    # and for n = -z (facing away): spec 0 (f_i = 0); man page text has no n at all: 1/1024
    c = _specular_scene(10.0, (SQ3 / 2, 0.0, 0.5))
    verts, norms = [O, O], [Z, (0, 0, -1)]
    spec = shade_terms(c, verts, norms)
    np.testing.assert_allclose(spec.front[:, 0], [243 / 1024, 0.0], rtol=0, atol=EXACT)
    assert c.state().specular_formula == "half_vector"          # the default is the spec
    for dtype, tol in ((np.float64, EXACT), (np.float32, F32)):
        man = shade_terms(c, verts, norms, dtype=dtype, specular_formula="manpage")
        np.testing.assert_allclose(man.front[:, :3], [[1 / 1024] * 3] * 2, rtol=0, atol=tol)
    assert any("man page" in line for line in man.plan.describe())
    assert not any("man page" in line for line in spec.plan.describe())


# ---------------------------------------------------------------------------- terms and plan
def test_terms_sum_to_unclamped_multi_light():
    # light 0: directional z, white, n.L = 1 -> diffuse 0.8; specular (s_cm 0.5, n.h^ = 1) 0.5
    # light 1: positional (0,0,2), k = (0, 0, 1): d = 2, att = 1/4; diffuse (1, 0, 0)*0.8*1/4 = 0.2 red;
    #          ambient a_cm 0.2 * (1,1,1)*1/4 = 0.05; n.h^: h = z + z -> 1: specular (s_cli = 0) 0
    # light 2: directional x, white diffuse: n.L = 0 -> diffuse 0; ambient 0.2*0.5 = 0.1
    # emission (0.1, 0, 0), scene ambient 0.2*0.2 = 0.04
    # red   = 0.1 + 0.04 + 0.8 + 0.5 + 0.2 + 0.05 + 0.1 = 1.79
    # green = 0   + 0.04 + 0.8 + 0.5 + 0   + 0.05 + 0.1 = 1.49
    c = lit_ctx(0, 1, 2, scene_ambient=None)
    c.glMaterialfv(gl.GL_FRONT, gl.GL_EMISSION, (0.1, 0.0, 0.0, 1.0))
    c.glMaterialfv(gl.GL_FRONT, gl.GL_SPECULAR, (0.5, 0.5, 0.5, 1.0))
    c.glMaterialf(gl.GL_FRONT, gl.GL_SHININESS, 20.0)
    c.glLightfv(gl.GL_LIGHT1, gl.GL_POSITION, (0.0, 0.0, 2.0, 1.0))
    c.glLightfv(gl.GL_LIGHT1, gl.GL_DIFFUSE, (1.0, 0.0, 0.0, 1.0))
    c.glLightfv(gl.GL_LIGHT1, gl.GL_AMBIENT, (1.0, 1.0, 1.0, 1.0))
    c.glLightf(gl.GL_LIGHT1, gl.GL_CONSTANT_ATTENUATION, 0.0)
    c.glLightf(gl.GL_LIGHT1, gl.GL_QUADRATIC_ATTENUATION, 1.0)
    c.glLightfv(gl.GL_LIGHT2, gl.GL_POSITION, (1.0, 0.0, 0.0, 0.0))
    c.glLightfv(gl.GL_LIGHT2, gl.GL_AMBIENT, (0.5, 0.5, 0.5, 1.0))
    c.glLightfv(gl.GL_LIGHT2, gl.GL_DIFFUSE, (1.0, 1.0, 1.0, 1.0))
    check(c, [O], [Z], rgba(1.0, 1.0, 1.0))
    r = shade_terms(c, [O], [Z])
    t = r.terms("front")
    expected_keys = {"emission", "scene_ambient"} | {
        f"light{i}.{p}" for i in (0, 1, 2)
        for p in ("ambient", "diffuse", "specular", "attenuation", "spot")}
    assert set(t) == expected_keys
    unc = r.unclamped("front")
    np.testing.assert_allclose(unc[0], [1.79, 1.49, 1.49, 1.0], rtol=0, atol=EXACT)
    colour_sum = t["emission"] + t["scene_ambient"] + sum(
        t[f"light{i}.{p}"] for i in (0, 1, 2) for p in ("ambient", "diffuse", "specular"))
    np.testing.assert_allclose(colour_sum, unc[:, :3], rtol=0, atol=EXACT)
    np.testing.assert_allclose(t["light1.attenuation"], [0.25], atol=EXACT)
    np.testing.assert_allclose(t["light1.diffuse"], [[0.2, 0.0, 0.0]], atol=EXACT)
    np.testing.assert_allclose(t["light0.specular"], [[0.5, 0.5, 0.5]], atol=EXACT)
    np.testing.assert_allclose(t["light2.diffuse"], [[0.0, 0.0, 0.0]], atol=EXACT)
    assert set(r.terms("back")) == expected_keys                 # one-sided: back = front
    text = "\n".join(r.plan.describe())
    assert "light 0: attenuation (1,0,0): skipped." in text
    assert "light 2: attenuation (1,0,0): skipped." in text
    assert "light 1: attenuation 1/(k0 + k1 d + k2 d^2) per vertex." in text
    assert "light 0: cutoff 180: spot factor skipped." in text
    assert "light 1: specular skipped: its colour product is zero." in text   # s_cl1 = 0
    assert "light 0: specular skipped" not in text
    assert "3 light(s) enabled" in text


def test_plan_names_skipped_kernels():
    # GL defaults + light 0: its ambient (0,0,0) and material specular (0,0,0) products are zero
    c = lit_ctx(0, scene_ambient=None)
    r = shade_terms(c, [O], [Z])
    lines = r.plan.describe()
    assert "light 0: attenuation (1,0,0): skipped." in lines
    assert "light 0: ambient skipped: its colour product is zero." in lines
    assert "light 0: specular skipped: its colour product is zero." in lines
    assert "one-sided: no back colour is computed." in lines
    # the skipped kernels still report zero terms
    np.testing.assert_allclose(r.terms("front")["light0.specular"], [[0, 0, 0]], atol=0)
    np.testing.assert_allclose(r.front, [rgba(0.84, 0.84, 0.84)], atol=EXACT)


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_color_material_terms_shapes_and_values(dtype):
    # GL_COLOR_MATERIAL(FRONT, DIFFUSE) with per-vertex colours: only d_cm varies per vertex, so
    # "emission" and "scene_ambient" are constants, shape (3,) as lightlab.shade documents:
    # emission (0.1, 0.2, 0.3); scene ambient 0.2*0.2 = 0.04; diffuse = colour * n.L (1)
    c = lit_ctx(0, scene_ambient=None)
    c.glMaterialfv(gl.GL_FRONT, gl.GL_EMISSION, (0.1, 0.2, 0.3, 1.0))
    c.glColorMaterial(gl.GL_FRONT, gl.GL_DIFFUSE)
    c.glEnable(gl.GL_COLOR_MATERIAL)
    cols = np.array([[0.5, 0.0, 0.0, 1.0], [0.0, 0.25, 0.0, 0.5]])
    r = lightlab.shade(c.state(), np.zeros((2, 3)), np.tile(Z, (2, 1)), dtype=dtype, terms=True,
                       colors=cols)
    tol = EXACT if dtype == np.float64 else F32
    t = r.terms("front")
    np.testing.assert_allclose(t["light0.diffuse"], cols[:, :3], rtol=0, atol=tol)
    np.testing.assert_allclose(r.front, [[0.64, 0.24, 0.34, 1.0], [0.14, 0.49, 0.34, 0.5]],
                               rtol=0, atol=tol)
    assert np.shape(t["emission"]) == (3,)
    assert np.shape(t["scene_ambient"]) == (3,)
    np.testing.assert_allclose(t["emission"], [0.1, 0.2, 0.3], rtol=0, atol=tol)
    np.testing.assert_allclose(t["scene_ambient"], [0.04, 0.04, 0.04], rtol=0, atol=tol)
