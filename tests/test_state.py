"""LightingState: JSON round trip, strict from_dict validation (StateError with .path), merged()."""
from __future__ import annotations

import json
import math

import pytest

import lightlab
from lightlab import LightingState, StateError
from lightlab.state import SCHEMA_VERSION


def custom_state() -> LightingState:
    """A state far from the defaults in every part (so a round trip that drops or
    resets anything shows)."""
    s = LightingState()
    s.lighting = True
    s.normalize = True
    s.model.ambient = (0.1, -0.25, 1.5, 0.5)
    s.model.local_viewer = True
    s.model.two_side = True
    s.model.color_control = "separate"
    L = s.lights[3]
    L.enabled = True
    L.ambient, L.diffuse, L.specular = (0.1, 0.2, 0.3, 0.4), (0.5, 0.6, 0.7, 0.8), (0.9, 1.0, 1.1, 1.2)
    L.position = (1.0, -2.0, 3.5, 1.0)
    L.spot_direction = (0.0, -1.0, -1.0)
    L.spot_exponent, L.spot_cutoff = 12.5, 33.0
    L.attenuation = (0.5, 0.25, 0.125)
    s.lights[7].enabled = True
    s.front.shininess = 128.0
    s.front.emission = (0.05, 0.0, 0.0, 1.0)
    s.back.diffuse = (0.3, 0.2, 0.1, 0.6)
    s.back.color_indexes = (2.0, 30.0, 250.0)
    s.color_material.enabled = True
    s.color_material.face = "back"
    s.color_material.mode = "specular"
    s.current_color = (0.25, 0.5, 0.75, 1.0)
    s.current_index = 17.0
    s.specular_formula = "manpage"
    return s


def json_round_trip(d):
    return json.loads(json.dumps(d))


# ---------------------------------------------------------------------------- round trip
@pytest.mark.parametrize("make", [LightingState, LightingState.gl_defaults, custom_state])
def test_to_dict_from_dict_json_round_trip(make):
    s = make()
    d = json_round_trip(s.to_dict())
    back = LightingState.from_dict(d)
    assert back == s
    assert back.to_dict() == s.to_dict()
    assert isinstance(back.lights[3].position, tuple)


def test_round_trip_distinguishes_states():
    assert custom_state() != LightingState()
    assert LightingState.from_dict(json_round_trip(custom_state().to_dict())) != LightingState()


def test_schema_version_present():
    d = LightingState().to_dict()
    assert d["schema"] == SCHEMA_VERSION == 1
    assert set(d) >= {"lighting", "model", "lights", "front", "back", "color_material"}
    assert len(d["lights"]) == 8


def test_to_dict_is_plain_json_data():
    d = custom_state().to_dict()
    assert json.loads(json.dumps(d, allow_nan=False)) == d


def test_gl_defaults():
    s = LightingState.gl_defaults()
    assert s.model.ambient == (0.2, 0.2, 0.2, 1.0)
    assert s.lights[0].diffuse == (1.0, 1.0, 1.0, 1.0) and s.lights[1].diffuse == (0.0, 0.0, 0.0, 1.0)
    assert not s.lighting and not any(L.enabled for L in s.lights)
    assert s.front.color_indexes == (0.0, 1.0, 1.0) and s.specular_formula == "half_vector"


# ---------------------------------------------------------------------------- from_dict errors
def _set(d, path, value):
    """Set d[path...] (path a list of keys/indexes) to value; returns d."""
    cur = d
    for k in path[:-1]:
        cur = cur[k]
    cur[path[-1]] = value
    return d


def _delete(d, path):
    cur = d
    for k in path[:-1]:
        cur = cur[k]
    del cur[path[-1]]
    return d


def _fails(d, path, value=None, check_value=True):
    with pytest.raises(StateError) as ei:
        LightingState.from_dict(d)
    e = ei.value
    assert isinstance(e, ValueError) and isinstance(e, lightlab.StateError)
    assert e.path == path
    msg = str(e)
    assert path in msg
    if check_value:
        if isinstance(value, float) and math.isnan(value):
            assert isinstance(e.value, float) and math.isnan(e.value)
        else:
            assert e.value == value
        assert repr(value) in msg
    return e


BAD_VALUES = [
    # (keys into to_dict(), bad value, expected path)
    (["front", "shininess"], "10", "front.shininess"),                     # string for a number
    (["lights", 2, "spot_exponent"], "2.0", "lights[2].spot_exponent"),
    (["model", "ambient", 1], "0.2", "model.ambient[1]"),
    (["lighting"], 1, "lighting"),                                          # number for a bool
    (["lights", 5, "enabled"], 0, "lights[5].enabled"),
    (["model", "two_side"], "true", "model.two_side"),
    (["front", "shininess"], True, "front.shininess"),                      # bool for a number
    (["model", "ambient", 1], float("nan"), "model.ambient[1]"),            # non-finite
    (["lights", 3, "position", 0], float("inf"), "lights[3].position[0]"),
    (["back", "shininess"], float("-inf"), "back.shininess"),
    (["current_color", 2], float("nan"), "current_color[2]"),
    (["lights", 0, "spot_exponent"], 128.001, "lights[0].spot_exponent"),   # ranges
    (["lights", 0, "spot_exponent"], -0.5, "lights[0].spot_exponent"),
    (["front", "shininess"], 129, "front.shininess"),
    (["back", "shininess"], -1, "back.shininess"),
    (["lights", 2, "spot_cutoff"], 95, "lights[2].spot_cutoff"),
    (["lights", 2, "spot_cutoff"], 179.9, "lights[2].spot_cutoff"),
    (["lights", 2, "spot_cutoff"], -1.0, "lights[2].spot_cutoff"),
    (["lights", 6, "spot_direction"], [0.0, -1.0], "lights[6].spot_direction"),   # lengths
    (["lights", 6, "position"], [0.0, 0.0, 1.0], "lights[6].position"),
    (["front", "diffuse"], [0.8, 0.8, 0.8, 1.0, 0.0], "front.diffuse"),
    (["back", "color_indexes"], [0.0, 1.0], "back.color_indexes"),
    (["model", "ambient"], "0.2 0.2 0.2 1", "model.ambient"),
    (["model", "color_control"], "both", "model.color_control"),            # choices
    (["specular_formula"], "phong", "specular_formula"),
    (["color_material", "mode"], "shininess", "color_material.mode"),
    (["lights"], [], "lights"),
]


@pytest.mark.parametrize("keys,value,path", BAD_VALUES, ids=[p + "=" + repr(v) for _, v, p in BAD_VALUES])
def test_from_dict_rejects_bad_value_with_path(keys, value, path):
    d = _set(LightingState().to_dict(), keys, value)
    _fails(d, path, value)


@pytest.mark.parametrize("light,k,value", [(1, 0, -0.001), (4, 1, -1.0), (7, 2, -1e-30)])
def test_from_dict_rejects_negative_attenuation(light, k, value):
    d = LightingState().to_dict()
    d["lights"][light]["attenuation"][k] = value
    with pytest.raises(StateError) as ei:
        LightingState.from_dict(d)
    e = ei.value
    assert e.path in (f"lights[{light}].attenuation", f"lights[{light}].attenuation[{k}]")
    assert repr(value) in str(e)


@pytest.mark.parametrize("keys,path", [
    (["model", "two_side"], "model.two_side"),
    (["lights", 4, "spot_cutoff"], "lights[4].spot_cutoff"),
    (["front", "color_indexes"], "front.color_indexes"),
    (["current_index"], "current_index"),
    (["color_material"], "color_material"),
])
def test_from_dict_missing_key_names_it(keys, path):
    d = _delete(LightingState().to_dict(), keys)
    e = _fails(d, path, check_value=False)
    assert "missing" in str(e)


@pytest.mark.parametrize("keys,path", [
    (["colour"], "colour"),
    (["model", "fog"], "model.fog"),
    (["lights", 2, "color"], "lights[2].color"),
    (["back", "Shininess"], "back.Shininess"),
])
def test_from_dict_unknown_key_names_it(keys, path):
    d = _set(LightingState().to_dict(), keys, 1.0)
    e = _fails(d, path, 1.0)
    assert "unknown" in str(e)


def test_from_dict_schema_checked():
    d = LightingState().to_dict()
    d["schema"] = 2
    e = _fails(d, "schema", 2)
    assert "newer lightlab" in str(e) and "reads schema 1" in str(e)
    for bad in ("1", 0, True, None, 1.5):
        d["schema"] = bad
        e = _fails(d, "schema", bad)
        assert "reads schema 1" in str(e)


def test_from_dict_without_schema_reads_the_current_one_and_says_so_once():
    d = LightingState().to_dict()
    del d["schema"]
    notes = []
    assert LightingState.from_dict(d, notes) == LightingState()
    LightingState.from_dict(d, notes)
    assert notes == ['no "schema" key, read as the current schema 1']
    assert LightingState.from_dict(d) == LightingState()          # no list: nothing said


def test_from_dict_needs_an_object():
    _fails([1, 2], "state", [1, 2])


@pytest.mark.parametrize("keys,value,path", [
    (["model"], 5, "model"),
    (["lights", 3], "spot", "lights[3]"),
    (["front"], [0.2, 0.2], "front"),
])
def test_from_dict_object_field_of_wrong_type_names_the_field(keys, value, path):
    # the path names the field itself ("model", "lights[3]"), without a trailing "."
    d = _set(LightingState().to_dict(), keys, value)
    _fails(d, path, value)


def test_boundary_values_accepted():
    d = LightingState().to_dict()
    d["lights"][0]["spot_cutoff"] = 90
    d["lights"][1]["spot_cutoff"] = 0
    d["lights"][2]["spot_cutoff"] = 180
    d["lights"][3]["spot_exponent"] = 128
    d["front"]["shininess"] = 0
    d["back"]["shininess"] = 128.0
    d["lights"][4]["attenuation"] = [0, 0, 0]
    s = LightingState.from_dict(d)
    assert [L.spot_cutoff for L in s.lights[:3]] == [90.0, 0.0, 180.0]
    assert s.lights[3].spot_exponent == 128.0 and s.back.shininess == 128.0
    assert s.lights[4].attenuation == (0.0, 0.0, 0.0)


# ---------------------------------------------------------------------------- merged
def test_merged_partial_overrides():
    base = custom_state()
    before = base.to_dict()
    m = base.merged({"lighting": False, "model": {"two_side": False},
                     "front": {"diffuse": [0.1, 0.2, 0.3, 0.4]}})
    assert base.to_dict() == before                     # the original is untouched
    assert m.lighting is False and m.model.two_side is False
    assert m.front.diffuse == (0.1, 0.2, 0.3, 0.4)
    # everything else kept
    assert m.model.local_viewer is True and m.model.ambient == (0.1, -0.25, 1.5, 0.5)
    assert m.front.shininess == 128.0 and m.lights == base.lights and m.back == base.back


def test_merged_lights_as_dict():
    base = LightingState()
    m = base.merged({"lights": {"1": {"enabled": True, "diffuse": [1.0, 0.0, 0.0, 1.0]},
                                "7": {"spot_cutoff": 45.0}}})
    assert m.lights[1].enabled and m.lights[1].diffuse == (1.0, 0.0, 0.0, 1.0)
    assert m.lights[1].specular == (0.0, 0.0, 0.0, 1.0)        # untouched fields kept
    assert m.lights[7].spot_cutoff == 45.0 and not m.lights[7].enabled
    assert m.lights[0] == base.lights[0] and m.lights[2:7] == base.lights[2:7]
    assert not base.lights[1].enabled


def test_merged_lights_as_full_list():
    base = LightingState()
    lights = [dict(L) for L in base.to_dict()["lights"]]
    lights[2]["enabled"] = True
    lights[2]["position"] = [0.0, 1.0, 0.0, 1.0]
    m = base.merged({"lights": lights})
    assert m.lights[2].enabled and m.lights[2].position == (0.0, 1.0, 0.0, 1.0)
    assert m.lights[0] == base.lights[0]


@pytest.mark.parametrize("over,path", [
    ({"lights": {"1": {"spot_cutoff": 95}}}, "lights[1].spot_cutoff"),
    ({"lights": {"2": {"colour": 1}}}, "lights[2].colour"),
    ({"lights": {"8": {"enabled": True}}}, "lights[8]"),
    ({"lights": {"x": {"enabled": True}}}, "lights[x]"),
    ({"lights": {"0": True}}, "lights[0]"),
    ({"front": {"shininess": "shiny"}}, "front.shininess"),
    ({"model": {"ambient": [1.0, 1.0]}}, "model.ambient"),
    ({"modle": {}}, "modle"),
    ({"lights": {"3": {"attenuation": [1.0, -1.0, 0.0]}}}, "lights[3].attenuation"),
])
def test_merged_errors_name_the_path(over, path):
    with pytest.raises(StateError) as ei:
        LightingState().merged(over)
    assert ei.value.path == path
    assert path in str(ei.value)


def test_merged_needs_an_object():
    with pytest.raises(StateError) as ei:
        LightingState().merged([("lighting", True)])
    assert ei.value.path == "overrides"


def test_merged_lights_as_partial_list_overrides_light_i():
    s = LightingState().merged({"lights": [{"enabled": True}, {"spot_cutoff": 30.0}]})
    assert s.lights[0].enabled and not s.lights[1].enabled
    assert s.lights[1].spot_cutoff == 30.0 and s.lights[0].spot_cutoff == 180.0
