"""Compile (or load from numba's on-disk cache) the shading kernels before the first real call.

Apart from lightlab.shading.compiled so that the kernels' module never imports the
evaluator that calls it (warming up goes through `lightlab.shading.shade`, as a user does).
"""
from __future__ import annotations

import threading

import numpy as np

from lightlab.shading import shade
from lightlab.shading.compiled import available, rgb8
from lightlab.state import LightingState


def warm_up(dtypes=(np.float32,), inputs=(np.float32, np.float64), background=False):
    """Compile (or load from the on-disk cache) the kernels for these compute and input
    dtypes, so the first real call does not pay it. background=True: in a daemon thread."""
    if not available():
        return None

    def work():
        s = LightingState()
        s.lighting = True
        s.lights[0].enabled = True
        for it in inputs:
            V = np.zeros((4, 3), it)
            V[:, 2] = -1
            N = np.tile(np.array([0, 0, 1], it), (4, 1))
            for d in dtypes:
                shade(s, V, N, dtype=d, kernel="compiled")
        rgb8(np.zeros((4, 4), np.float32), np.zeros((4, 3), np.uint8))   # the app's colours
    if background:
        t = threading.Thread(target=work, name="lightlab-kernel-warm-up", daemon=True)
        t.start()
        return t
    work()
    return None
