"""Integer <-> float conversions of GL 2.1 table 2.9 and the get rules."""
from __future__ import annotations

import math

import numpy as np

_FLT_MAX = float(np.finfo(np.float32).max)

INT_MAX = 2 ** 31 - 1
INT_MIN = -(2 ** 31)


def int_to_color(c: int) -> float:
    """Integer colour component c -> (2c + 1) / (2^32 - 1): 2^31-1 -> 1.0, -2^31 -> -1.0."""
    return (2.0 * int(c) + 1.0) / (2.0 ** 32 - 1.0)


def color_to_int(f: float) -> int:
    """Inverse of int_to_color, rounded to nearest and saturated to the int32 range."""
    if math.isnan(f):
        return 0
    v = ((2.0 ** 32 - 1.0) * f - 1.0) / 2.0
    if v >= INT_MAX:
        return INT_MAX
    if v <= INT_MIN:
        return INT_MIN
    return int(math.floor(v + 0.5))


def float_to_int(f: float) -> int:
    """Non-colour float state returned by an integer get: rounded to nearest."""
    if math.isnan(f):
        return 0
    if f >= INT_MAX:
        return INT_MAX
    if f <= INT_MIN:
        return INT_MIN
    return int(math.floor(f + 0.5))


def to_glfloat(values) -> np.ndarray:
    """Stored (float64) state -> GLfloat for the *fv gets.

    Decision "Extreme values": lightlab stores what the call passed, also a finite value
    no GLfloat can hold (1e300 stays 1e300, as glGetDoublev shows, and it lights as
    1e300); a float get saturates it to +-FLT_MAX (the GLfloat nearest without leaving
    the finite numbers) instead of rounding it to inf. NaN and +-inf are returned as stored."""
    a = np.asarray(values, dtype=np.float64)
    finite = np.isfinite(a)
    return np.where(finite, np.clip(np.where(finite, a, 0.0), -_FLT_MAX, _FLT_MAX), a).astype(np.float32)
