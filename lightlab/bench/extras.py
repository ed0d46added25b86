"""Bench figures beside the rows: the compiled kernels' compile and cache-load time, and
shading the 101k-vertex S3 sphere of `bench --ui` (the app's per-change shading step)."""
from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile

import numpy as np

_PROBE = r"""
import json, time
import numpy as np
t0 = time.perf_counter()
from lightlab.bench import scenes
from lightlab.shading import compiled, shade
st = scenes.scene("S3")
V, N = (a.astype(np.float32) for a in scenes.vertices(1000))
t1 = time.perf_counter()
shade(st, V, N, kernel="compiled")
t2 = time.perf_counter()
shade(st, V, N, kernel="compiled")
t3 = time.perf_counter()
print(json.dumps({"import_s": t1 - t0, "first_call_s": t2 - t1, "next_call_s": t3 - t2,
                  "log": compiled.COMPILE_LOG}))
"""


def compile_times(timeout=600):
    """First call of the compiled evaluator in a fresh process: with an empty numba cache
    (a compile), then again with the cache it left (a load). float32 inputs and compute,
    the app's signature. None without numba."""
    from lightlab.shading import compiled
    if not compiled.available():
        return None
    out = {}
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        for label in ("empty cache", "disk cache"):
            p = subprocess.run([sys.executable, "-c", _PROBE], env=env, capture_output=True,
                               text=True, timeout=timeout)
            if p.returncode != 0:
                return {"error": p.stderr.strip().splitlines()[-1:]}
            out[label] = json.loads(p.stdout.strip().splitlines()[-1])
    return out


def ui_sphere_inputs():
    """Eye-space float32 points and normals and the eye-space state of `bench --ui`'s scene:
    the 101k-vertex sphere lit by S3's eight spot lights (lightlab.bench.ui._scene_file)."""
    from lightlab.app.scene.model import AppScene
    from lightlab.bench import ui
    from lightlab.geometry.shapes import sphere
    with tempfile.TemporaryDirectory() as tmp, open(ui._scene_file(tmp)) as f:
        scene = AppScene.from_dict(json.load(f))
    mesh = sphere(ui.SPHERE_RESOLUTION)
    p, n = scene.eye_geometry(mesh.points, mesh.normals, dtype=np.float32)
    return scene.eye_state(), p, n


def ui_sphere_ms(runs=7):
    """Median ms of lightlab.shade on the --ui sphere per evaluator (float32, as the app).
    Compiled first: the app never runs the numpy evaluator, whose large temporaries and
    threads would still be settling when the compiled calls are timed."""
    from lightlab.bench.timing import median_seconds
    from lightlab.shading import compiled, shade
    state, p, n = ui_sphere_inputs()
    out = {"vertices": int(len(p))}
    for kernel in ("compiled", "numpy"):
        if kernel == "compiled" and not compiled.available():
            continue
        out[kernel] = 1e3 * median_seconds(lambda: shade(state, p, n, kernel=kernel), runs)
    return out


def measure(scene_names, compile_time=False):
    """The --ui sphere's shading when S3 is benched; compile times when asked."""
    from lightlab.shading import compiled
    extra = {"ui_sphere_shade_ms": None, "compile": None,
             "compile_log_this_process": list(compiled.COMPILE_LOG)}
    if "S3" in scene_names:
        try:
            extra["ui_sphere_shade_ms"] = ui_sphere_ms()
        except ImportError as e:                    # the app's extra is not installed
            extra["ui_sphere_shade_ms"] = {"error": str(e)}
    if compile_time:
        import time
        t0 = time.perf_counter()
        extra["compile"] = compile_times()
        extra["compile_probe_seconds"] = time.perf_counter() - t0
    return extra
