"""The compiled evaluator's numba kernels (imported only when numba is installed).

One kernel per (input dtype, compute dtype), the plan's flags as arguments: every branch
on a flag sits outside the loops over a block's vertices, so a state whose structure
changes never waits for a compile. Per block of BLOCK vertices the loops are plain
branch-free arithmetic over contiguous rows (LLVM vectorises them: selects, min/max,
no calls); the powers (n.h)^s and x^e are computed from the float's bits with exp2/log2
polynomials (PyPI's llvmlite has no SVML, so math.pow stays scalar). Vertices near a
discontinuity (f_i, the cone edge) or outside the float range where plain squared
lengths are exact are flagged and recomputed one by one in float64 with the
reference's arithmetic (`_vertex64`), so both evaluators decide them the same way and
no finite input yields NaN or inf. Ranges of vertices run on all cores (the kernel releases the GIL; compiled.py
hands ranges to a thread pool, which also balances load on a shared machine).
"""
from __future__ import annotations

import math

import numpy as np
from llvmlite import ir
from numba import njit, types
from numba.extending import intrinsic, overload

from lightlab.shading.result import FACTOR_MAX

BLOCK = 256            # vertices per inner block (rows of ~25 scratch buffers stay in L1/L2)
OPTS = dict(cache=True, error_model="numpy", nogil=True)

# column indexes of the per-light int flags (LF) and float64 constants (LC)
(DIRECTIONAL, ATT_DISTANCE, SPOT_MODE, SPOT_POWER, CUTOFF90, R_AMB, R_DIF0, R_DIF1, R_SPE0,
 R_SPE1, H_ZERO, FAR, N_LF) = range(13)
(LX, LY, LZ, PX, PY, PZ, K0, K1, K2, SC_CONST, ATT_CONST, SDX, SDY, SDZ, COS_CUT, SPOT_EXP,
 HX, HY, HZ, PHX, PHY, PHZ, PHW, SPOT_CONST, N_LC) = range(25)
# global flags (G)
(NSIDES, LOCAL_VIEWER, NORMALIZE, MANPAGE, INDEX_MODE, SEPARATE, POW_MODE, FUSED, KEEP_TERMS,
 NEEDS_EYE, NFACT, SAME_SHININESS, N_G) = range(13)
POW_MODES = {"exact": 0, "poly": 1, "poly-low": 2, "table": 3}
# compute-dtype constants (Kc)
KC_ZERO, KC_ONE, KC_FMAX, KC_LO, KC_HI, KC_BOUNDARY, KC_NMAX, N_KC = range(8)


# -- bit casts (vectorisable: a bitcast is free) -----------------------------------------
@intrinsic
def _f2i(typingctx, x):
    if x == types.float32:
        return types.int32(x), lambda c, b, s, a: b.bitcast(a[0], ir.IntType(32))


@intrinsic
def _i2f(typingctx, x):
    if isinstance(x, types.Integer):
        def codegen(c, b, s, a):
            v = a[0]
            if v.type.width != 32:
                v = b.trunc(v, ir.IntType(32))
            return b.bitcast(v, ir.FloatType())
        return types.float32(x), codegen


_I23, _I127, _IFF, _IM = np.int32(23), np.int32(127), np.int32(0xFF), np.int32(0x7FFFFF)
_ONE_BITS, _SQRT2_BITS, _STEP, _I1 = (np.int32(0x3F800000), np.int32(0x3FB504F3),
                                      np.int32(0x800000), np.int32(1))
_F0, _F1, _F2 = np.float32(0.0), np.float32(1.0), np.float32(2.0)
_LOG2E, _LN2 = np.float32(1.4426950408889634), np.float32(0.6931471805599453)
_YMAX, _YMIN, _YFLUSH = np.float32(127.0), np.float32(-126.0), np.float32(-100.0)
# ln m = 2 atanh r = 2 (r + r^3/3 + r^5/5 + ...), r = (m-1)/(m+1), m in [sqrt(1/2), sqrt(2))
_A3, _A5, _A7, _A9 = (np.float32(2 / 3), np.float32(2 / 5), np.float32(2 / 7), np.float32(2 / 9))
# 2^f = e^(f ln 2), f in [-1/2, 1/2]: Taylor coefficients 1/k!
_E2, _E3, _E4, _E5, _E6, _E7 = (np.float32(1 / 2), np.float32(1 / 6), np.float32(1 / 24),
                                np.float32(1 / 120), np.float32(1 / 720), np.float32(1 / 5040))


@njit(**OPTS)
def _log2_parts(x):
    """(e, r): x = 2^e m with m in [sqrt(1/2), sqrt(2)), r = (m-1)/(m+1)."""
    bits = _f2i(x)
    e = ((bits >> _I23) & _IFF) - _I127
    mb = (bits & _IM) | _ONE_BITS
    big = mb > _SQRT2_BITS
    mb = (mb - _STEP) if big else mb
    e = (e + _I1) if big else e
    m = _i2f(mb)
    return np.float32(e), (m - _F1) / (m + _F1)


@njit(**OPTS)
def _exp2(y, high):
    """2^y for y <= 127; 0 below 2^-100 (no subnormal products downstream)."""
    y = max(min(y, _YMAX), _YMIN)
    k = np.floor(y + np.float32(0.5))
    f = (y - k) * _LN2
    if high:                                    # degree 7: relative error ~5e-9 (+ rounding)
        p = _F1 + f * (_F1 + f * (_E2 + f * (_E3 + f * (_E4 + f * (_E5 + f * (_E6 + f * _E7))))))
    else:                                       # degree 3: relative error ~6e-4
        p = _F1 + f * (_F1 + f * (_E2 + f * _E3))
    v = p * _i2f((np.int32(k) + _I127) << _I23)
    return _F0 if y < _YFLUSH else v


@njit(**OPTS)
def pow_poly_high(x, s):
    """x^s (x >= 0, s > 0) from the float's bits: log2 by the atanh series to r^9,
    exp2 by a degree-7 polynomial. Error ~1e-7 absolute on [0, 1] for s <= 128."""
    e, r = _log2_parts(x)
    r2 = r * r
    ln = r * (_F2 + r2 * (_A3 + r2 * (_A5 + r2 * (_A7 + r2 * _A9))))
    return _exp2(s * (e + ln * _LOG2E), True)


@njit(**OPTS)
def pow_poly_low(x, s):
    """The cheap end of the frontier: log2 to r^3, exp2 of degree 3 (~1e-3 relative)."""
    e, r = _log2_parts(x)
    ln = r * (_F2 + r * r * _A3)
    return _exp2(s * (e + ln * _LOG2E), False)


def _pow_rows(x, out, b, s, mode, t0, td, tk):
    """out[:b] = x[:b]^s for x >= 0, s > 0, in the chosen mode (see the overloads)."""


@overload(_pow_rows, jit_options=OPTS)
def _pow_rows_impl(x, out, b, s, mode, t0, td, tk):
    if x.dtype == types.float32:
        def impl32(x, out, b, s, mode, t0, td, tk):
            s = np.float32(s)
            k = int(s)
            if s == k and 1 <= k <= 16 and mode != 3:    # small integer: multiplies, exact
                _int_pow(x, out, b, k)
                return
            if mode == 1:
                for j in range(b):
                    out[j] = pow_poly_high(x[j], s)
            elif mode == 2:
                for j in range(b):
                    out[j] = pow_poly_low(x[j], s)
            elif mode == 3:
                _table_pow(x, out, b, t0, td, tk)
            else:
                s64 = np.float64(s)
                for j in range(b):
                    v = np.float32(math.pow(np.float64(x[j]), s64))
                    out[j] = _F0 if v < np.float32(2.0 ** -100) else v
        return impl32

    def impl64(x, out, b, s, mode, t0, td, tk):
        if mode == 3:
            _table_pow(x, out, b, t0, td, tk)
            return
        for j in range(b):
            out[j] = math.pow(x[j], s)
    return impl64


@njit(**OPTS)
def power_rows(x, out, b, s, mode, t0, td, tk):
    """_pow_rows callable from Python (the tests, the bench's findings)."""
    _pow_rows(x, out, b, s, mode, t0, td, tk)


@njit(**OPTS)
def _int_pow(x, out, b, k):
    """out = x^k (1 <= k <= 16) by k-1 multiplies: exact to k ulps, no flush needed
    for the spot exponents this serves (x >= cos c_rli)."""
    for j in range(b):
        out[j] = x[j]
    for _ in range(k - 1):
        for j in range(b):
            out[j] *= x[j]


@njit(**OPTS)
def _table_pow(x, out, b, t0, td, tk):
    scale, top, flush, zero = tk[0], tk[1], tk[2], tk[3]
    for j in range(b):
        u = min(x[j] * scale, top)
        i = np.int32(u)
        v = t0[i] + td[i] * (u - i)
        out[j] = zero if v < flush else v


# -- the block --------------------------------------------------------------------------
# scratch rows of W
(X, Y, Z, NX, NY, NZ, EX, EY, EZ, NE, WX, WY, WZ, D, NL, SC, T1, T2, T3, NH, P, GF, GB, BAD,
 N_W) = range(25)


@njit(**OPTS)
def _load(V, n, s, b, W, G, Kc):
    x, y, z, nx, ny, nz, bad = W[X * BLOCK:(X + 1) * BLOCK], W[Y * BLOCK:(Y + 1) * BLOCK], W[Z * BLOCK:(Z + 1) * BLOCK], W[NX * BLOCK:(NX + 1) * BLOCK], W[NY * BLOCK:(NY + 1) * BLOCK], W[NZ * BLOCK:(NZ + 1) * BLOCK], W[BAD * BLOCK:(BAD + 1) * BLOCK]
    one, zero = Kc[KC_ONE], Kc[KC_ZERO]
    if V.shape[1] == 4:
        for j in range(b):
            w = V[s + j, 3]
            W[X * BLOCK + j] = V[s + j, 0] / w
            W[Y * BLOCK + j] = V[s + j, 1] / w
            W[Z * BLOCK + j] = V[s + j, 2] / w
    else:
        for j in range(b):
            W[X * BLOCK + j] = V[s + j, 0]
            W[Y * BLOCK + j] = V[s + j, 1]
            W[Z * BLOCK + j] = V[s + j, 2]
    for j in range(b):
        W[NX * BLOCK + j] = n[s + j, 0]
        W[NY * BLOCK + j] = n[s + j, 1]
        W[NZ * BLOCK + j] = n[s + j, 2]
    lo, hi, nmax = Kc[KC_LO], Kc[KC_HI], Kc[KC_NMAX]
    if G[NORMALIZE]:
        for j in range(b):
            q = W[NX * BLOCK + j] * W[NX * BLOCK + j] + W[NY * BLOCK + j] * W[NY * BLOCK + j] + W[NZ * BLOCK + j] * W[NZ * BLOCK + j]
            W[BAD * BLOCK + j] = zero if (q >= lo) & (q <= hi) else one
            r = one / np.sqrt(q)
            W[NX * BLOCK + j] *= r
            W[NY * BLOCK + j] *= r
            W[NZ * BLOCK + j] *= r
    else:                                    # |n| > 1: saturation needs the reference's rules
        for j in range(b):
            q = W[NX * BLOCK + j] * W[NX * BLOCK + j] + W[NY * BLOCK + j] * W[NY * BLOCK + j] + W[NZ * BLOCK + j] * W[NZ * BLOCK + j]
            W[BAD * BLOCK + j] = zero if q <= nmax else one
    if G[NEEDS_EYE]:
        ex, ey, ez, ne = W[EX * BLOCK:(EX + 1) * BLOCK], W[EY * BLOCK:(EY + 1) * BLOCK], W[EZ * BLOCK:(EZ + 1) * BLOCK], W[NE * BLOCK:(NE + 1) * BLOCK]
        for j in range(b):
            a, c, d = -W[X * BLOCK + j], -W[Y * BLOCK + j], -W[Z * BLOCK + j]
            q = a * a + c * c + d * d
            W[BAD * BLOCK + j] = W[BAD * BLOCK + j] if (q >= lo) & (q <= hi) else one     # V at the eye, or extreme
            r = one / np.sqrt(q)
            W[EX * BLOCK + j] = a * r
            W[EY * BLOCK + j] = c * r
            W[EZ * BLOCK + j] = d * r
            W[NE * BLOCK + j] = W[NX * BLOCK + j] * W[EX * BLOCK + j] + W[NY * BLOCK + j] * W[EY * BLOCK + j] + W[NZ * BLOCK + j] * W[EZ * BLOCK + j]


@njit(**OPTS)
def _light(jl, b, W, F, LF, LCc, G, Sc, T0, TD, TK, Kc, Fout, s, keep):
    f = LF[jl]
    c = LCc[jl]
    one, zero, fmax = Kc[KC_ONE], Kc[KC_ZERO], Kc[KC_FMAX]
    lo, hi, bnd = Kc[KC_LO], Kc[KC_HI], Kc[KC_BOUNDARY]
    x, y, z, nx, ny, nz = W[X * BLOCK:(X + 1) * BLOCK], W[Y * BLOCK:(Y + 1) * BLOCK], W[Z * BLOCK:(Z + 1) * BLOCK], W[NX * BLOCK:(NX + 1) * BLOCK], W[NY * BLOCK:(NY + 1) * BLOCK], W[NZ * BLOCK:(NZ + 1) * BLOCK]
    lx, ly, lz, d, nl, sc, bad = W[WX * BLOCK:(WX + 1) * BLOCK], W[WY * BLOCK:(WY + 1) * BLOCK], W[WZ * BLOCK:(WZ + 1) * BLOCK], W[D * BLOCK:(D + 1) * BLOCK], W[NL * BLOCK:(NL + 1) * BLOCK], W[SC * BLOCK:(SC + 1) * BLOCK], W[BAD * BLOCK:(BAD + 1) * BLOCK]
    mode = G[POW_MODE]
    directional = f[DIRECTIONAL] != 0
    if directional:
        Lx, Ly, Lz = c[LX], c[LY], c[LZ]
        for j in range(b):
            W[NL * BLOCK + j] = W[NX * BLOCK + j] * Lx + W[NY * BLOCK + j] * Ly + W[NZ * BLOCK + j] * Lz
            W[WX * BLOCK + j] = Lx
            W[WY * BLOCK + j] = Ly
            W[WZ * BLOCK + j] = Lz
    else:
        Px, Py, Pz = c[PX], c[PY], c[PZ]
        far = one if f[FAR] else zero
        for j in range(b):
            a, e, g = Px - W[X * BLOCK + j], Py - W[Y * BLOCK + j], Pz - W[Z * BLOCK + j]
            q = a * a + e * e + g * g
            W[BAD * BLOCK + j] = max(W[BAD * BLOCK + j], far) if (q >= lo) & (q <= hi) else one   # at the light, extreme
            dd = np.sqrt(q)
            r = one / dd
            W[D * BLOCK + j] = dd
            W[WX * BLOCK + j] = a * r
            W[WY * BLOCK + j] = e * r
            W[WZ * BLOCK + j] = g * r
            W[NL * BLOCK + j] = W[NX * BLOCK + j] * W[WX * BLOCK + j] + W[NY * BLOCK + j] * W[WY * BLOCK + j] + W[NZ * BLOCK + j] * W[WZ * BLOCK + j]
    # att_i * spot_i
    if f[ATT_DISTANCE]:
        k0, k1, k2 = c[K0], c[K1], c[K2]
        for j in range(b):
            W[SC * BLOCK + j] = min(one / (k0 + W[D * BLOCK + j] * (k1 + k2 * W[D * BLOCK + j])), fmax)
    else:
        a = c[ATT_CONST] if not directional else one
        for j in range(b):
            W[SC * BLOCK + j] = a
    if keep:
        for j in range(b):
            Fout[NFACT_ROWS(G) + 2 * jl, s + j] = W[SC * BLOCK + j]
    spot_mode = f[SPOT_MODE]
    if spot_mode == 2:
        sx, sp = W[T1 * BLOCK:(T1 + 1) * BLOCK], W[P * BLOCK:(P + 1) * BLOCK]
        Sx, Sy, Sz, cc = c[SDX], c[SDY], c[SDZ], c[COS_CUT]
        edge = zero if f[CUTOFF90] else cc
        for j in range(b):
            v = -(W[WX * BLOCK + j] * Sx + W[WY * BLOCK + j] * Sy + W[WZ * BLOCK + j] * Sz)
            W[BAD * BLOCK + j] = one if abs(v - edge) <= bnd else W[BAD * BLOCK + j]
            W[T1 * BLOCK + j] = max(v, zero)
        if f[SPOT_POWER]:
            _pow_rows(sx, sp, b, c[SPOT_EXP], 1 if mode == 3 else mode, T0[0], TD[0], TK[0])
        else:
            for j in range(b):
                W[P * BLOCK + j] = one
        if f[CUTOFF90]:
            for j in range(b):
                W[P * BLOCK + j] = W[P * BLOCK + j] if W[T1 * BLOCK + j] > zero else zero
                W[SC * BLOCK + j] *= W[P * BLOCK + j]
        else:
            for j in range(b):
                v = -(W[WX * BLOCK + j] * Sx + W[WY * BLOCK + j] * Sy + W[WZ * BLOCK + j] * Sz)
                W[P * BLOCK + j] = W[P * BLOCK + j] if v >= cc else zero
                W[SC * BLOCK + j] *= W[P * BLOCK + j]
        if keep:
            for j in range(b):
                Fout[NFACT_ROWS(G) + 2 * jl + 1, s + j] = W[P * BLOCK + j]
    elif spot_mode == 1:
        k = c[SC_CONST]
        for j in range(b):
            W[SC * BLOCK + j] = k
        if keep:
            for j in range(b):
                Fout[NFACT_ROWS(G) + 2 * jl + 1, s + j] = c[SPOT_CONST]
    elif keep:
        for j in range(b):
            Fout[NFACT_ROWS(G) + 2 * jl + 1, s + j] = one
    # factor rows
    if f[R_AMB] >= 0:
        r = F[f[R_AMB]]
        for j in range(b):
            r[j] = W[SC * BLOCK + j]
    if f[R_DIF0] >= 0:
        r = F[f[R_DIF0]]
        for j in range(b):
            r[j] = min(max(W[NL * BLOCK + j], zero) * W[SC * BLOCK + j], fmax)
    if f[R_DIF1] >= 0:
        r = F[f[R_DIF1]]
        for j in range(b):
            r[j] = min(max(-W[NL * BLOCK + j], zero) * W[SC * BLOCK + j], fmax)
    if f[R_SPE0] < 0 and f[R_SPE1] < 0:
        return
    manpage = G[MANPAGE] != 0
    if f[H_ZERO]:
        for rr in (f[R_SPE0], f[R_SPE1]):
            if rr >= 0:
                F[rr, :b] = zero
        return
    nh = W[NH * BLOCK:(NH + 1) * BLOCK]
    if not manpage:
        for j in range(b):
            W[BAD * BLOCK + j] = one if abs(W[NL * BLOCK + j]) <= bnd else W[BAD * BLOCK + j]        # f_i decided in float64
    if manpage:
        if G[LOCAL_VIEWER]:
            ex, ey, ez = W[EX * BLOCK:(EX + 1) * BLOCK], W[EY * BLOCK:(EY + 1) * BLOCK], W[EZ * BLOCK:(EZ + 1) * BLOCK]
            for j in range(b):
                W[NH * BLOCK + j] = W[EX * BLOCK + j] * W[WX * BLOCK + j] + W[EY * BLOCK + j] * W[WY * BLOCK + j] + W[EZ * BLOCK + j] * W[WZ * BLOCK + j]
        else:
            for j in range(b):
                W[NH * BLOCK + j] = W[WZ * BLOCK + j]
    elif directional and not G[LOCAL_VIEWER]:
        hx, hy, hz = c[HX], c[HY], c[HZ]
        for j in range(b):
            W[NH * BLOCK + j] = W[NX * BLOCK + j] * hx + W[NY * BLOCK + j] * hy + W[NZ * BLOCK + j] * hz
    elif G[LOCAL_VIEWER]:
        ex, ey, ez, ne = W[EX * BLOCK:(EX + 1) * BLOCK], W[EY * BLOCK:(EY + 1) * BLOCK], W[EZ * BLOCK:(EZ + 1) * BLOCK], W[NE * BLOCK:(NE + 1) * BLOCK]
        for j in range(b):
            a, e, g = W[WX * BLOCK + j] + W[EX * BLOCK + j], W[WY * BLOCK + j] + W[EY * BLOCK + j], W[WZ * BLOCK + j] + W[EZ * BLOCK + j]
            q = a * a + e * e + g * g
            W[BAD * BLOCK + j] = W[BAD * BLOCK + j] if q >= lo else one                  # |h| = 0 or tiny
            W[NH * BLOCK + j] = (W[NL * BLOCK + j] + W[NE * BLOCK + j]) / np.sqrt(q)
    else:
        for j in range(b):
            a, e, g = W[WX * BLOCK + j], W[WY * BLOCK + j], W[WZ * BLOCK + j] + one
            q = a * a + e * e + g * g
            W[BAD * BLOCK + j] = W[BAD * BLOCK + j] if q >= lo else one
            W[NH * BLOCK + j] = (W[NL * BLOCK + j] + W[NZ * BLOCK + j]) / np.sqrt(q)
    # per side: u = f_i (n (.) h^), then u^s, times att * spot
    u, p = W[T2 * BLOCK:(T2 + 1) * BLOCK], W[T3 * BLOCK:(T3 + 1) * BLOCK]
    nsides = G[NSIDES]
    if (not manpage and nsides == 2 and G[SAME_SHININESS] and Sc[0] != 0
            and f[R_SPE0] >= 0 and f[R_SPE1] >= 0):
        # front and back gates exclude each other: one power serves both sides
        for j in range(b):
            v = W[NH * BLOCK + j] if W[NL * BLOCK + j] > zero else -W[NH * BLOCK + j]
            W[T2 * BLOCK + j] = max(v, zero) if W[NL * BLOCK + j] != zero else zero
        _pow_rows(u, p, b, Sc[0], mode, T0[0], TD[0], TK[0])
        r0, r1 = F[f[R_SPE0]], F[f[R_SPE1]]
        for j in range(b):
            v = min(W[T3 * BLOCK + j] * W[SC * BLOCK + j], fmax)
            r0[j] = v if W[NL * BLOCK + j] > zero else zero
            r1[j] = v if W[NL * BLOCK + j] < zero else zero
        return
    for si in range(nsides):
        rr = f[R_SPE0] if si == 0 else f[R_SPE1]
        if rr < 0:
            continue
        sgn = one if si == 0 else -one
        sh = Sc[si]
        r = F[rr]
        for j in range(b):
            if manpage:
                W[T2 * BLOCK + j] = max(W[NH * BLOCK + j], zero)
            else:
                gate = one if sgn * W[NL * BLOCK + j] > zero else zero
                W[T2 * BLOCK + j] = max(sgn * W[NH * BLOCK + j], zero) * gate
        if sh == 0:
            for j in range(b):
                if manpage:
                    W[T3 * BLOCK + j] = one
                else:
                    W[T3 * BLOCK + j] = one if sgn * W[NL * BLOCK + j] > zero else zero
        else:
            _pow_rows(u, p, b, sh, mode, T0[si], TD[si], TK[si])
        for j in range(b):
            r[j] = min(W[T3 * BLOCK + j] * W[SC * BLOCK + j], fmax)


@njit(**OPTS)
def NFACT_ROWS(G):
    return G[NFACT]


# -- float64 per-vertex recomputation (the reference's arithmetic) ------------------------
@njit(**OPTS)
def _unit64(a, b, c):
    m = max(abs(a), abs(b), abs(c))
    if m == 0.0:
        return 0.0, 0.0, 0.0, 0.0
    a, b, c = a / m, b / m, c / m
    q = math.sqrt(a * a + b * b + c * c)
    return a / q, b / q, c / q, m * q


@njit(**OPTS)
def _vertex64(i, V, n, LF, LC, G, S, F, col, Fout, keep):
    # F[:, col]: the factor rows; Fout[K + 2 j (+1), i]: att_i, spot_i when keep
    """Every factor row of vertex i in float64, written to column `col` of F."""
    f64max = 1.7976931348623157e308
    if V.shape[1] == 4:
        w = np.float64(V[i, 3])
        x, y, z = np.float64(V[i, 0]) / w, np.float64(V[i, 1]) / w, np.float64(V[i, 2]) / w
    else:
        x, y, z = np.float64(V[i, 0]), np.float64(V[i, 1]), np.float64(V[i, 2])
    nx, ny, nz = np.float64(n[i, 0]), np.float64(n[i, 1]), np.float64(n[i, 2])
    if G[NORMALIZE]:
        nx, ny, nz, _ = _unit64(nx, ny, nz)
    local = G[LOCAL_VIEWER] != 0
    if local:
        ex, ey, ez, em = _unit64(-x, -y, -z)
    else:
        ex, ey, ez, em = 0.0, 0.0, 1.0, 1.0
    has_eye = em > 0.0
    for jl in range(LF.shape[0]):
        f, c = LF[jl], LC[jl]
        if f[DIRECTIONAL]:
            lx, ly, lz = c[LX], c[LY], c[LZ]
            att = 1.0
        else:
            # VP = P - V from the homogeneous position normalised by its largest
            # component: (P' - w' V) / w', finite for every finite input.
            wp = c[PHW]
            ux, uy, uz = c[PHX] - wp * x, c[PHY] - wp * y, c[PHZ] - wp * z
            lx, ly, lz, ul = _unit64(ux, uy, uz)
            if wp < 0:
                lx, ly, lz = -lx, -ly, -lz
            dd = min(ul / abs(wp), f64max)
            den = c[K0] + dd * (c[K1] + c[K2] * dd)
            att = min(1.0 / den if den > 0 else FACTOR_MAX, FACTOR_MAX)
        if f[SPOT_MODE] == 0:
            spot = 1.0
        else:
            v = -(lx * c[SDX] + ly * c[SDY] + lz * c[SDZ])
            inside = v > 0 if f[CUTOFF90] else v >= c[COS_CUT]
            spot = math.pow(max(v, 0.0), c[SPOT_EXP]) if inside else 0.0
        scale = att * spot
        if keep:
            Fout[G[NFACT] + 2 * jl, i] = att
            Fout[G[NFACT] + 2 * jl + 1, i] = spot
        nl = nx * lx + ny * ly + nz * lz
        if f[R_AMB] >= 0:
            F[f[R_AMB], col] = scale
        if f[R_DIF0] >= 0:
            F[f[R_DIF0], col] = min(scale * max(nl, 0.0), FACTOR_MAX)
        if f[R_DIF1] >= 0:
            F[f[R_DIF1], col] = min(scale * max(-nl, 0.0), FACTOR_MAX)
        for si in range(G[NSIDES]):
            rr = f[R_SPE0] if si == 0 else f[R_SPE1]
            if rr < 0:
                continue
            sg = 1.0 if si == 0 else -1.0
            if G[MANPAGE]:
                cc = max(ex * lx + ey * ly + ez * lz, 0.0)
                sf = min(math.pow(cc, S[si]), f64max) if has_eye else 0.0
            else:
                hx, hy, hz = (lx + ex, ly + ey, lz + ez) if (has_eye or not local) else (lx, ly, lz)
                hx, hy, hz, hm = _unit64(hx, hy, hz)
                nh = max(sg * (nx * hx + ny * hy + nz * hz), 0.0)
                gate = sg * nl > 0
                sf = min(math.pow(nh, S[si]), f64max) if (gate and hm > 0) else 0.0
            F[rr, col] = min(scale * sf, FACTOR_MAX)


# -- accumulate and finish ---------------------------------------------------------------
@njit(**OPTS)
def _finish(s, b, F, ACC, NZR, NZK, NZV, C0, FIN, G, front, back, Kc):
    one, zero = Kc[KC_ONE], Kc[KC_ZERO]
    for r in range(ACC.shape[0]):
        a, c0 = ACC[r], C0[r]
        for j in range(b):
            a[j] = c0
    for e in range(NZR.shape[0]):
        a, fr, v = ACC[NZR[e]], F[NZK[e]], NZV[e]
        for j in range(b):
            a[j] += v * fr[j]
    for si in range(G[NSIDES]):
        out = front if si == 0 else back
        if G[INDEX_MODE]:
            dd, sp = ACC[2 * si], ACC[2 * si + 1]
            a_m, d_m, s_m = FIN[si, 0], FIN[si, 1], FIN[si, 2]
            for j in range(b):
                s1 = min(sp[j], one)
                cidx = (one - s1) * dd[j] * (d_m - a_m) + a_m + s1 * (s_m - a_m)
                out[s + j, 0] = min(cidx, s_m)
            continue
        base = si * (6 if G[SEPARATE] else 3)
        for ch in range(3):
            a = ACC[base + ch]
            if G[SEPARATE]:
                a2 = ACC[base + 3 + ch]
                for j in range(b):
                    out[s + j, ch] = min(min(max(a[j], zero), one) + min(max(a2[j], zero), one), one)
            else:
                for j in range(b):
                    out[s + j, ch] = min(max(a[j], zero), one)
        alpha = FIN[si, 0]
        for j in range(b):
            out[s + j, 3] = alpha


@njit(**OPTS)
def run(cstart, cend, V, n, LF, LC, LCc, G, S, Sc, T0, TD, TK, NZR, NZK, NZV, C0, FIN, Kc,
        front, back, Fout):
    """Shade vertices [cstart, cend): fused (G[FUSED]: colours into front/back) or factors
    only (every factor row, and att/spot per light when G[KEEP_TERMS], into Fout (rows, N)).
    Releases the GIL: the caller runs ranges on all cores."""
    K = max(G[NFACT], 1)
    nacc = C0.shape[0]
    keep = G[KEEP_TERMS] != 0
    fused = G[FUSED] != 0
    if True:
        W = np.zeros(N_W * BLOCK, dtype=front.dtype)
        F = np.zeros((K, BLOCK), dtype=front.dtype)
        ACC = np.empty((max(nacc, 1), BLOCK), dtype=front.dtype)
        F64 = np.zeros((K, 1), dtype=np.float64)
        for s in range(cstart, cend, BLOCK):
            b = min(BLOCK, cend - s)
            _load(V, n, s, b, W, G, Kc)
            for jl in range(LF.shape[0]):
                _light(jl, b, W, F, LF, LCc, G, Sc, T0, TD, TK, Kc, Fout, s, keep)
            bad = W[BAD * BLOCK:(BAD + 1) * BLOCK]
            nbad = 0
            for j in range(b):
                nbad += 1 if W[BAD * BLOCK + j] != 0 else 0
            if nbad:
                for j in range(b):
                    if W[BAD * BLOCK + j] != 0:
                        _vertex64(s + j, V, n, LF, LC, G, S, F64, 0, Fout, keep)
                        for r in range(G[NFACT]):
                            F[r, j] = F64[r, 0]
            if fused:
                _finish(s, b, F, ACC, NZR, NZK, NZV, C0, FIN, G, front, back, Kc)
            else:
                for r in range(G[NFACT]):
                    for j in range(b):
                        Fout[r, s + j] = F[r, j]
