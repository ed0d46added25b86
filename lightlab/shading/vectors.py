"""Blocked per-component vector kernels with over/underflow-safe fallbacks."""
from __future__ import annotations

import numpy as np

# Squared lengths inside [TINY, HUGE] are exact enough to use directly; outside,
# the block is redone with scaling by the largest component (lighting-notes: a light
# at 1e20 must light in float32; coordinates down to 1e-30).
SAFE_RANGE = {np.dtype(np.float32): (1e-30, 1e37), np.dtype(np.float64): (1e-290, 1e290)}


class Beyond(ArithmeticError):
    """A block holds values its dtype cannot compute with (an infinite or NaN
    component after the cast or the w division): the caller redoes it wider."""


def dot3(ax, ay, az, bx, by, bz, out, tmp):
    """out = a . b; b components may be scalars."""
    np.multiply(ax, bx, out=out)
    np.multiply(ay, by, out=tmp)
    out += tmp
    np.multiply(az, bz, out=tmp)
    out += tmp
    return out


def unit3(x, y, z, d2, tmp, length=None):
    """Normalise (x, y, z) in place; the zero vector stays zero.

    d2 is scratch; if `length` is given it receives |v| (saturated to the dtype max).
    """
    dot3(x, y, z, x, y, z, d2, tmp)
    lo, hi = SAFE_RANGE[d2.dtype]
    if d2.size and not (d2.min() >= lo and d2.max() <= hi):
        return _unit3_scaled(x, y, z, d2, tmp, length)
    np.sqrt(d2, out=d2)
    if length is not None:
        np.copyto(length, d2)
    np.divide(1.0, d2, out=d2)
    x *= d2
    y *= d2
    z *= d2
    return x, y, z


def _unit3_scaled(x, y, z, d2, tmp, length):
    m = np.maximum(np.maximum(np.abs(x), np.abs(y)), np.abs(z))
    if not np.isfinite(m.max(initial=0.0)):
        raise Beyond("a vector component is beyond the dtype's range")
    zero = m == 0
    m[zero] = 1.0
    for c in (x, y, z):
        c /= m
    dot3(x, y, z, x, y, z, d2, tmp)
    np.sqrt(d2, out=d2)
    if length is not None:
        np.multiply(m, d2, out=length)
        length[zero] = 0.0
        np.minimum(length, np.finfo(length.dtype).max, out=length)
    d2[zero] = 1.0
    for c in (x, y, z):
        c /= d2
        c[zero] = 0.0
    return x, y, z


# x + c - c with ulp(c) = FLUSH_BELOW rounds a non-negative x below c to a multiple of
# FLUSH_BELOW: so no result lies in (0, FLUSH_BELOW), and a later product with att * spot
# is subnormal only if att * spot < 2^-26 (float32), an invisible term. The change is at most
# FLUSH_BELOW in absolute value or one ulp relative: far below any colour error.
FLUSH_BELOW = {np.dtype(np.float32): 2.0 ** -100, np.dtype(np.float64): 2.0 ** -996}
_FLUSH = {t: v / np.finfo(t).eps for t, v in FLUSH_BELOW.items()}


def flush_subnormals(x):
    """In place, for x >= 0. Subnormal floats (a high power x^s gives them: 6.5 % of
    uniform x^100 in float32) send every later multiply and the colour matmul down a
    slow microcode path: ~30x slower with 30 % of them. On S3, flushing subnormals saved
    ~15 %, flushing below 2^-100 ~2 % more (`python -m lightlab.bench.findings`)."""
    c = x.dtype.type(_FLUSH[x.dtype])
    x += c
    x -= c
    return x


def power(x, s, out, scratch):
    """out = x^s for x >= 0, s > 0 (x^0 is the caller's business); out may be x.

    Small integer exponents by binary exponentiation; otherwise exp(s log x), which
    is ~35x faster than numpy's float32 pow here and as accurate for x in [0, 1].
    Results below FLUSH_BELOW are rounded away (flush_subnormals).
    """
    return flush_subnormals(_power(x, s, out, scratch))


def _power(x, s, out, scratch):
    s = float(s)
    if s == int(s) and 1 <= s <= 16:
        k = int(s)
        np.copyto(scratch, x)             # scratch = x^(2^j)
        first = True
        while k:
            if k & 1:
                if first:
                    np.copyto(out, scratch)
                    first = False
                else:
                    out *= scratch
            k >>= 1
            if k:
                scratch *= scratch
        return out
    np.log(x, out=out)                    # log 0 = -inf -> exp(-inf) = 0
    out *= s
    np.exp(out, out=out)
    return out


class PowerTable:
    """x^s for x in [0, 1] from a K-entry table with linear interpolation (Mesa's
    shininess table): the bench's speed-for-error knob, never the default."""

    def __init__(self, s, size, dtype):
        x = np.linspace(0.0, 1.0, size)
        t = np.power(x, float(s))
        self.scale = dtype.type(size - 1)
        self.top = dtype.type(size - 1 - 1e-3)
        self.t0 = t[:-1].astype(dtype)
        self.dt = np.diff(t).astype(dtype)

    def lookup(self, x, out, scratch):
        np.multiply(x, self.scale, out=scratch)
        np.minimum(scratch, self.top, out=scratch)
        k = scratch.astype(np.intp)
        scratch -= k                                  # fractional part
        np.take(self.dt, k, out=out)
        out *= scratch
        out += self.t0.take(k)
        return out
