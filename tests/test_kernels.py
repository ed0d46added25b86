"""The compiled evaluator's own parts: choosing it, its powers, its plan words, its cache."""
import numpy as np
import pytest

from lightlab import reference_shade, shade
from lightlab.bench import scenes
from lightlab.shading import compiled

needs_numba = pytest.mark.skipif(not compiled.available(), reason="numba not installed")


def test_kernel_fixture_selects_the_evaluator(kernel):
    r = shade(scenes.scene("S1"), *scenes.vertices(10))
    assert r.plan.kernel == kernel
    words = " ".join(r.plan.describe())
    assert f"evaluator: {kernel}" in words


def test_bad_kernel_names_are_rejected(monkeypatch):
    with pytest.raises(ValueError, match="kernel must be one of numpy, compiled, got 'gpu'"):
        shade(scenes.scene("S1"), *scenes.vertices(4), kernel="gpu")
    monkeypatch.setenv("LIGHTLAB_KERNEL", "fast")
    with pytest.raises(ValueError, match=r"\$LIGHTLAB_KERNEL must be one of"):
        shade(scenes.scene("S1"), *scenes.vertices(4))


def test_power_modes_need_the_compiled_float32_path():
    with pytest.raises(ValueError, match="power='poly' needs kernel='compiled'"):
        shade(scenes.scene("S1"), *scenes.vertices(4), kernel="numpy", power="poly")
    with pytest.raises(ValueError, match="power must be one of"):
        shade(scenes.scene("S1"), *scenes.vertices(4), power="cubic")


@needs_numba
@pytest.mark.parametrize("power, tol", [("exact", 2e-7), ("poly", 3e-7), ("poly-low", 2e-2),
                                        ("table", 3e-2)])
@pytest.mark.parametrize("s", [0.0339, 0.5, 4.0, 30.0, 100.0, 128.0])
def test_power_accuracy_and_no_subnormals(power, tol, s):
    """x^s over [0, 1] per mode against float64 pow (the table: Mesa's 256 entries), through
    the kernel's own power rows; results never in (0, 2^-100)."""
    from lightlab.shading import kernels as K
    x = np.concatenate([np.linspace(0, 1, 4097), [0.0, 1e-30, 1e-38, 1e-41, 1e-45, 0.5 ** 0.5,
                                                  2 ** -0.5 + 1e-7]])
    x = x.astype(np.float32)
    out = np.zeros_like(x)
    t = compiled._table(s, 256, np.dtype(np.float32))
    K.power_rows(x, out, len(x), np.float32(s), K.POW_MODES[power], *t)
    truth = x.astype(np.float64) ** s
    err = np.abs(out - truth)
    if power == "table" and s < 0.5:
        tol = 0.75              # Mesa's trade: linear steps cannot follow x^0.03 near 0
    assert err.max() <= tol, err.max()
    assert out[x == 0].max() == 0                  # 0^s = 0 for every s > 0
    assert not np.any((out > 0) & (out < 2.0 ** -100))
    assert np.all(np.isfinite(out))


@needs_numba
@pytest.mark.parametrize("scene", ["S1", "S2", "S3", "S4"])
def test_frontier_is_ordered_by_error(scene):
    """exact <= poly < poly-low on the bench scenes (float32 against the reference)."""
    st = scenes.scene(scene)
    V, N = scenes.vertices(3000, seed=3)
    ref = reference_shade(st, V, N)
    err = {}
    for p in ("exact", "poly", "poly-low"):
        r = shade(st, V, N, kernel="compiled", power=p)
        err[p] = max(np.abs(r.front - ref.front).max(), np.abs(r.back - ref.back).max())
    scale = 255.0 if st.index_mode else 1.0
    assert err["exact"] <= 3e-5 * scale and err["poly"] <= 3e-5 * scale
    assert err["poly-low"] > err["poly"]


@needs_numba
def test_describe_names_the_power():
    st = scenes.scene("S3")
    V, N = scenes.vertices(10)
    words = {p: " ".join(shade(st, V, N, kernel="compiled", power=p).plan.describe())
             for p in ("exact", "poly", "poly-low")}
    assert "exact pow" in words["exact"]
    assert "high degree" in words["poly"]
    assert "low-degree" in words["poly-low"]
    table = " ".join(shade(st, V, N, kernel="compiled", specular_table=256).plan.describe())
    assert "256-entry table" in table


@needs_numba
def test_compiled_float32_inputs_and_homogeneous_positions():
    st = scenes.scene("S3")
    V, N = scenes.vertices(5000, seed=4)
    V4 = np.concatenate([V * 2.0, np.full((len(V), 1), 2.0)], axis=1)
    ref = reference_shade(st, V, N)
    for a, b in ((V.astype(np.float32), N.astype(np.float32)), (V4, N)):
        r = shade(st, a, b, kernel="compiled")
        assert np.abs(r.front - ref.front).max() <= 3e-5
        assert np.abs(r.back - ref.back).max() <= 3e-5


def test_plan_for_defaults_are_what_shade_runs(kernel):
    """The app shows plan_for(state, float32).describe(): the plan lightlab.shade runs."""
    from lightlab.shading import plan_for
    for name in ("S1", "S3"):
        st = scenes.scene(name)
        assert plan_for(st, np.float32) is shade(st, *scenes.vertices(8)).plan


def test_the_compiled_uint8_colours_are_numpys_round_half_up():
    """kernels.rgb8 (the app's colour bytes) against numpy's c * 255 + 0.5 truncated, in
    float32, at every level's centre and just either side of every rounding boundary."""
    from lightlab.shading import compiled
    if not compiled.available():
        pytest.skip("numba not installed")
    k = np.arange(256, dtype=np.float32) / np.float32(255)
    edge = k + np.float32(0.5 / 255)
    vals = np.concatenate([k, np.nextafter(edge, np.float32(0)), np.nextafter(edge, np.float32(2)),
                           np.random.default_rng(3).random(5000, dtype=np.float32)])
    C = np.clip(np.stack([vals, vals[::-1], np.roll(vals, 7), np.ones_like(vals)], 1), 0, 1)
    want = np.empty((len(C), 3), np.float32)
    np.multiply(C[:, :3], 255.0, out=want)
    want += 0.5
    got = np.zeros((len(C), 3), np.uint8)
    assert compiled.rgb8(C, got)
    assert np.array_equal(got, want.astype(np.uint8))
    assert not compiled.rgb8(C.astype(np.float64), got)         # not its kind: numpy's path
