"""Property tests: the fast evaluator against the float64 reference."""
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from lightlab import reference_shade, shade
from randomstate import random_state, random_vertices

# every test here runs once per evaluator (tests/conftest.py)
pytestmark = pytest.mark.usefixtures("kernel")

SETTINGS = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
seeds = st.integers(0, 2 ** 32 - 1)


def _max_err(a, b):
    """Absolute error on colours; relative to the largest index in colour-index mode."""
    scale = max(1.0, float(np.abs(b.front).max()), float(np.abs(b.back).max()))
    return max(np.abs(a.front - b.front).max(), np.abs(a.back - b.back).max()) / scale


@SETTINGS
@given(seed=seeds, index_mode=st.booleans(), block=st.sampled_from([7, 64, 8192]))
def test_float64_matches_reference(seed, index_mode, block):
    rng = np.random.default_rng(seed)
    s = random_state(rng)
    s.index_mode = index_mode
    V, N = random_vertices(rng, 200, unit_normals=bool(seed % 2))
    assert _max_err(shade(s, V, N, dtype=np.float64, block=block), reference_shade(s, V, N)) <= 1e-12


@SETTINGS
@given(seed=seeds)
def test_float32_within_3e5_on_ordinary_scenes(seed):
    rng = np.random.default_rng(seed)
    s = random_state(rng, max_shininess=128.0)
    V, N = random_vertices(rng, 500, unit_normals=True)
    assert _max_err(shade(s, V, N, dtype=np.float32), reference_shade(s, V, N)) <= 3e-5


@SETTINGS
@given(seed=seeds, dtype=st.sampled_from([np.float32, np.float64]))
def test_terms_sum_to_unclamped_and_match_reference(seed, dtype):
    rng = np.random.default_rng(seed)
    s = random_state(rng)
    V, N = random_vertices(rng, 100)
    r = shade(s, V, N, dtype=dtype, terms=True)
    ref = reference_shade(s, V, N)
    tol = 1e-12 if dtype == np.float64 else 1e-4
    for side in ("front", "back"):
        t = r.terms(side)
        assert set(t) == set(ref.terms(side))
        colour = [v for k, v in t.items() if not k.endswith((".attenuation", ".spot"))]
        total = sum(np.broadcast_to(np.asarray(v, np.float64), (len(V), 3)) for v in colour)
        np.testing.assert_allclose(total, r.unclamped(side)[:, :3], atol=tol * 10, rtol=tol)
        for k, v in ref.terms(side).items():
            np.testing.assert_allclose(np.asarray(t[k], np.float64), v, atol=tol, rtol=tol, err_msg=k)


def _hard_state(rng):
    s = random_state(rng, hard=True)
    for L in s.enabled_lights():
        L = L[1]
        if rng.random() < 0.3:
            L.attenuation = (0.0, float(rng.choice([0.0, 1.0])), float(rng.choice([0.0, 1.0])))
        if rng.random() < 0.3:
            L.position = tuple(float(rng.choice([0.0, 1e20, -1e-30, 3.0])) for _ in range(3)) + (1.0,)
        if rng.random() < 0.2:
            L.spot_direction = (0.0, 0.0, 0.0)
    return s


@SETTINGS
@given(seed=seeds, dtype=st.sampled_from([np.float32, np.float64]))
def test_no_nan_or_inf_on_hard_states(seed, dtype):
    rng = np.random.default_rng(seed)
    s = _hard_state(rng)
    s.index_mode = bool(rng.integers(2))
    V, N = random_vertices(rng, 64, unit_normals=False)
    V[:8] = 0.0                                   # at the eye
    N[8:16] = 0.0                                 # zero normals
    V[16:24] = rng.choice([1e30, -1e30, 1e-30, 0.0], size=(8, 3))
    for L in (L for _, L in s.enabled_lights() if L.position[3] != 0):
        V[24:28] = L.position[:3]                 # at a positional light
    for fn in (lambda: shade(s, V, N, dtype=dtype, terms=True), lambda: reference_shade(s, V, N)):
        r = fn()
        for side in ("front", "back"):
            assert np.all(np.isfinite(r.unclamped(side)))
        assert np.all(np.isfinite(r.front)) and np.all(np.isfinite(r.back))
