"""Float64 row-vector helpers with over/underflow-safe scaling.

Shared by the reference and by the fast evaluator's float64 fix-ups at
discontinuities (the f_i gate, the spot cone edge), so both decide a boundary
vertex with the same arithmetic.
"""
from __future__ import annotations

import numpy as np


def _absmax(v):
    a = np.abs(v)
    return np.maximum(np.maximum(a[:, 0], a[:, 1]), a[:, 2])


def length(v):
    """|v| per row, scaled by the largest component so v.v never over/underflows."""
    m = _absmax(v)
    s = v / np.where(m > 0, m, 1.0)[:, None]
    return m * np.sqrt(dot(s, s))


def unit(v):
    """v / |v| per row; the zero vector stays zero (Decision: undefined direction = 0)."""
    m = _absmax(v)
    s = v / np.where(m > 0, m, 1.0)[:, None]
    n = np.sqrt(dot(s, s))
    return s / np.where(n > 0, n, np.inf)[:, None]          # zero rows: 0 / inf = 0


def dot(a, b):
    """Row-wise a . b, summed x + y + z in that order."""
    a = np.broadcast_to(a, np.broadcast_shapes(np.shape(a), np.shape(b)))
    b = np.broadcast_to(b, a.shape)
    return a[:, 0] * b[:, 0] + a[:, 1] * b[:, 1] + a[:, 2] * b[:, 2]


def nonzero(v):
    """Rows of v that are not the zero vector."""
    return (v[:, 0] != 0) | (v[:, 1] != 0) | (v[:, 2] != 0)


def homogeneous64(V):
    """(N,3|4) rows -> (N,4) float64 homogeneous points (w = 1 appended to (N,3))."""
    V = np.asarray(V, dtype=np.float64)
    if V.shape[1] == 4:
        return V
    return np.concatenate([V, np.ones((len(V), 1))], axis=1)


def _by_largest(h):
    """Homogeneous rows divided by their largest |component|: the same point, and every
    component in [-1, 1] (a w far below x, y, z may underflow to a signed zero)."""
    a = np.abs(h)
    m = np.maximum(np.maximum(a[:, 0], a[:, 1]), np.maximum(a[:, 2], a[:, 3]))
    return h / np.where(m > 0, m, 1.0)[:, None]


def light_vector(P, Vh):
    """(VP^_pli, d = |VP_pli|) from a positional light P (4,) to vertices Vh (N,4).

    Decision "Extreme values" (see lightlab.shading.reference): VP_pli = P/w_P - V/w_V
    as written wherever that and its length are finite; elsewhere from the homogeneous
    points normalised by their largest component, VP ~ (p_xyz w_v - v_xyz w_p) /
    (w_p w_v), so VP^ is exact and d only saturates (at the float64 maximum)."""
    P = np.asarray(P, dtype=np.float64)
    with np.errstate(over="ignore", invalid="ignore", divide="ignore", under="ignore"):
        VP = P[None, :3] / P[3] - Vh[:, :3] / Vh[:, 3:4]
        d = length(VP)
        bad = ~np.isfinite(d)
        VP_hat = unit(np.where(bad[:, None], 0.0, VP))
        if bad.any():
            p = _by_largest(P[None, :])
            v = _by_largest(Vh[bad])
            num = p[:, :3] * v[:, 3:4] - v[:, :3] * p[:, 3:4]
            flip = np.signbit(p[:, 3]) != np.signbit(v[:, 3])     # sign of w_p w_v
            VP_hat[bad] = unit(num) * np.where(flip, -1.0, 1.0)[:, None]
            r = length(num)
            dd = r / np.abs(p[:, 3]) / np.abs(v[:, 3])
            d[bad] = np.where(r == 0, 0.0, np.minimum(dd, _F64_MAX))
    return VP_hat, d


def eye_vector(Vh):
    """VP^_e = (-V)^ from homogeneous vertices: -v_xyz sign(w), normalised (any finite
    x, y, z, w; never the overflowing x/w)."""
    s = np.where(np.signbit(Vh[:, 3]), 1.0, -1.0)
    return unit(Vh[:, :3] * s[:, None])


_F64_MAX = np.finfo(np.float64).max
