"""Issue 19: values past float32 (and float64) range light as they mean, never NaN.

Rule: "Extreme values" in lightlab.shading.reference's docstring."""
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, example, given, settings, strategies as st

from lightlab import LightingState, gl, reference_shade, shade
from lightlab.bench import extremes
from randomstate import random_state, random_vertices

EVALUATORS = {
    "reference": lambda s, V, N: reference_shade(s, V, N),
    "fast-f64": lambda s, V, N: shade(s, V, N, dtype=np.float64, terms=True),
    "fast-f32": lambda s, V, N: shade(s, V, N, dtype=np.float32, terms=True),
}
TOL = {"reference": 1e-12, "fast-f64": 1e-12, "fast-f32": 3e-6}
# every test here runs once per evaluator (tests/conftest.py)
pytestmark = pytest.mark.usefixtures("kernel")


def issue_state(position):
    s = LightingState()
    s.lighting = True
    s.lights[0].enabled = True
    s.lights[0].position = position
    s.front.specular = (1.0, 1.0, 1.0, 1.0)
    s.front.shininess = 10.0
    return s


# The issue's reduced cases. Hand values: a_cm a_cs = 0.04; a light far along +x gives
# n.VP^ ~ 0+ (f = 1, no visible diffuse) and n.h^ = cos 45 deg, (1/sqrt 2)^10 = 1/32;
# a light far along +z gives diffuse 0.8 and specular 1: clamped to 1.
ISSUE_CASES = [((1e39, 0.0, 1.0, 1.0), 0.04 + 1 / 32),
               ((1e300, 0.0, 1.0, 1.0), 0.04 + 1 / 32),
               ((1.0, 0.0, 3e38, 0.001), 1.0),
               ((0.0, 0.0, 1.0, 1e-300), 1.0),
               ((1e300, 0.0, 1606.0, 1e-38), 0.04 + 1 / 32)]


@pytest.mark.parametrize("ev", list(EVALUATORS))
@pytest.mark.parametrize("position,grey", ISSUE_CASES)
def test_issue_cases_light_as_hand_computed(ev, position, grey):
    r = EVALUATORS[ev](issue_state(position), np.array([[0.3, 0.2, -5.0]]), np.array([[0.0, 0.0, 1.0]]))
    np.testing.assert_allclose(np.asarray(r.front, float), [[grey, grey, grey, 1.0]], atol=TOL[ev], rtol=0)
    assert np.isfinite(np.asarray(r.unclamped("front"), float)).all()


@pytest.mark.parametrize("k", [1e-300, 1e-38, 1e-20, 1e38, 1e300])
@pytest.mark.parametrize("ev", list(EVALUATORS))
def test_homogeneous_scale_changes_nothing(ev, k):
    """(x, y, z, w) and k (x, y, z, w) are the same point: lights and vertices scaled by k,
    even so that x/w or the 4-vector leaves float32 or float64, light the same."""
    rng = np.random.default_rng(19)
    for _ in range(8):
        s = random_state(rng)
        V, N = random_vertices(rng, 50)
        want = EVALUATORS[ev](s, V, N)
        t = s.copy()
        for _, L in t.enabled_lights():
            L.position = tuple(k * c for c in L.position)
        Vh = np.concatenate([V, np.ones((len(V), 1))], axis=1) * k
        got = EVALUATORS[ev](t, Vh, N)
        tol = 3e-5 if ev == "fast-f32" else 1e-9
        np.testing.assert_allclose(np.asarray(got.front, float), np.asarray(want.front, float), atol=tol)
        np.testing.assert_allclose(np.asarray(got.back, float), np.asarray(want.back, float), atol=tol)


def test_colour_index_past_float_range_saturates():
    s = issue_state((0.0, 0.0, 1.0, 1.0))
    s.index_mode = True
    s.front.color_indexes = (-1e300, 1e300, 1e300)
    s.lights[0].diffuse = (1e300, 1e300, 1e300, 1.0)
    V, N = np.array([[0.3, 0.2, -5.0]]), np.array([[0.0, 0.0, 1.0]])
    ref = reference_shade(s, V, N).front
    assert np.isfinite(ref).all() and ref[0] == 1e300          # c' = min(c, s_m), c huge
    f64, f32 = (shade(s, V, N, dtype=dt).front for dt in (np.float64, np.float32))
    assert f64[0] == 1e300 and f32[0] == np.finfo(np.float32).max and f32.dtype == np.float32


def test_gl_float_get_saturates_and_double_get_keeps_the_value():
    ctx = gl.Context()
    ctx.glLightfv(gl.GL_LIGHT0, gl.GL_POSITION, [1e300, 0.0, 1.0, 1.0])
    ctx.glMaterialfv(gl.GL_FRONT, gl.GL_EMISSION, [-1e40, 0.0, 0.0, 1.0])
    ctx.glLightModelfv(gl.GL_LIGHT_MODEL_AMBIENT, [3e39, 0.2, 0.2, 1.0])
    assert ctx.glGetError() == gl.GL_NO_ERROR
    fmax = np.finfo(np.float32).max
    assert ctx.glGetLightfv(gl.GL_LIGHT0, gl.GL_POSITION).tolist() == [fmax, 0.0, 1.0, 1.0]
    assert ctx.glGetMaterialfv(gl.GL_FRONT, gl.GL_EMISSION)[0] == -fmax
    assert ctx.glGetFloatv(gl.GL_LIGHT_MODEL_AMBIENT)[0] == fmax
    assert ctx.glGetDoublev(gl.GL_LIGHT_MODEL_AMBIENT)[0] == 3e39
    assert ctx.state().lights[0].position[0] == 1e300
    LightingState.from_dict(ctx.state().to_dict())                # validates as stored
    ctx.glLightfv(gl.GL_LIGHT1, gl.GL_DIFFUSE, [math.inf, 0, 0, 1])  # inf stays inf
    assert ctx.glGetLightfv(gl.GL_LIGHT1, gl.GL_DIFFUSE)[0] == math.inf


def test_gl_position_whose_transform_overflows_is_stored_as_the_same_point():
    ctx = gl.Context()
    ctx.glScalef(1e10, 1e10, 1e10)
    ctx.glLightfv(gl.GL_LIGHT0, gl.GL_POSITION, [1e300, 0.0, 1e300, 1.0])
    ctx.glLightfv(gl.GL_LIGHT0, gl.GL_SPOT_DIRECTION, [1e300, 0.0, -1e300])
    L = ctx.state().lights[0]
    assert all(math.isfinite(c) for c in L.position + L.spot_direction)
    x, _, z, w = L.position                                     # M P / 1e300: same point
    assert x == z and x / w == pytest.approx(1e310 / 1.0, rel=1e-12)
    assert L.spot_direction[0] == -L.spot_direction[2] > 0


SETTINGS = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])


@SETTINGS
@given(seed=st.integers(0, 2 ** 32 - 1))
@example(seed=4297706)   # compiled, colour material: a float64 factor past float32 times 0 (NaN)
def test_extreme_states_shade_finite_in_range(seed):
    """Every field (lights, materials, model, vertices with w, normals, colours) drawn
    from 0, +-1e-45, +-1e-38, +-1e20, +-3e38, +-1e300 and ordinary numbers."""
    rng = np.random.default_rng(seed)
    s = extremes.extreme_state(rng)
    V, N, C = extremes.extreme_vertices(rng, 64)
    for ev in extremes.EVALUATORS:
        assert extremes.check(extremes.evaluate(ev, s, V, N, C, terms=bool(seed % 2)), s.index_mode) == 0, ev


@pytest.mark.slow
def test_a_million_extreme_vertex_evaluations_per_evaluator():
    """The soak: `python -m lightlab.bench.extremes --seed 19` (10^6 vertices each)."""
    r = extremes.run(seed=19, evaluations=1_000_000)
    assert r["bad"] == {e: 0 for e in extremes.EVALUATORS}, r["failures"][:1]
