"""The float64 reference: OpenGL 2.1 section 2.14.1 and 2.14.5 written out plainly.

One light at a time over (N,3) arrays, no plan, no shortcuts: the truth the fast
evaluator and the bench are measured against. Hard-case decisions follow
lighting-notes.md and are marked "Decision:" where applied.

Decision "Extreme values" (issue 19; lighting-notes: no finite input yields NaN or inf).
Every finite number a state validates with, and any finite vertex, w, normal or colour,
means what it says, in both dtypes; nothing is refused for being large or tiny:
- A positional light or a vertex whose x/w leaves float64 (a tiny w, a coordinate near
  1.8e308): VP^_pli and d come from the homogeneous points normalised by their largest
  component (exact.light_vector), so VP^ keeps its direction and d saturates at the
  float64 maximum (att -> 0 for k1 or k2 > 0, 1/k0 otherwise). VP^_e likewise from
  -v_xyz sign(w). A w that underflows in that normalisation is a point at infinity in
  that direction, which is what such a light is to every finite vertex.
- Colour products, att_i, the diffuse and specular factors saturate at +-FACTOR_MAX
  (result.py), so sums of huge terms stay finite and are then clamped to [0, 1].
- Colour index: c saturates at the float64 maximum (index_formula), never inf - inf.
- float32 (the fast evaluator): a state holding a number float32 cannot (an attenuation
  factor, a colour index or a light's P/w past 3.4e38) is evaluated in float64 and
  rounded at the end; a block whose vertices or normals overflow float32 after the cast
  or the w division is redone in float64, and a float64 block past float64's range by
  this reference. Results are rounded to float32 saturating (an index 1e300 -> 3.4e38).
- The GL API stores what the call passed (1e300 stays 1e300); a float get saturates
  to +-FLT_MAX (gl.convert.to_glfloat); GL_POSITION / GL_SPOT_DIRECTION whose modelview
  product overflows are stored scaled, the same point or direction (gl.context).
Where a result is ill-conditioned (|h_i| far below the rounding of VP^, normals near
1e38 cancelling), evaluators agree on finiteness and range, not on every digit.
"""
from __future__ import annotations

import math

import numpy as np

from lightlab.shading.exact import dot, eye_vector, homogeneous64, light_vector, nonzero, unit
from lightlab.shading.result import FACTOR_MAX, ShadeResult
from lightlab.shading.inputs import check_inputs, material_arrays


_F64_MAX = np.finfo(np.float64).max


def _sat(x):
    return np.minimum(x, FACTOR_MAX)


def _factor(scale, x):
    """att_i * spot_i * x (x = n.VP^ or f_i (n.h^)^s), saturated at FACTOR_MAX only
    after the product, so a huge power times a tiny spot stays exact."""
    return _sat(scale * x)


def _light_factors(L, Vh, n, state):
    """Per-vertex VP^_pli, att_i, spot_i for one light (eye space; Vh homogeneous)."""
    N = len(Vh)
    P = np.asarray(L.position, dtype=np.float64)
    if P[3] != 0:
        VP_hat, d = light_vector(P, Vh)             # VP_pli = P_pli - V, |VP_pli|
        k0, k1, k2 = L.attenuation
        denom = k0 + d * (k1 + k2 * d)              # k0 + k1 d + k2 d^2
        # Decision: d = 0 with k0 = 0 -> att = +inf, saturated (never 0 * inf).
        att = np.where(denom > 0, 1.0 / np.where(denom > 0, denom, 1.0), FACTOR_MAX)
        att = _sat(att)
    else:
        VP_hat = np.broadcast_to(unit(P[None, :3]), (N, 3))   # direction of the light
        att = np.ones(N)
    if L.spot_cutoff == 180.0:
        spot = np.ones(N)
    else:
        s_dl = unit(np.asarray(L.spot_direction, dtype=np.float64)[None, :])[0]
        x = dot(-VP_hat, s_dl[None, :])            # (-VP^_pli) . s^_dli
        if L.spot_cutoff == 90.0:
            inside = x > 0                          # Decision: open half-space at 90
        else:
            inside = x >= math.cos(math.radians(L.spot_cutoff))
        spot = np.where(inside, np.power(np.maximum(x, 0.0), L.spot_exponent), 0.0)
    return VP_hat, att, spot


def _eye_dir(Vh, state):
    """VP^_e: the unit vertex-to-eye vector (local viewer) or (0, 0, 1)."""
    if state.model.local_viewer:
        return eye_vector(Vh)
    return np.broadcast_to(np.array([0.0, 0.0, 1.0]), (len(Vh), 3))


def _specular_factor(n, VP_hat, e, shininess, state):
    """f_i (n (.) h^_i)^s_rm, or the man page's literal (e (.) VP^)^s_rm."""
    if state.specular_formula == "manpage":
        # The man page: "the dot product of the normalized vertex-to-eye and
        # vertex-to-light vectors, raised to the power of the shininess".
        c = np.maximum(dot(e, VP_hat), 0.0)
        has_eye = nonzero(e)            # Decision: V = 0 -> no eye vector
        return np.where(has_eye, np.minimum(np.power(c, shininess), _F64_MAX), 0.0)
    h = VP_hat + e
    if state.model.local_viewer:
        # Decision: vertex at the eye (e = 0) -> h = VP^_pli.
        at_eye = ~nonzero(e)
        h = np.where(at_eye[:, None], VP_hat, h)
    h_hat = unit(h)
    nh = np.maximum(dot(n, h_hat), 0.0)
    f = dot(n, VP_hat) > 0                         # f_i
    has_h = nonzero(h_hat)              # Decision: |h| = 0 -> no specular
    return np.where(f & has_h, np.minimum(np.power(nh, shininess), _F64_MAX), 0.0)


def _side_rgba(state, V, n, mat, factors, e):
    """Unclamped RGBA and terms for one side, material arrays `mat`."""
    a_cs = np.asarray(state.model.ambient[:3])
    terms = {"emission": _clip(mat["emission"][:, :3]),
             "scene_ambient": _clip(mat["ambient"][:, :3] * a_cs)}
    primary = terms["emission"] + terms["scene_ambient"]
    if "emission" not in mat["per_vertex"]:         # (3,) when not per vertex
        terms["emission"] = _clip(mat["constant"]["emission"][:3])
    if "ambient" not in mat["per_vertex"]:
        terms["scene_ambient"] = _clip(mat["constant"]["ambient"][:3] * a_cs)
    secondary = np.zeros_like(primary)
    for i, L in state.enabled_lights():
        VP_hat, att, spot = factors[i]
        scale = att * spot
        a_cli, d_cli, s_cli = (np.asarray(c[:3]) for c in (L.ambient, L.diffuse, L.specular))
        amb = scale[:, None] * _clip(mat["ambient"][:, :3] * a_cli)
        nL = np.maximum(dot(n, VP_hat), 0.0)               # n (.) VP^_pli
        dif = _factor(scale, nL)[:, None] * _clip(mat["diffuse"][:, :3] * d_cli)
        sf = _specular_factor(n, VP_hat, e, mat["shininess"], state)
        spe = _factor(scale, sf)[:, None] * _clip(mat["specular"][:, :3] * s_cli)
        terms.update({f"light{i}.ambient": amb, f"light{i}.diffuse": dif,
                      f"light{i}.specular": spe, f"light{i}.attenuation": att,
                      f"light{i}.spot": spot})
        primary = primary + amb + dif
        secondary = secondary + spe
    rgb = primary + secondary
    alpha = mat["diffuse"][:, 3]
    if state.model.color_control == "separate":
        shown = np.clip(np.clip(primary, 0, 1) + np.clip(secondary, 0, 1), 0, 1)
    else:
        shown = np.clip(rgb, 0, 1)
    unclamped = np.concatenate([rgb, alpha[:, None]], axis=1)
    final = np.concatenate([shown, np.clip(alpha, 0, 1)[:, None]], axis=1)
    return final, unclamped, terms


def _clip(x):
    return np.clip(x, -FACTOR_MAX, FACTOR_MAX)


def _side_index(state, V, n, mat, factors, e):
    """Colour-index lighting, section 2.14.5, for one side."""
    a_m, d_m, s_m = mat["color_indexes"]
    w = np.array([0.30, 0.59, 0.11])
    d = np.zeros(len(V))
    s = np.zeros(len(V))
    terms = {}
    for i, L in state.enabled_lights():
        VP_hat, att, spot = factors[i]
        d_li = float(_clip(np.dot(w, L.diffuse[:3])))     # saturated like colour products
        s_li = float(_clip(np.dot(w, L.specular[:3])))
        nL = np.maximum(dot(n, VP_hat), 0.0)
        sf = _specular_factor(n, VP_hat, e, mat["shininess"], state)
        dl = _factor(att * spot, nL) * d_li
        sl = _factor(att * spot, sf) * s_li
        terms.update({f"light{i}.diffuse": dl, f"light{i}.specular": sl,
                      f"light{i}.attenuation": att, f"light{i}.spot": spot})
        d, s = d + dl, s + sl
    c = index_formula(d, s, a_m, d_m, s_m)
    terms.update({"d": d, "s": s})
    return np.minimum(c, s_m), c, terms                       # c' = min(c, s_m)


def index_formula(d, s, a_m, d_m, s_m):
    """c = a_m + d (1 - s') (d_m - a_m) + s' (s_m - a_m), s' = min(s, 1).

    Decision "Extreme values": where that overflows, c is computed with the indexes
    divided by M = max(|a_m|, |d_m|, |s_m|, 1) and multiplied back, saturated at the
    float64 maximum (an index beyond it is +-max, never inf or inf - inf = NaN)."""
    s1 = np.minimum(s, 1.0)                                   # s' = min(s, 1)
    with np.errstate(over="ignore", invalid="ignore"):
        c = a_m + d * (1.0 - s1) * (d_m - a_m) + s1 * (s_m - a_m)
        bad = ~np.isfinite(c)
        if bad.any():
            M = max(abs(a_m), abs(d_m), abs(s_m), 1.0)
            a, dm, sm = a_m / M, d_m / M, s_m / M
            db, sb = d[bad], s1[bad]
            scaled = a + db * (1.0 - sb) * (dm - a) + sb * (sm - a)
            c[bad] = np.clip(scaled * M, -_F64_MAX, _F64_MAX)
    return c


def reference_shade(state, eye_positions, eye_normals, *, colors=None):
    """Float64 lit colours, unclamped sums and every term, front and back."""
    with np.errstate(over="ignore", under="ignore", divide="ignore", invalid="ignore"):
        return _reference(state, eye_positions, eye_normals, colors)


def _reference(state, eye_positions, eye_normals, colors):
    V, n, colors = check_inputs(eye_positions, eye_normals, colors)
    V = homogeneous64(V)
    n = np.asarray(n, dtype=np.float64)
    colors = None if colors is None else np.asarray(colors, dtype=np.float64)
    N = len(V)
    if not state.lighting:
        return _unlit(state, N, colors)
    if state.normalize:
        n = unit(n)
    e = _eye_dir(V, state)
    factors = {i: _light_factors(L, V, n, state) for i, L in state.enabled_lights()}
    side_fn = _side_index if state.index_mode else _side_rgba
    out = {}
    sides = ("front", "back") if state.model.two_side else ("front",)
    for side in sides:
        mat = material_arrays(state, side, N, colors)
        nn = n if side == "front" else -n                     # back faces: -n
        out[side] = side_fn(state, V, nn, mat, factors, e)
    if "back" not in out:
        out["back"] = out["front"]
    return ShadeResult(out["front"][0], out["back"][0],
                       {k: v[1] for k, v in out.items()}, {k: v[2] for k, v in out.items()})


def _unlit(state, N, colors):
    """GL_LIGHTING off: the current colour (or index) passes through."""
    if state.index_mode:
        c = np.full(N, float(state.current_index))
    elif colors is not None:
        c = np.clip(colors, 0, 1)
    else:
        c = np.tile(np.clip(np.asarray(state.current_color, float), 0, 1), (N, 1))
    return ShadeResult(c, c, {"front": c, "back": c}, {"front": {}, "back": {}})
