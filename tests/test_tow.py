"""Tow steering limits per type and the tug's outline (issue 18, deliverable 2: tow limits)."""
from __future__ import annotations

import json
import tomllib
from pathlib import Path

import numpy as np
import pytest
from shapely.geometry import Polygon

from conftest import invoke
from dxfturn.errors import DxfturnError
from dxfturn.resources import aircraft_dir
from dxfturn.rules import aircraft as ac
from dxfturn.rules.aircraft import tow as tw

#: The types whose towing limit a document read gives, with that limit (degrees).
SOURCED = {"A318": 95.0, "A319": 95.0, "A320": 95.0, "A321": 95.0,
           "B736": 78.0, "B737": 78.0, "B738": 78.0, "B739": 78.0,
           "A332": 93.0, "A333": 93.0}

MINIMAL = 'name = "Example"\ncockpit_to_main_gear = 22.0\nmain_gear_width = 8.0\n'


def _write(tmp_path: Path, text: str) -> Path:
    p = tmp_path / "plane.toml"
    p.write_text(text, encoding="utf-8")
    return p


def test_every_aircraft_file_has_a_tow_with_sources():
    for a in ac.library():
        t = ac.tow_for(a)
        assert t.steering_limit_source.strip() and t.tug_source.strip(), a.code
        assert not tw.tow_problems(t), a.code
        assert 30.0 <= t.steering_limit_deg <= 100.0


def test_sourced_types_read_their_own_values():
    for code, limit in SOURCED.items():
        with open(aircraft_dir() / f"{code}.toml", "rb") as fh:
            table = tomllib.load(fh)["tow"]
        a = ac.find_aircraft(code)
        t = ac.tow_for(a)
        assert a.tow is t and t.steering_limit_deg == limit == table["steering_limit_deg"]
        assert t.steering_limit_source == table["steering_limit_source"]
        assert t.steering_limit_status in ("manufacturer", "secondary")
        assert t.steering_limit_provenance == "source" and not t.steering_limit_source.startswith("default")
        # each limit read is at or above the type's steering limit: the default's reason
        assert t.steering_limit_deg >= a.max_steering_angle


def test_the_other_types_say_default_and_use_their_steering_limit():
    others = [a for a in ac.library() if a.code not in SOURCED]
    assert others and all(a.tow is None for a in others)
    for a in others:
        t = ac.tow_for(a)
        assert t.steering_limit_status == "default" and t.steering_limit_provenance == "default"
        assert t.steering_limit_source.startswith("default:")
        assert t.steering_limit_deg == a.max_steering_angle


def test_tug_kind_and_size_follow_the_code_letter():
    a388, c172, a320 = (ac.find_aircraft(c) for c in ("A388", "C172", "A320"))
    big = ac.tow_for(a388)
    assert (big.kind, big.tug_length, big.tug_width, big.tug_status) == ("towbarless", 11.25, 4.5, "source")
    assert "AST-1 X" in big.tug_source
    small = ac.tow_for(c172)
    assert small.kind == "towbar" and small.towbar_length > 0 and small.tug_status == "assumption"
    assert ac.tow_for(a320).kind == "towbarless"
    bar = ac.tow_for(a320, kind="towbar")
    assert bar.kind == "towbar" and bar.towbar_length > 0 and bar.steering_limit_deg == 95.0
    with pytest.raises(DxfturnError, match="kind"):
        ac.tow_for(a320, kind="winch")


@pytest.mark.parametrize("code", ["A320", "A388", "C172", "B77W"])
@pytest.mark.parametrize("kind", ["towbarless", "towbar"])
def test_outline_is_a_valid_polygon_ahead_of_the_nose_with_the_stated_size(code, kind):
    t = ac.tow_for(ac.find_aircraft(code), kind=kind)
    out = t.outline()
    poly = Polygon(out)
    assert poly.is_valid and poly.exterior.is_ccw and not out.flags.writeable
    xs, ys = out[:, 0], out[:, 1]
    assert xs.max() > 0
    assert np.isclose(ys.max() - ys.min(), t.tug_width)
    if kind == "towbarless":
        assert np.isclose(xs.min(), -t.behind_nose_gear) and np.isclose(t.behind_nose_gear, 0.5 * t.tug_length)
        assert np.isclose(xs.max() - xs.min(), t.tug_length) and np.isclose(poly.area, t.tug_length * t.tug_width)
    else:
        assert np.isclose(xs.min(), 0.0) and np.isclose(xs.max(), t.towbar_length + t.tug_length)
        assert np.isclose(poly.area, t.tug_length * t.tug_width + t.towbar_length * tw.TOWBAR_WIDTH)


def test_a_file_tow_table_is_read_and_checked(tmp_path):
    a = ac.load_aircraft_file(_write(tmp_path, MINIMAL + '[tow]\nsteering_limit_deg = 80.0\n'
                                     'steering_limit_source = "maker AMM 09"\n'))
    assert a.tow.steering_limit_deg == 80.0 and a.tow.steering_limit_status == "unverified"
    own = ac.load_aircraft_file(_write(tmp_path, MINIMAL + '[tow]\nsteering_limit_deg = 80.0\n'
                                       'steering_limit_source = "maker"\nkind = "towbar"\ntug_length = 4.0\n'
                                       'tug_width = 2.0\ntowbar_length = 3.5\ntug_source = "our tug"\n'))
    assert (own.tow.kind, own.tow.tug_length, own.tow.towbar_length, own.tow.tug_status) == ("towbar", 4.0, 3.5, "file")
    for bad, match in (('steering_limit_deg = 120.0\nsteering_limit_source = "x"\n', "outside 30-100"),
                       ('steering_limit_deg = 20.0\nsteering_limit_source = "x"\n', "outside 30-100"),
                       ('steering_limit_deg = 80.0\n', "steering_limit_source"),
                       ('steering_limit_deg = 80.0\nsteering_limit_source = "x"\nkind = "rope"\n', "kind"),
                       ('steering_limit_deg = 80.0\nsteering_limit_source = "x"\ntug_length = 4.0\n', "tug_width"),
                       ('steering_limit_deg = 80.0\nsteering_limit_source = "x"\nsteer = 1\n', "unknown key"),
                       ('steering_limit_deg = -80.0\nsteering_limit_source = "x"\n', "steering_limit_deg")):
        with pytest.raises(DxfturnError, match=match):
            ac.load_aircraft_file(_write(tmp_path, MINIMAL + "[tow]\n" + bad))


def test_tow_problems_name_what_is_wrong():
    t = ac.tow_for(ac.find_aircraft("A320"))
    bad = tw.Tow(**{**t.__dict__, "tug_length": 0.0, "steering_limit_deg": 101.0})
    problems = " ".join(tw.tow_problems(bad))
    assert "tug_length" in problems and "outside 30-100" in problems


def test_the_defaults_file_is_complete():
    d = tw.defaults()
    assert d["steering_limit"]["status"] == "default"
    for kind in tw.KINDS:
        for letter in "ABCDEF":
            assert tw.default_tug(letter, kind)["kind"] == kind


def test_aircraft_show_prints_the_tow_limit_and_the_tug():
    res = invoke("aircraft", "show", "A320")
    assert res.exit_code == 0
    assert "tow steering limit" in res.output and "95.000 deg" in res.output and "(secondary)" in res.output
    assert "tug" in res.output and "towbarless 6 x 3 m" in res.output and "(assumption)" in res.output
    res = invoke("aircraft", "show", "B77W")
    assert "tow steering limit" in res.output and "(default)" in res.output
    res = invoke("aircraft", "show", "--json", "A388")
    data = json.loads(res.output)["tow"]
    assert data["tug_length"] == 11.25 and data["steering_limit_status"] == "default" and len(data["outline"]) == 4


def test_placed_turns_the_tug_with_the_nose_wheel_to_the_left_for_positive_angles():
    a = ac.find_aircraft("A320")
    t = ac.tow_for(a)
    w = a.nose_gear_to_main_gear
    assert np.allclose(t.placed(w, 0.0), t.outline() + [w, 0.0])
    left = t.placed(w, 90.0)
    # turned 90 deg counter-clockwise: the tug's front (x > 0 in its frame) is now at y > 0
    assert np.isclose(left[:, 1].max(), t.tug_length - t.behind_nose_gear)
    assert np.allclose(left[:, 0].mean(), w) and Polygon(left).exterior.is_ccw


def test_the_towed_aircraft_is_one_object_per_aircraft_and_tow():
    """Every push-back of a run checks the same towed aircraft (its steering limit the
    tow's), so what is derived from it and remembered by identity (its parts) is made
    once, not once per push-back."""
    import dataclasses

    from dxfturn.checks.parts import _cut, aircraft_parts

    a = ac.find_aircraft("A320")
    t = ac.tow_for(a)
    towed = t.towed(a)
    assert towed is t.towed(a) and towed is not a
    assert towed.max_steering_angle == t.steering_limit_deg
    assert np.array_equal(towed.outline, a.outline)
    aircraft_parts(towed)
    misses = _cut.cache_info().misses
    for _ in range(5):
        aircraft_parts(t.towed(a))
    assert _cut.cache_info().misses == misses
    other = dataclasses.replace(t, steering_limit_deg=t.steering_limit_deg - 5.0)
    assert other.towed(a) is not towed and other.towed(a).max_steering_angle == t.steering_limit_deg - 5.0
