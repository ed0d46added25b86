"""LightingState: plain, JSON-round-trip data of everything lighting needs.

Lights are stored already in eye space (GL_POSITION after the modelview of its
glLight call, GL_SPOT_DIRECTION after that modelview's 3x3). Every layer (GL API,
shading core, app, lessons) shares this one type.
"""
from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field, fields
from typing import Any

SCHEMA_VERSION = 1
MAX_LIGHTS = 8
COLOR_CONTROLS = ("single", "separate")
SPECULAR_FORMULAS = ("half_vector", "manpage")
CM_FACES = ("front", "back", "front_and_back")
CM_MODES = ("ambient", "diffuse", "specular", "emission", "ambient_and_diffuse")


class StateError(ValueError):
    """Invalid lighting state; `path` names the field (e.g. "lights[2].spot_cutoff")."""

    def __init__(self, path: str, value: Any, why: str):
        self.path, self.value, self.why = path, value, why
        super().__init__(f"{path}: {why} (got {value!r})")


@dataclass
class LightModel:
    """glLightModel state: a_cs (ambient), LOCAL_VIEWER, TWO_SIDE, COLOR_CONTROL."""
    ambient: tuple = (0.2, 0.2, 0.2, 1.0)
    local_viewer: bool = False
    two_side: bool = False
    color_control: str = "single"


@dataclass
class Light:
    """One light source in eye space.

    ambient a_cli, diffuse d_cli, specular s_cli; position P_pli (w = 0: direction);
    spot_direction s_dli; spot_exponent s_rli; spot_cutoff c_rli (degrees);
    attenuation (k0, k1, k2).
    """
    enabled: bool = False
    ambient: tuple = (0.0, 0.0, 0.0, 1.0)
    diffuse: tuple = (0.0, 0.0, 0.0, 1.0)
    specular: tuple = (0.0, 0.0, 0.0, 1.0)
    position: tuple = (0.0, 0.0, 1.0, 0.0)
    spot_direction: tuple = (0.0, 0.0, -1.0)
    spot_exponent: float = 0.0
    spot_cutoff: float = 180.0
    attenuation: tuple = (1.0, 0.0, 0.0)

    @property
    def directional(self) -> bool:
        return self.position[3] == 0.0


@dataclass
class Material:
    """One face's material: emission e_cm, ambient a_cm, diffuse d_cm, specular s_cm,
    shininess s_rm, colour indexes (a_m, d_m, s_m)."""
    ambient: tuple = (0.2, 0.2, 0.2, 1.0)
    diffuse: tuple = (0.8, 0.8, 0.8, 1.0)
    specular: tuple = (0.0, 0.0, 0.0, 1.0)
    emission: tuple = (0.0, 0.0, 0.0, 1.0)
    shininess: float = 0.0
    color_indexes: tuple = (0.0, 1.0, 1.0)


@dataclass
class ColorMaterial:
    """glColorMaterial(face, mode) and GL_COLOR_MATERIAL enable."""
    enabled: bool = False
    face: str = "front_and_back"
    mode: str = "ambient_and_diffuse"


def _default_lights() -> list:
    lights = [Light() for _ in range(MAX_LIGHTS)]
    lights[0].diffuse = (1.0, 1.0, 1.0, 1.0)
    lights[0].specular = (1.0, 1.0, 1.0, 1.0)
    return lights


@dataclass
class LightingState:
    """Everything the lighting equation reads; the constructor gives the GL defaults.

    `specular_formula` is "half_vector" (the spec, default) or "manpage" (the man
    page's literal wording, a labelled teaching alternative)."""
    lighting: bool = False
    index_mode: bool = False
    normalize: bool = False
    model: LightModel = field(default_factory=LightModel)
    lights: list = field(default_factory=_default_lights)
    front: Material = field(default_factory=Material)
    back: Material = field(default_factory=Material)
    color_material: ColorMaterial = field(default_factory=ColorMaterial)
    current_color: tuple = (1.0, 1.0, 1.0, 1.0)
    current_index: float = 1.0
    specular_formula: str = "half_vector"

    @classmethod
    def gl_defaults(cls) -> "LightingState":
        """The exact GL initial state (lighting and every light disabled)."""
        return cls()

    def copy(self) -> "LightingState":
        return copy.deepcopy(self)

    def enabled_lights(self) -> list:
        return [(i, L) for i, L in enumerate(self.lights) if L.enabled]

    def to_dict(self) -> dict:
        d = _to_plain(self)
        d["schema"] = SCHEMA_VERSION
        return d

    @classmethod
    def from_dict(cls, d: Any, notes: list | None = None) -> "LightingState":
        """Strict load: every key present, nothing unknown, values valid. A missing
        "schema" is read as the current one (its note is appended to `notes`, if given,
        for the caller to tell the user once); any other schema is a StateError."""
        if not isinstance(d, dict):
            raise StateError("state", d, "must be an object")
        d = dict(d)
        note = check_schema(d, "schema", SCHEMA_VERSION)
        d.pop("schema", None)
        if note and notes is not None and note not in notes:
            notes.append(note)
        return _build(cls, d, "")

    def merged(self, overrides: Any) -> "LightingState":
        """A new state with `overrides` (a partial dict) applied, validated.

        Lights may be given as a list (element i overrides light i) or as a
        dict {"1": {...}}; each light override may be partial."""
        if not isinstance(overrides, dict):
            raise StateError("overrides", overrides, "must be an object")
        base = self.to_dict()
        _merge(base, overrides, "")
        return LightingState.from_dict(base)


def check_schema(d: dict, key: str, current: int, path: str | None = None) -> str:
    """The schema version `d[key]` of a saved state, checked: "" for the current one, a
    note (to tell the user once) when the key is missing (read as the current one), a
    StateError naming the value and the supported version for anything else."""
    path = path or key
    if key not in d:
        return f'no "{path}" key, read as the current {path} {current}'
    v = d[key]
    if isinstance(v, int) and not isinstance(v, bool):
        if v == current:
            return ""
        if v > current:
            raise StateError(path, v, f"from a newer lightlab; this one reads {path} {current} "
                             "only, update lightlab to open it")
    raise StateError(path, v, f"unknown version: this lightlab reads {path} {current}")


# ---- plain-data conversion and validation --------------------------------------

_VECTORS = {"ambient": 4, "diffuse": 4, "specular": 4, "emission": 4, "position": 4,
            "spot_direction": 3, "attenuation": 3, "color_indexes": 3, "current_color": 4}
_RANGES = {"spot_exponent": (0.0, 128.0), "shininess": (0.0, 128.0)}
_CHOICES = {"color_control": COLOR_CONTROLS, "specular_formula": SPECULAR_FORMULAS,
            "face": CM_FACES, "mode": CM_MODES}


def _to_plain(obj):
    if hasattr(obj, "__dataclass_fields__"):
        return {f.name: _to_plain(getattr(obj, f.name)) for f in fields(obj)}
    if isinstance(obj, (list, tuple)):
        return [_to_plain(v) for v in obj]
    return obj


def _number(path, v):
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise StateError(path, v, "must be a number")
    v = float(v)
    if not math.isfinite(v):
        raise StateError(path, v, "must be finite")
    return v


def _value(path, name, default, v):
    if isinstance(default, bool):
        if not isinstance(v, bool):
            raise StateError(path, v, "must be true or false")
        return v
    if isinstance(default, str):
        if v not in _CHOICES[name]:
            raise StateError(path, v, f"must be one of {', '.join(_CHOICES[name])}")
        return v
    if isinstance(default, tuple):
        n = _VECTORS[name]
        if not isinstance(v, (list, tuple)) or len(v) != n:
            raise StateError(path, v, f"must be a list of {n} numbers")
        t = tuple(_number(f"{path}[{k}]", x) for k, x in enumerate(v))
        if name == "attenuation" and min(t) < 0:
            raise StateError(path, v, "attenuation factors must be >= 0")
        return t
    x = _number(path, v)
    if name in _RANGES and not _RANGES[name][0] <= x <= _RANGES[name][1]:
        lo, hi = _RANGES[name]
        raise StateError(path, v, f"must be in [{lo:g}, {hi:g}]")
    if name == "spot_cutoff" and not (0.0 <= x <= 90.0 or x == 180.0):
        raise StateError(path, v, "must be in [0, 90] or exactly 180")
    return x


def _build(cls, d, prefix):
    if not isinstance(d, dict):
        raise StateError(prefix.rstrip(".") or "state", d, "must be an object")
    known = {f.name: f for f in fields(cls)}
    for k in d:
        if k not in known:
            raise StateError(f"{prefix}{k}", d[k], "unknown key")
    proto = cls()
    kw = {}
    for name, f in known.items():
        path = f"{prefix}{name}"
        if name not in d:
            raise StateError(path, None, "missing")
        default = getattr(proto, name)
        v = d[name]
        if name == "lights":
            if not isinstance(v, list) or len(v) != MAX_LIGHTS:
                raise StateError(path, v, f"must be a list of {MAX_LIGHTS} lights")
            kw[name] = [_build(Light, x, f"lights[{i}].") for i, x in enumerate(v)]
        elif hasattr(default, "__dataclass_fields__"):
            kw[name] = _build(type(default), v, f"{path}.")
        else:
            kw[name] = _value(path, name, default, v)
    return cls(**kw)


def _merge(base, over, prefix):
    for k, v in over.items():
        path = f"{prefix}{k}"
        if k not in base:
            raise StateError(path, v, "unknown key")
        if k == "lights" and isinstance(v, (dict, list)):
            items = v.items() if isinstance(v, dict) else enumerate(v)
            for i, lv in items:
                try:
                    idx = int(i)
                except (TypeError, ValueError):
                    raise StateError(f"{path}[{i}]", lv, "light index must be 0..7") from None
                if not 0 <= idx < MAX_LIGHTS:
                    raise StateError(f"{path}[{i}]", lv, "light index must be 0..7")
                if not isinstance(lv, dict):
                    raise StateError(f"{path}[{i}]", lv, "must be an object")
                _merge(base[k][idx], lv, f"lights[{idx}].")
        elif isinstance(base[k], dict) and isinstance(v, dict):
            _merge(base[k], v, f"{path}.")
        else:
            base[k] = v
