"""The numpy lighting core: a float64 reference and the plan-compiled fast evaluator.

Imports nothing of VTK, pyvista or trame.
"""
from __future__ import annotations

import numpy as np

from lightlab.shading.fast import shade_fast
from lightlab.shading.plan import Plan, plan_for
from lightlab.shading.reference import reference_shade
from lightlab.shading.result import ShadeResult

__all__ = ["shade", "reference_shade", "plan_for", "Plan", "ShadeResult"]


def shade(state, eye_positions, eye_normals, *, dtype=np.float32, terms=False, colors=None,
          block=None, specular_table=0, kernel=None, power=None) -> ShadeResult:
    """Lit colours of vertices in eye space by the fast evaluator.

    eye_positions (N,3) or (N,4), eye_normals (N,3): eye coordinates (normals already
    transformed; GL_NORMALIZE from `state.normalize` is applied here). `colors` (N,4):
    per-vertex glColor for GL_COLOR_MATERIAL. With terms=True the result also keeps
    `unclamped(side)` and `terms(side)`: "emission", "scene_ambient" (3,) and per
    enabled light i "light{i}.ambient|diffuse|specular" (N,3) (already x att x spot),
    "light{i}.attenuation|spot" (N,). Colour-index mode: (N,) indexes, terms
    "light{i}.diffuse|specular" (N,), "d", "s".
    specular_table=K (a speed-for-error knob for the bench): (n.h)^s from a K-entry
    table with linear interpolation, as Mesa does, instead of exact pow.
    kernel: "numpy" or "compiled" (numba); default $LIGHTLAB_KERNEL, else compiled when
    numba is installed. `result.plan.describe()` says which ran.
    power: the powers' accuracy, "exact" | "poly" (compiled float32 default: from the
    float's bits, ~1e-7) | "poly-low" (~1e-3 relative, faster) | "table" (specular_table).
    Any finite input gives finite colours in [0, 1] (finite indexes): see "Extreme
    values" in lightlab.shading.reference for what huge and tiny values mean.
    """
    kw = {} if block is None else {"block": int(block)}
    return shade_fast(state, eye_positions, eye_normals, dtype=dtype, terms=terms,
                      colors=colors, specular_table=specular_table, kernel=kernel,
                      power=power, **kw)
