"""The peer a user would write: the equation transcribed straight onto (N,3) arrays in
numpy's default float64 — no plan, no blocking, no hard cases. Bench only, not API.

Written the way a numpy user writes it: `@` for a dot with a fixed vector, einsum for
row-wise dots, whole-array expressions per light. (An earlier version used
`(a * b).sum(axis=1)` and np.linalg.norm, ~3x slower per call here, which made the
peer 2-3x slower and the ratios against it look better than a fair peer allows.)
"""
from __future__ import annotations

import math

import numpy as np

W_INDEX = np.array([0.30, 0.59, 0.11])


def _rows_dot(a, b):
    return np.einsum("ij,ij->i", a, b)


def _unit(v):
    return v / np.sqrt(_rows_dot(v, v))[:, None]


def _rgb(c):
    return np.asarray(c[:3], dtype=float)


def naive_shade(state, V, n):
    """(front, back) lit colours (RGBA (N,4), or indexes (N,) in colour-index mode)."""
    V = np.asarray(V, float)
    n = np.asarray(n, float)
    if state.normalize:
        n = _unit(n)
    local = state.model.local_viewer
    e = _unit(-V) if local else np.array([0.0, 0.0, 1.0])
    sides = [(1.0, state.front)] + ([(-1.0, state.back)] if state.model.two_side else [])
    N = len(V)
    acc = [(np.zeros((N, 3)) + _rgb(m.emission) + _rgb(m.ambient) * _rgb(state.model.ambient),
            np.zeros(N), np.zeros(N)) for _, m in sides]
    for L in state.lights:
        if not L.enabled:
            continue
        P = np.asarray(L.position, float)
        if P[3] != 0:
            VP = P[:3] / P[3] - V
            dist = np.sqrt(_rows_dot(VP, VP))
            l = VP / dist[:, None]
            k0, k1, k2 = L.attenuation
            att = 1.0 / (k0 + k1 * dist + k2 * dist ** 2)
            nl = _rows_dot(n, l)
            h = l + e
            nh = _rows_dot(n, h) / np.sqrt(_rows_dot(h, h))
        else:
            l = P[:3] / np.linalg.norm(P[:3])
            att = 1.0
            nl = n @ l
            if local:
                h = l + e
                nh = _rows_dot(n, h) / np.sqrt(_rows_dot(h, h))
            else:
                h = (l + e) / np.linalg.norm(l + e)
                nh = n @ h
        if L.spot_cutoff != 180:
            x = -((l @ _unit(np.asarray(L.spot_direction, float)[None])[0]))
            att = att * np.where(x >= math.cos(math.radians(L.spot_cutoff)),
                                 np.maximum(x, 0) ** L.spot_exponent, 0)
        for (sign, m), (c, d, s) in zip(sides, acc):
            diff = np.maximum(sign * nl, 0)
            spec = np.where(sign * nl > 0, np.maximum(sign * nh, 0) ** m.shininess, 0)
            if state.index_mode:
                d += att * diff * (W_INDEX @ _rgb(L.diffuse))
                s += att * spec * (W_INDEX @ _rgb(L.specular))
                continue
            term = (diff[:, None] * (_rgb(m.diffuse) * _rgb(L.diffuse))
                    + spec[:, None] * (_rgb(m.specular) * _rgb(L.specular))
                    + _rgb(m.ambient) * _rgb(L.ambient))
            c += term * np.reshape(att, (-1, 1)) if np.ndim(att) else term * att
    out = []
    for (sign, m), (c, d, s) in zip(sides, acc):
        if state.index_mode:
            a_m, d_m, s_m = m.color_indexes
            s1 = np.minimum(s, 1)
            out.append(np.minimum(a_m + d * (1 - s1) * (d_m - a_m) + s1 * (s_m - a_m), s_m))
        else:
            alpha = np.full((N, 1), min(max(m.diffuse[3], 0.0), 1.0))
            out.append(np.hstack([np.clip(c, 0, 1), alpha]))
    return out[0], out[-1]
