"""The fast evaluator: runs a Plan over cache-sized blocks of contiguous components.

Per block: load V and n into per-component buffers, (normalise n), (the eye
vector for a local viewer), then for each planned light only the kernels its plan
names, accumulating straight into per-channel sums. Memory: inputs + outputs +
O(block) temporaries (+ the term arrays only when asked for).
"""
from __future__ import annotations


import numpy as np

from lightlab.shading import exact
from lightlab.shading.bind import bind
from lightlab.shading.inputs import check_inputs
from lightlab.shading.plan import plan_for
from lightlab.shading.result import FACTOR_MAX, ShadeResult
from lightlab.shading.reference import reference_shade
from lightlab.shading.vectors import Beyond, dot3, power, unit3

DEFAULT_BLOCK = None        # chosen per plan: see _block_size
_SCRATCH = ("x", "y", "z", "nx", "ny", "nz", "ex", "ey", "ez", "ne", "lx", "ly", "lz",
            "d", "d2", "nL", "nh", "scale", "f", "t", "t2", "t3", "p", "p2")


class _Work:
    """Preallocated per-block buffers, reused for every block (contiguous views)."""

    def __init__(self, size, dtype, n_acc, n_factors):
        self.size = size
        self.buf = {k: np.empty(size, dtype) for k in _SCRATCH}
        self.acc = np.empty(n_acc * size, dtype)
        self.F = np.empty(max(n_factors, 1) * size, dtype)
        self.n_acc, self.K = n_acc, n_factors
        self._full = None

    def view(self, b):
        if b == self.size and self._full is not None:
            return dict(self._full[0]), self._full[1], self._full[2]
        v = ({k: x[:b] for k, x in self.buf.items()}, self.acc[:self.n_acc * b].reshape(self.n_acc, b),
             self.F[:self.K * b].reshape(self.K, b))
        if b == self.size:
            self._full = v
        return dict(v[0]), v[1], v[2]


POWERS = ("exact", "poly", "poly-low", "table")


def shade_fast(state, eye_positions, eye_normals, *, dtype=np.float32, terms=False,
               colors=None, block=DEFAULT_BLOCK, specular_table=0, kernel=None, power=None):
    """See lightlab.shade."""
    from lightlab.shading import compiled
    dt = np.dtype(dtype)
    if dt not in (np.dtype(np.float32), np.dtype(np.float64)):
        raise ValueError(f"dtype must be float32 or float64, got {dt}")
    V, n, colors = check_inputs(eye_positions, eye_normals, colors)
    N = V.shape[0]
    if not state.lighting:
        return _unlit(state, N, colors, dt)
    if specular_table and not (isinstance(specular_table, int) and 2 <= specular_table <= 65536):
        raise ValueError(f"specular_table must be an int in [2, 65536], got {specular_table!r}")
    kernel = compiled.choose(kernel)
    power = _power_mode(power, specular_table, kernel, dt)
    if power == "table" and not specular_table:
        specular_table = 256
    wide = dict(terms=terms, colors=colors, specular_table=specular_table)
    if dt == np.float32 and beyond_float32(state):
        return _narrowed(shade_fast(state, V, n, dtype=np.float64, block=block, kernel=kernel,
                                    **wide), dt)
    plan = plan_for(state, dt, terms, colors is not None, specular_table, kernel, power)
    if kernel == "compiled":
        with np.errstate(over="ignore", under="ignore", divide="ignore", invalid="ignore"):
            k = bind(plan, state, dt)
            out = _Outputs(plan, N, dt, k)
            extreme = compiled.shade_compiled(
                plan, k, V, n, colors, out, dt,
                lambda Fout: _finish_from_factors(plan, k, Fout, colors, out, N, dt,
                                                  lambda a, b: _wider(state, V[a:b], n[a:b], dt, **wide)))
            if extreme.size:                 # Decision "Extreme values": those rows by the reference
                out.fill_rows(extreme, reference_shade(state, V[extreme], n[extreme],
                                                       colors=None if colors is None
                                                       else colors[extreme]))
        return out.result(plan)
    # invalid: an inf/inf or inf - inf of a block past the dtype's range, which raises
    # Beyond and is redone wider (every such block; the tests check every output).
    with np.errstate(over="ignore", under="ignore", divide="ignore", invalid="ignore"):
        k = bind(plan, state, dt)
        out = _Outputs(plan, N, dt, k)
        work = _Work(min(block or _block_size(plan), max(N, 1)), dt, k.n_acc, k.factors.K)
        for s in range(0, N, work.size):
            e = min(s + work.size, N)
            try:
                _run_block(plan, k, work, V, n, colors, s, e, out)
            except Beyond:                  # Decision "Extreme values": redo it wider
                out.fill(s, e, _wider(state, V[s:e], n[s:e], dt, **wide))
    return out.result(plan)


def _power_mode(power, specular_table, kernel, dt):
    """The power's accuracy: "exact", "poly", "poly-low" (compiled only) or "table"."""
    if specular_table:
        if power not in (None, "table"):
            raise ValueError(f"power={power!r} contradicts specular_table={specular_table}")
        return "table"
    if power is None:                         # the default: exact where it is cheap
        return "poly" if kernel == "compiled" and dt == np.float32 else "exact"
    if power not in POWERS:
        raise ValueError(f"power must be one of {', '.join(POWERS)}, got {power!r}")
    if power.startswith("poly") and (kernel != "compiled" or dt != np.float32):
        raise ValueError(f"power={power!r} needs kernel='compiled' and dtype float32")
    return power


def _finish_from_factors(plan, k, Fout, colors, out, N, dt, wider):
    """Colours (and terms) from the compiled kernel's factor rows, block by block, with
    the numpy evaluator's accumulate, store_terms and finish."""
    size = min(_block_size(plan), max(N, 1))
    w = {"t": np.empty(size, dt), "t2": np.empty(size, dt)}
    acc_buf = np.empty((k.n_acc, size), dt)
    Kf = k.factors.K
    for s in range(0, N, size):
        e = min(s + size, N)
        b = e - s
        ww = {key: v[:b] for key, v in w.items()}
        acc = acc_buf[:, :b]
        F = Fout[:Kf, s:e]
        cm = None if colors is None else _saturate(colors[s:e], dt)   # 1e300 -> max, not inf
        k.factors.accumulate(F, acc, cm, ww["t"])
        if not (np.isfinite(F).all() and np.isfinite(acc).all()):
            # a factor past float32 (the kernel took a flagged vertex's from float64) or a
            # 0 * inf of it with a colour-material product: Decision "Extreme values"
            out.fill(s, e, wider(s, e))
            continue
        if out.terms is not None:
            tv = {side: {name: arr[s:e] for name, arr in d.items()}
                  for side, d in out.terms.items()}
            k.factors.store_terms(F, tv, cm, ww["t"])
            for j, lp in enumerate(plan.lights):
                k.store_factor(tv, lp.index, "attenuation", Fout[Kf + 2 * j, s:e], None)
                k.store_factor(tv, lp.index, "spot", Fout[Kf + 2 * j + 1, s:e], None)
        try:
            k.finish(acc, cm, out, s, e, ww)
        except Beyond:                      # Decision "Extreme values": redo it wider
            out.fill(s, e, wider(s, e))


_F32_MAX = float(np.finfo(np.float32).max)


def beyond_float32(state):
    """Does the state hold a number the float32 kernels cannot (an attenuation factor
    or colour index past the float32 range, or a light whose P/w is)? Then the whole
    call runs in float64 and is rounded to float32 at the end."""
    for _, L in state.enabled_lights():
        x, y, z, w = L.position
        if max(L.attenuation) > _F32_MAX or (w != 0 and max(abs(x), abs(y), abs(z)) > _F32_MAX * abs(w)):
            return True
    return state.index_mode and any(abs(c) > _F32_MAX for m in (state.front, state.back)
                                    for c in m.color_indexes)


def _wider(state, V, n, dt, *, terms, colors, specular_table):
    """A block past dt's range: float32 -> the fast float64 path, float64 -> the reference."""
    c = None if colors is None else colors
    if dt == np.float32:
        return shade_fast(state, V, n, dtype=np.float64, terms=terms, colors=c,
                          specular_table=specular_table)
    return reference_shade(state, V, n, colors=c)


def _saturate(a, dt):
    """Float64 -> dt rounded, finite values past dt's range kept at +-max (never inf)."""
    m = np.finfo(dt).max
    return np.clip(np.asarray(a, dtype=np.float64), -m, m).astype(dt)


def _narrowed(r, dt):
    """A float64 ShadeResult as dt arrays (saturated)."""
    cast = {s: _saturate(getattr(r, s), dt) for s in ("front", "back")}
    unc = terms = None
    if r._unclamped is not None:
        unc = {s: _saturate(r.unclamped(s), dt) for s in ("front", "back")}
        terms = {s: {k: _saturate(v, dt) for k, v in r.terms(s).items()} for s in ("front", "back")}
    return ShadeResult(cast["front"], cast["back"], unc, terms, r.plan)


def _block_size(plan):
    """Vertices per block (measured best on the bench scenes here: 32768; larger
    blocks amortise numpy's per-call overhead, the temporaries stay O(block))."""
    return 32768


class _Outputs:
    def __init__(self, plan, N, dt, k):
        self.width = 1 if plan.index_mode else 4
        shape = (N,) if plan.index_mode else (N, 4)
        self.final = {s: np.empty(shape, dt) for s in plan.sides}
        self.unclamped = {s: np.empty(shape, dt) for s in plan.sides} if plan.keep_terms else None
        self.terms = k.allocate_terms(N) if plan.keep_terms else None

    def fill(self, s, e, r):
        """Rows s:e from a wider evaluation `r` (a ShadeResult), saturated to dt."""
        for side, final in self.final.items():
            dt = final.dtype
            final[s:e] = _saturate(getattr(r, side), dt)
            if self.unclamped is not None:
                self.unclamped[side][s:e] = _saturate(r.unclamped(side), dt)
                for key, arr in self.terms[side].items():
                    if key in ("emission", "scene_ambient") and arr.ndim == 1:
                        continue                     # a constant, the same for every block
                    arr[s:e] = _saturate(r.terms(side)[key], dt)

    def fill_rows(self, idx, r):
        """Rows idx (an index array) from a wider evaluation `r`, saturated to dt."""
        for side, final in self.final.items():
            dt = final.dtype
            final[idx] = _saturate(getattr(r, side), dt)
            if self.unclamped is not None:
                self.unclamped[side][idx] = _saturate(r.unclamped(side), dt)
                for key, arr in self.terms[side].items():
                    if key in ("emission", "scene_ambient") and arr.ndim == 1:
                        continue
                    arr[idx] = _saturate(r.terms(side)[key], dt)

    def result(self, plan):
        f = self.final
        back = f.get("back", f["front"])
        unc = terms = None
        if self.unclamped is not None:
            unc = dict(self.unclamped)
            unc.setdefault("back", unc["front"])
            terms = dict(self.terms)
            terms.setdefault("back", terms["front"])
        return ShadeResult(f["front"], back, unc, terms, plan)


def _load(w, V, n, s, e):
    x, y, z = w["x"], w["y"], w["z"]
    for c, buf in enumerate((x, y, z)):
        np.copyto(buf, V[s:e, c], casting="unsafe")
    if V.shape[1] == 4:
        np.copyto(w["t"], V[s:e, 3], casting="unsafe")
        for buf in (x, y, z):
            buf /= w["t"]
    for c, key in enumerate(("nx", "ny", "nz")):
        np.copyto(w[key], n[s:e, c], casting="unsafe")


def _run_block(plan, k, work, V, n, colors, s, e, out):
    b = e - s
    w, acc, F = work.view(b)
    w["_src"] = (V, n, s, e)
    _load(w, V, n, s, e)
    if plan.normalize:
        unit3(w["nx"], w["ny"], w["nz"], w["d2"], w["t"])
        w["n_bounded"] = True
    else:                    # |n| <= 1: n.VP <= 1 and (n.h)^s <= 1, nothing to saturate
        dot3(w["nx"], w["ny"], w["nz"], w["nx"], w["ny"], w["nz"], w["d2"], w["t"])
        w["n_bounded"] = bool(w["d2"].max(initial=0.0) <= 1.0 + 1e-6)
        if not w["n_bounded"] and not all(np.isfinite(w[c]).all() for c in ("nx", "ny", "nz")):
            raise Beyond("a normal is beyond the dtype's range")
    if plan.needs_eye_vector or (plan.manpage_specular and plan.local_viewer):
        np.negative(w["x"], out=w["ex"])
        np.negative(w["y"], out=w["ey"])
        np.negative(w["z"], out=w["ez"])
        unit3(w["ex"], w["ey"], w["ez"], w["d2"], w["t"])
        dot3(w["nx"], w["ny"], w["nz"], w["ex"], w["ey"], w["ez"], w["ne"], w["t"])
    cm = None if colors is None else colors[s:e].astype(acc.dtype, copy=False)
    tv = None if out.terms is None else {side: {name: arr[s:e] for name, arr in d.items()}
                                          for side, d in out.terms.items()}
    for j, (lp, lk) in enumerate(zip(plan.lights, k.lights)):
        _light(plan, j, lp, lk, k, w, F, tv)
    k.factors.accumulate(F, acc, cm, w["t"])
    if tv is not None:
        k.factors.store_terms(F, tv, cm, w["t"])
    k.finish(acc, cm, out, s, e, w)


def _light(plan, j, lp, lk, k, w, F, tv):
    """Write light j's factor rows: att*spot, (n.VP^)*att*spot, f (n.h^)^s att*spot."""
    nx, ny, nz, nL, t = w["nx"], w["ny"], w["nz"], w["nL"], w["t"]
    scale = None                       # att_i * spot_i per vertex; None: the constant lk.scale
    if lp.directional:
        Lx, Ly, Lz = lk.L
        dot3(nx, ny, nz, Lx, Ly, Lz, nL, t)
        L = (Lx, Ly, Lz)
    else:
        L = (w["lx"], w["ly"], w["lz"])
        np.subtract(lk.P[0], w["x"], out=L[0])
        np.subtract(lk.P[1], w["y"], out=L[1])
        np.subtract(lk.P[2], w["z"], out=L[2])
        need_d = lp.attenuation == "distance"
        unit3(*L, w["d2"], t, length=w["d"] if need_d else None)
        dot3(nx, ny, nz, *L, nL, t)
        if need_d:
            scale = _attenuation(lk, w["d"], w["scale"])
        if tv is not None:
            k.store_factor(tv, lp.index, "attenuation", scale, lk.att)
        if lp.spot == "cone":
            scale = _spot(lp, lk, L, w, scale)
            if tv is not None:
                k.store_factor(tv, lp.index, "spot", w["t2"], None)
    w["gate_fix"] = None
    w.pop("gate+", None)
    w.pop("gate-", None)
    if any(lp.specular) and not plan.manpage_specular:
        near = np.flatnonzero(np.abs(nL) <= _BOUNDARY[nL.dtype])
        if near.size:                      # f_i decided in float64 next to n.L = 0
            n64, L64 = _exact_rows(plan, lk, w, near)
            w["gate_fix"] = (near, exact.dot(n64, L64))
    if tv is not None and (lp.directional or lp.spot != "cone"):
        if lp.directional:
            k.store_factor(tv, lp.index, "attenuation", None, 1.0)
        k.store_factor(tv, lp.index, "spot", None, lk.spot)
    rows = k.factors.index
    if (j, "ambient", None) in rows:
        r = F[rows[j, "ambient", None]]
        r.fill(lk.scale) if scale is None else np.copyto(r, scale)
    h_zero = lp.directional and not plan.local_viewer and lk.h_is_zero and not plan.manpage_specular
    half_done = False
    for si, side in enumerate(plan.sides):
        sign = 1.0 if side == "front" else -1.0
        if lp.diffuse[si]:
            r = F[rows[j, "diffuse", si]]
            _diffuse_factor(nL, sign, plan.normalize, r)
            _scaled(r, scale, lk, r)
            if not w["n_bounded"]:
                np.minimum(r, FACTOR_MAX, out=r)     # saturate after att * spot
        if lp.specular[si]:
            r = F[rows[j, "specular", si]]
            if h_zero:                             # h_i = 0: no specular anywhere
                r.fill(0.0)
                continue
            if not half_done:
                _half_dot(plan, lp, lk, k, w, L)
                half_done = True
            fac = _specular_factor(plan, sign, k.shininess[si], w, k.tables[si])
            _scaled(fac, scale, lk, r)
            if not w["n_bounded"]:
                np.minimum(r, FACTOR_MAX, out=r)


def _scaled(fac, scale, lk, out):
    """out = fac * att_i * spot_i (per-vertex `scale`, or the light's constant)."""
    if scale is not None:
        return np.multiply(fac, scale, out=out)
    if lk.scale != 1.0:
        return np.multiply(fac, lk.scale, out=out)
    if out is not fac:
        np.copyto(out, fac)
    return out


# |n.L| or |x - cos c_rli| below this: decide the discontinuity (f_i, the cone edge)
# in float64 with the reference's arithmetic, so both agree on boundary vertices.
_BOUNDARY = {np.dtype(np.float32): 1e-5, np.dtype(np.float64): 1e-12}


def _exact_rows(plan, lk, w, idx):
    """Float64 (n, VP^_pli) of block rows idx from the original inputs."""
    V, n, s, _ = w["_src"]
    rows = idx + s
    n64 = np.asarray(n[rows], dtype=np.float64)
    if plan is not None and plan.normalize:
        n64 = exact.unit(n64)
    P = lk.P64
    if P[3] != 0:
        L64 = exact.light_vector(P, exact.homogeneous64(V[rows]))[0]
    else:
        L64 = np.broadcast_to(exact.unit(P[None, :3]), (len(idx), 3))
    return n64, L64


def _exact_spot(lk, L64):
    x = exact.dot(-L64, lk.sd64[None, :])
    inside = x > 0 if lk.cutoff_is_90 else x >= lk.cos_cutoff64
    return np.where(inside, np.power(np.maximum(x, 0.0), lk.spot_exponent64), 0.0)


def _diffuse_factor(nL, sign, unit_normals, out):
    """n (.) VP^ for this side (the back side uses -n)."""
    if sign > 0:
        np.maximum(nL, 0.0, out=out)
    else:
        np.minimum(nL, 0.0, out=out)
        np.negative(out, out=out)


def _attenuation(lk, d, out):
    """att_i = 1 / (k0 + k1 d + k2 d^2), Horner form so no 0 * inf."""
    k0, k1, k2 = lk.k
    np.multiply(d, k2, out=out)
    out += k1
    out *= d
    out += k0
    np.divide(1.0, out, out=out)
    if lk.saturate:
        np.minimum(out, FACTOR_MAX, out=out)   # d = 0, k0 = 0 -> +inf saturates
    return out


def _spot(lp, lk, L, w, scale):
    """spot_i = x^s_rli inside the cone (x = -VP^ . s^_dli), 0 outside."""
    x, f = w["t2"], w["f"]
    dot3(*L, *lk.spot_dir, x, w["t"])
    np.negative(x, out=x)
    if lk.cutoff_is_90:
        np.greater(x, 0.0, out=f, casting="unsafe")
    else:
        np.greater_equal(x, lk.cos_cutoff, out=f, casting="unsafe")
    edge = 0.0 if lk.cutoff_is_90 else lk.cos_cutoff
    near = np.flatnonzero(np.abs(x - edge) <= _BOUNDARY[x.dtype])
    if lp.spot_power:
        np.maximum(x, 0.0, out=x)
        power(x, lk.spot_exponent, x, w["p"])
        x *= f
    else:
        np.copyto(x, f)
    if near.size:                           # the cone edge decided as the reference does
        x[near] = _exact_spot(lk, _exact_rows(None, lk, w, near)[1])
    if scale is None:
        np.multiply(x, lk.att, out=w["scale"])     # constant 1/k0 (or 1) times spot
    else:
        scale *= x
    return w["scale"]


def _half_dot(plan, lp, lk, k, w, L):
    """w["nh"] = n . h^_i (front sign); w["hzero"] marks vertices where |h_i| = 0."""
    nh, t, d2 = w["nh"], w["t"], w["d2"]
    w.pop("hzero", None)
    if plan.manpage_specular:
        if plan.local_viewer:
            dot3(w["ex"], w["ey"], w["ez"], *L, nh, t)
        elif lp.directional:
            nh.fill(lk.L[2])
        else:
            np.copyto(nh, L[2])
        return
    if lp.directional and not plan.local_viewer:
        dot3(w["nx"], w["ny"], w["nz"], *lk.h_hat, nh, t)
        return
    # h = VP^ + VP^_e; n.h = n.VP^ + n.e; |h|^2 from its components.
    if plan.local_viewer:
        ex, ey, ez, ne = w["ex"], w["ey"], w["ez"], w["ne"]
    else:
        ex, ey, ez, ne = 0.0, 0.0, 1.0, w["nz"]
    hx, hy, hz = w["t2"], w["t3"], w["d"]          # d is free once att_i is known
    np.add(L[0], ex, out=hx)
    np.add(L[1], ey, out=hy)
    np.add(L[2], ez, out=hz)
    dot3(hx, hy, hz, hx, hy, hz, d2, t)
    np.add(w["nL"], ne, out=nh)
    if d2.min(initial=1.0) < _SMALL_H2:
        # |h| << 1: n.VP^ + n.e cancels, and |h|^2 may underflow. n.h^ of these rows
        # as the reference does (h^ scaled by its largest component, then n.h^).
        r = np.flatnonzero(d2 < _SMALL_H2)
        h64 = np.stack([hx[r], hy[r], hz[r]], axis=1).astype(np.float64)
        n64 = np.stack([w["nx"][r], w["ny"][r], w["nz"][r]], axis=1).astype(np.float64)
        nh[r] = exact.dot(n64, exact.unit(h64))
        d2[r] = 1.0                                   # nh[r] is already n.h^
        zero = ~exact.nonzero(h64)
        if zero.any():                                # h = 0: no specular (has-h mask)
            w["hzero"] = np.zeros(len(d2), bool)
            w["hzero"][r[zero]] = True
    np.sqrt(d2, out=d2)
    nh /= d2


# |h_i|^2 below this: n.h is summed from h's components (as the reference does), not as
# n.VP^ + n.e, whose rounding error (~eps |n|) over |h| would swamp n.h^.
_SMALL_H2 = 1e-4


def _specular_factor(plan, sign, shininess, w, table=None):
    """f_i (n (.) h^)^s_rm into w["t2"] for this side."""
    out, nh = w["t2"], w["nh"]
    if sign > 0 or plan.manpage_specular:        # the man page's form ignores n
        np.maximum(nh, 0.0, out=out)
    else:
        np.minimum(nh, 0.0, out=out)
        np.negative(out, out=out)
    if not plan.manpage_specular:
        out *= _gate(w, sign)                    # f_i before the power: 0^s = 0
    if shininess == 0.0:
        np.copyto(out, _gate(w, sign))           # x^0 = 1 wherever f_i = 1 (IEEE pow)
        if plan.manpage_specular:
            out.fill(1.0)
    elif table is not None:
        table.lookup(out, out, w["p"])
    else:
        power(out, shininess, out, w["p"])
        if not w["n_bounded"]:
            np.minimum(out, np.finfo(out.dtype).max, out=out)   # never inf (0 * inf)
    if plan.manpage_specular:
        if plan.local_viewer:
            out *= np.any([w["ex"], w["ey"], w["ez"]], axis=0)   # no eye vector at V = 0
        return out
    hz = w.get("hzero")
    if hz is not None:
        out[hz] = 0.0
    return out


def _gate(w, sign):
    """f_i as 0/1 floats for this side (the back side's n is -n); cached per light."""
    key = "gate+" if sign > 0 else "gate-"
    g = w.get(key)
    if g is None:
        g = w["f"] if sign > 0 else w["p2"]
        (np.greater if sign > 0 else np.less)(w["nL"], 0.0, out=g, casting="unsafe")
        fix = w.get("gate_fix")
        if fix is not None:
            g[fix[0]] = fix[1] > 0 if sign > 0 else fix[1] < 0
        w[key] = g
    return g


def _unlit(state, N, colors, dt):
    if state.index_mode:
        c = np.full(N, _saturate(state.current_index, dt), dtype=dt)
    elif colors is not None:
        c = np.clip(np.asarray(colors, dtype=np.float64), 0, 1).astype(dt)
    else:
        c = np.tile(np.clip(np.asarray(state.current_color, dtype=np.float64), 0, 1).astype(dt), (N, 1))
    return ShadeResult(c, c, {"front": c, "back": c}, {"front": {}, "back": {}})
