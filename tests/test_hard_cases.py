"""Each hard-case decision of lighting-notes.md, for the reference and the fast path."""
import math

import numpy as np
import pytest

from lightlab import LightingState, StateError, gl, reference_shade, shade

# every test here runs once per evaluator (tests/conftest.py)
pytestmark = pytest.mark.usefixtures("kernel")

EVALUATORS = {
    "reference": lambda s, V, N: reference_shade(s, V, N),
    "fast-f64": lambda s, V, N: shade(s, V, N, dtype=np.float64, terms=True),
    "fast-f32": lambda s, V, N: shade(s, V, N, dtype=np.float32, terms=True),
}
TOL = {"reference": 1e-12, "fast-f64": 1e-12, "fast-f32": 3e-6}


@pytest.fixture(params=list(EVALUATORS))
def ev(request, kernel):
    if request.param == "reference" and kernel != "numpy":
        pytest.skip("the reference does not depend on the evaluator: run once")
    return request.param


def lit_state(**light):
    s = LightingState()
    s.lighting = True
    L = s.lights[0]
    L.enabled = True
    L.ambient = (0.1, 0.2, 0.3, 1.0)
    L.specular = (1.0, 1.0, 1.0, 1.0)
    s.front.specular = (0.5, 0.5, 0.5, 1.0)
    for k, v in light.items():
        setattr(L, k, v)
    return s


def run(ev, s, V, N):
    r = EVALUATORS[ev](s, np.asarray(V, float), np.asarray(N, float))
    for side in ("front", "back"):
        assert np.all(np.isfinite(r.unclamped(side))), side
    return r


def close(ev, a, b):
    np.testing.assert_allclose(np.asarray(a, float), b, atol=TOL[ev], rtol=0)


@pytest.mark.parametrize("normalize", [False, True])
def test_zero_normal_keeps_only_ambient_terms(ev, normalize):
    s = lit_state()
    s.normalize = normalize
    r = run(ev, s, [[0, 0, -2]], [[0, 0, 0]])
    # e + a_cm a_cs + a_cm a_cl = 0.2*0.2 + 0.2*(0.1, 0.2, 0.3)
    close(ev, r.front[0, :3], [0.06, 0.08, 0.10])


def test_vertex_at_positional_light(ev):
    s = lit_state(position=(1.0, 2.0, -3.0, 1.0), attenuation=(0.5, 1.0, 1.0))
    r = run(ev, s, [[1, 2, -3]], [[0, 0, 1]])
    # VP^ = 0: no diffuse, no specular; att = 1/k0 = 2 on the light's ambient.
    close(ev, r.front[0, :3], 0.04 + 2 * 0.2 * np.array([0.1, 0.2, 0.3]))
    close(ev, r.terms("front")["light0.attenuation"], [2.0])


def test_vertex_at_light_with_k0_zero_saturates_ambient(ev):
    s = lit_state(position=(0.0, 0.0, -3.0, 1.0), attenuation=(0.0, 1.0, 0.0))
    s.lights[0].ambient = (0.5, 0.0, -0.5, 1.0)
    r = run(ev, s, [[0, 0, -3]], [[0, 0, 1]])
    # limit +inf * positive -> 1 after the clamp; * 0 -> the rest; * negative -> 0.
    close(ev, r.front[0, :3], [1.0, 0.04, 0.0])


def test_zero_half_vector_gives_no_specular(ev):
    # Infinite viewer, light shining from straight behind: VP^ = (0,0,-1), h = 0.
    s = lit_state(position=(0.0, 0.0, -1.0, 0.0))
    s.front.shininess = 0.0                       # would give x^0 = 1 if h were used
    r = run(ev, s, [[0, 0, -2]], [[0, 0, -1]])
    # n.VP^ = 1 > 0 so f = 1, but h = 0: ambient + diffuse only.
    close(ev, r.terms("front")["light0.specular"], [[0, 0, 0]])
    close(ev, r.front[0, :3], 0.04 + 0.2 * np.array([0.1, 0.2, 0.3]) + 0.8)


def test_local_viewer_vertex_at_eye_uses_light_direction(ev):
    s = lit_state(position=(0.0, 0.6, 0.8, 0.0))
    s.model.local_viewer = True
    s.front.shininess = 10.0
    r = run(ev, s, [[0, 0, 0]], [[0, 0, 1]])
    # h = VP^ = (0, .6, .8): n.h = 0.8, spec = 0.5 * 0.8^10
    close(ev, r.terms("front")["light0.specular"][0], [0.5 * 0.8 ** 10] * 3)


def test_shininess_zero_gives_full_specular_where_lit(ev):
    s = lit_state(position=(0.0, 0.6, 0.8, 0.0))
    r = run(ev, s, [[0, 0, -1], [0, 0, -1]], [[0, 0, 1], [0, 0, -1]])
    close(ev, r.terms("front")["light0.specular"], [[0.5] * 3, [0.0] * 3])


@pytest.mark.parametrize("exponent", [0.0, 3.0])
def test_cutoff_90_is_the_open_half_space(ev, exponent):
    s = lit_state(position=(0.0, 0.0, 0.0, 1.0), spot_direction=(0.0, 0.0, -1.0),
                  spot_cutoff=90.0, spot_exponent=exponent)
    V = [[0, 0, -1], [1, 0, 0], [0, 0, 1]]        # in front, at 90 degrees, behind
    r = run(ev, s, V, [[0, 0, 1]] * 3)
    close(ev, r.terms("front")["light0.spot"], [1.0, 0.0, 0.0])


def test_cutoff_boundary_is_inclusive(ev):
    # A vertex on the cone edge in exact arithmetic: x = cos(60 deg) = 0.5.
    s = lit_state(position=(0.0, 0.0, 0.0, 1.0), spot_cutoff=60.0, spot_exponent=2.0)
    V = np.array([[math.sqrt(3.0), 0.0, -1.0]])
    x = 1.0 / 2.0  # (-VP^) . (0,0,-1) = 1/2 (the reference decides the rounding)
    ref = reference_shade(s, V, [[0, 0, 1]]).terms("front")["light0.spot"]
    r = run(ev, s, V, [[0, 0, 1]])
    close(ev, r.terms("front")["light0.spot"], ref)
    assert ref[0] in (0.0, pytest.approx(x ** 2))


def test_float32_cone_edge_is_decided_in_float64():
    rng = np.random.default_rng(5)
    s = lit_state(position=(0.0, 0.0, 0.0, 1.0), spot_cutoff=30.0, spot_exponent=0.0)
    c = math.cos(math.radians(30.0))
    ang = math.acos(c) + rng.uniform(-1e-7, 1e-7, 2000)   # straddling the edge
    V = np.stack([np.sin(ang), np.zeros_like(ang), -np.cos(ang)], axis=1) * 3
    N = np.tile([0.0, 0.0, 1.0], (len(V), 1))
    f32 = shade(s, V, N, dtype=np.float32).front
    ref = reference_shade(s, V, N).front
    assert np.abs(f32 - ref).max() <= 3e-5


def test_float32_f_gate_is_decided_in_float64():
    rng = np.random.default_rng(6)
    s = lit_state(position=(1.0, 0.0, 0.0, 0.0))            # grazing light along +x
    s.front.shininess = 0.0
    N = np.stack([rng.uniform(-1e-7, 1e-7, 2000), np.zeros(2000), np.ones(2000)], axis=1)
    V = np.tile([0.0, 0.0, -2.0], (2000, 1))
    f32 = shade(s, V, N, dtype=np.float32).front
    ref = reference_shade(s, V, N).front
    assert np.abs(f32 - ref).max() <= 3e-5


def test_large_exponent_near_peak_float32():
    s = lit_state(position=(0.0, 0.0, 1.0, 0.0))
    s.front.shininess = 128.0
    t = np.linspace(0, 0.05, 4001)                           # n.h from 1 down to ~0.9988
    N = np.stack([np.sin(t), np.zeros_like(t), np.cos(t)], axis=1)
    V = np.tile([0.0, 0.0, -2.0], (len(t), 1))
    f32 = shade(s, V, N, dtype=np.float32, terms=True).terms("front")["light0.specular"]
    ref = reference_shade(s, V, N).terms("front")["light0.specular"]
    assert np.abs(f32 - ref).max() <= 3e-5


@pytest.mark.parametrize("scale", [1e20, 1e30, 1e-30])
def test_extreme_coordinates_float32(scale):
    # A light far (or very near) along +z lights a surface facing +z; Mesa's float32
    # overflow returns black for 1e20.
    s = lit_state(position=(0.0, 0.0, scale, 1.0))
    s.front.specular = (0.0, 0.0, 0.0, 1.0)
    V = [[0.0, 0.0, 0.0]]
    f32 = shade(s, V, [[0, 0, 1]], dtype=np.float32).front
    # 0.2*0.2 + 0.2*a_cl + 0.8 * (n.VP^ = 1)
    np.testing.assert_allclose(f32[0, :3], 0.04 + 0.2 * np.array([0.1, 0.2, 0.3]) + 0.8, atol=3e-6)
    np.testing.assert_allclose(f32, reference_shade(s, V, [[0, 0, 1]]).front, atol=3e-6)


def test_tiny_vertex_offsets_float32():
    # Vertices 1e-30 apart from a light at 1e-30: directions must survive.
    s = lit_state(position=(0.0, 0.0, 1e-30, 1.0))
    V = np.array([[0.0, 0.0, 0.0], [1e-30, 0.0, 0.0]])
    N = np.array([[0.0, 0.0, 1.0]] * 2)
    np.testing.assert_allclose(shade(s, V, N, dtype=np.float32).front,
                               reference_shade(s, V, N).front, atol=3e-6)


def test_gl_api_stores_non_finite_params_and_loader_rejects_them():
    ctx = gl.Context()
    ctx.glLightfv(gl.GL_LIGHT0, gl.GL_DIFFUSE, [math.nan, math.inf, -math.inf, 1.0])
    assert ctx.glGetError() == gl.GL_NO_ERROR
    d = ctx.glGetLightfv(gl.GL_LIGHT0, gl.GL_DIFFUSE)
    assert math.isnan(d[0]) and d[1] == math.inf and d[2] == -math.inf
    bad = ctx.state().to_dict()
    with pytest.raises(StateError) as e:
        LightingState.from_dict(bad)
    assert e.value.path == "lights[0].diffuse[0]"


@pytest.mark.parametrize("dt", [np.float32, np.float64])
def test_power_leaves_no_subnormals_and_changes_nothing_visible(dt):
    """Subnormal factors make later multiplies and the colour matmul crawl; the fast
    evaluator flushes x^s below FLUSH_BELOW (2^-100 in float32, 2^-996 in float64). The
    change is at most FLUSH_BELOW or one ulp; zero, 1/4, 1 and inf are exact."""
    from lightlab.shading.vectors import FLUSH_BELOW, flush_subnormals, power
    fi, below = np.finfo(dt), FLUSH_BELOW[np.dtype(dt)]
    x = np.array([0.0, fi.smallest_subnormal, fi.tiny * 0.3, fi.tiny, below * 0.4, below * 0.6,
                  below * 3.3, 1e-20, 2.0 ** -60, 0.25, 1.0, np.inf], dtype=dt)
    y = flush_subnormals(x.copy())
    assert not np.any((y != 0) & (y < below))
    change = np.abs(y[:-1].astype(float) - x[:-1].astype(float))
    assert np.all(change <= np.maximum(below, fi.eps * x[:-1].astype(float)))
    assert y[0] == 0 and y[-1] == np.inf and np.array_equal(y[-3:], x[-3:])
    base = np.random.default_rng(1).uniform(0, 1, 4096).astype(dt)
    for s in (4.0, 100.0, 128.0):
        p = power(base.copy(), s, np.empty_like(base), np.empty_like(base))
        assert not np.any((p != 0) & (p < below))
        assert np.max(np.abs(p - base.astype(np.float64) ** s)) < (3e-6 if dt is np.float32 else 1e-13)
