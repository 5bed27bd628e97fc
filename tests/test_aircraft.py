"""Aircraft model, files, library lookup and classification."""
from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest

from dxfturn.rules import aircraft as ac
from dxfturn.rules import standards as st
from dxfturn.errors import AircraftNotFound, DxfturnError
from dxfturn.resources import aircraft_dir

FAA_CSV = Path(__file__).resolve().parents[2] / "shared" / "data" / "faa_acd_2023-09-07.csv"
needs_faa = pytest.mark.skipif(not FAA_CSV.exists(), reason="../shared/data FAA database not available")
FT = 0.3048


def _write(tmp_path: Path, text: str, name: str = "plane.toml") -> Path:
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


MINIMAL = 'name = "Example"\ncockpit_to_main_gear = 22.0\nmain_gear_width = 8.0\n'


def _polygon_is_simple(poly: np.ndarray) -> bool:
    n = len(poly)
    segs = [(poly[i], poly[(i + 1) % n]) for i in range(n)]

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    for i in range(n):
        for j in range(i + 1, n):
            if j == i + 1 or (i == 0 and j == n - 1):
                continue
            p1, p2 = segs[i]
            q1, q2 = segs[j]
            d1, d2 = cross(q1, q2, p1), cross(q1, q2, p2)
            d3, d4 = cross(p1, p2, q1), cross(p1, p2, q2)
            if d1 * d2 < 0 and d3 * d4 < 0:
                return False
    return True


# ---------------------------------------------------------------- minimal user file


def test_minimal_file_loads_with_marked_estimates(tmp_path):
    a = ac.find_aircraft(str(_write(tmp_path, MINIMAL)))
    assert a.name == "Example"
    assert a.cockpit_to_main_gear == 22.0 and a.main_gear_width == 8.0
    assert a.nose_gear_to_main_gear == pytest.approx(0.9 * 22.0)
    assert a.gear_legs == (ac.GearLeg("main", 0.0, 4.0),)
    for f in ("nose_gear_to_main_gear", "gear", "length", "wingspan", "outline", "wingtip", "stabiliser_tip"):
        assert f in a.estimated
        assert a.sources[f].startswith("estimated")
    assert a.max_steering_angle == ac.DEFAULT_MAX_STEERING_ANGLE and a.provenance["max_steering_angle"] == "default"
    assert a.tail_height is None and a.provenance["tail_height"] == "absent"
    assert a.datum_length() == 22.0 and a.datum_length("nose") == a.nose_gear_to_main_gear
    assert a.path.endswith("plane.toml")


def test_estimated_outline_is_closed_ccw_and_consistent(tmp_path):
    a = ac.load_aircraft_file(_write(tmp_path, MINIMAL))
    o = a.outline
    assert o.ndim == 2 and o.shape[1] == 2
    assert not np.allclose(o[0], o[-1])
    assert ac.signed_area(o) > 0
    assert _polygon_is_simple(o)
    assert o[:, 0].max() == pytest.approx(a.nose_x) and o[:, 0].min() == pytest.approx(a.tail_x)
    assert a.nose_x - a.tail_x == pytest.approx(a.length)
    assert 2 * a.wingtip[1] == pytest.approx(a.wingspan)
    assert a.nose_x > a.cockpit_to_main_gear > 0 > a.tail_x
    with pytest.raises(ValueError):
        o[0, 0] = 1.0  # read-only


@pytest.mark.parametrize("d,span,length", [(1.0, 10.0, 8.0), (5.0, 40.0, 12.0), (30.0, 60.0, 70.0), (20.0, 30.0, 60.0)])
def test_generic_outline_is_simple_for_odd_proportions(d, span, length):
    nose = ac.estimated_nose_x(d, 0.9 * d, length)
    left, tip, stab = ac.estimate_outline(length, span, nose)
    assert _polygon_is_simple(ac.full_outline(left))
    assert tip[1] == pytest.approx(span / 2)


def test_body_points(tmp_path):
    a = ac.load_aircraft_file(_write(tmp_path, MINIMAL))
    pts = a.body_points()
    for k in ("nose_gear", "main_gear_centre", "wingtip_left", "wingtip_right", "stabiliser_left",
              "stabiliser_right", "nose", "tail", "main_outer_left", "main_outer_right"):
        assert k in pts
    assert pts["main_outer_left"] == (0.0, 4.0) and pts["main_outer_right"] == (0.0, -4.0)
    assert pts["wingtip_right"][1] == -pts["wingtip_left"][1]


def test_full_schema_file(tmp_path):
    text = MINIMAL + """
nose_gear_to_main_gear = 20.0
wingspan = 40.0
length = 45.0
tail_height = 12.0
max_steering_angle = 70
aliases = ["EX1"]
[[gear]]
name = "wing"
x = 1.0
y_outer = 4.0
[[gear]]
name = "centre"
x = -1.0
y_outer = 0.6
[outline]
left = [[24, 0], [20, 2], [8, 2], [-4, 20], [-6, 20], [-1, 2], [-15, 2], [-19, 7], [-20, 7], [-21, 0]]
"""
    a = ac.load_aircraft_file(_write(tmp_path, text))
    assert a.estimated == ()
    assert a.wingtip == (-6.0, 20.0) and a.stabiliser_tip == (-20.0, 7.0)
    assert a.nose_x == 24 and a.tail_x == -21
    assert a.max_steering_angle == 70.0
    assert [g.name for g in a.gear_legs] == ["wing", "centre"]
    assert "centre_outer_left" in a.body_points()
    assert len(a.outline) == 18


# ---------------------------------------------------------------- bad files


@pytest.mark.parametrize(
    "text,needle",
    [
        ('name = "X"\nmain_gear_width = 8.0\n', "cockpit_to_main_gear"),
        ('name = "X"\ncockpit_to_main_gear = 22.0\n', "main_gear_width"),
        ('cockpit_to_main_gear = 22.0\nmain_gear_width = 8.0\n', "name"),
        (MINIMAL.replace("8.0", "-8.0"), "main_gear_width"),
        (MINIMAL.replace("22.0", '"22"'), "cockpit_to_main_gear"),
        (MINIMAL + "wing_span = 30.0\n", "wing_span"),
        (MINIMAL + "max_steering_angle = 120\n", "max_steering_angle"),
        (MINIMAL + "units = \"ft\"\n", "units"),
        (MINIMAL + "[[gear]]\nname = \"main\"\nx = 0\ny_outer = -1\n", "gear.y_outer"),
        (MINIMAL + "[[gear]]\nname = \"main\"\nx = 0\n", "gear.y_outer"),
        (MINIMAL + "[outline]\nleft = [[1, 0], [0, -2], [-1, 0]]\n", "outline.left"),
        (MINIMAL + "[outline]\nlft = []\n", "outline.lft"),
        ("name = = broken", "not valid TOML"),
    ],
)
def test_bad_files_name_file_and_key(tmp_path, text, needle):
    p = _write(tmp_path, text, "bad.toml")
    with pytest.raises(DxfturnError) as exc:
        ac.load_aircraft_file(p)
    msg = str(exc.value)
    assert "bad.toml" in msg and needle in msg


def test_typo_key_suggests_the_right_one(tmp_path):
    with pytest.raises(DxfturnError, match="did you mean 'wingspan'"):
        ac.load_aircraft_file(_write(tmp_path, MINIMAL + "wingspn = 30.0\n"))


def test_missing_file():
    with pytest.raises(DxfturnError, match="not found"):
        ac.find_aircraft("/nonexistent/plane.toml")


def test_gear_legs_off_the_turn_centre_are_flagged(tmp_path):
    text = MINIMAL + "[[gear]]\nname = \"main\"\nx = 0.5\ny_outer = 4.0\n"
    a = ac.load_aircraft_file(_write(tmp_path, text))
    assert any("centred" in w for w in a.warnings)


def _gear_file(tmp_path, y_outer, width=8.95):
    return _write(tmp_path, f'name = "Narrow legs"\ncockpit_to_main_gear = 22.0\nmain_gear_width = {width}\n'
                            f'[[gear]]\nname = "main"\nx = 0.0\ny_outer = {y_outer}\n', "narrow.toml")


def test_gear_legs_that_contradict_the_gear_width_are_refused(tmp_path):
    # review: y_outer 1.0 with T 8.95 m was only a hidden warning, and the run checked
    # the 2 m gear (PASS at 6.00 m) where T/2 fails by 2.52 m
    with pytest.raises(DxfturnError, match=r"narrow\.toml.*not plausible.*'main'.*2\.000 m apart.*"
                                           r"main_gear_width is 8\.950 m.*y_outer to main_gear_width / 2 \(4\.475 m\)"):
        ac.load_aircraft_file(_gear_file(tmp_path, 1.0))
    # within 0.02 m of T (rounding of a planning document): accepted, without a warning
    a = ac.load_aircraft_file(_gear_file(tmp_path, 4.484))
    assert not a.warnings and a.gear_legs[0].y_outer == 4.484
    with pytest.raises(DxfturnError, match="y_outer"):
        ac.load_aircraft_file(_gear_file(tmp_path, 4.49))


def test_a_run_refuses_gear_legs_that_contradict_the_gear_width(turn_dxf, tmp_path):
    import dataclasses

    import dxfturn

    with pytest.raises(DxfturnError, match=r"narrow\.toml.*y_outer"):
        dxfturn.run(turn_dxf, str(_gear_file(tmp_path, 1.0)), fillets="none")
    built = dataclasses.replace(ac.find_aircraft("A320"), gear_legs=(ac.GearLeg("main", 0.0, 1.0),))
    with pytest.raises(DxfturnError, match="y_outer"):
        ac.aircraft_for_run(built)


@pytest.mark.parametrize("line,key", [
    ('faa_adg = "IX"', "classification.faa_adg"),
    ('faa_tdg = "9"', "classification.faa_tdg"),
    ('faa_tdg = "2"', "classification.faa_tdg"),
    ('faa_tdg = true', "classification.faa_tdg"),
    ('icao_code_letter = "G"', "classification.icao_code_letter"),
    ('icao_code_letter_2013 = ""', "classification.icao_code_letter_2013"),
])
def test_classification_values_outside_the_tables_are_refused(tmp_path, line, key):
    f = _write(tmp_path, MINIMAL + f"[classification]\n{line}\n", "cls.toml")
    with pytest.raises(DxfturnError, match=rf"cls\.toml: {key} = .* is not one of"):
        ac.load_aircraft_file(f)


def test_classification_values_are_upper_cased(tmp_path):
    f = _write(tmp_path, MINIMAL + '[classification]\nfaa_adg = "iii"\nfaa_tdg = 3\nicao_code_letter = "c"\n')
    c = ac.load_aircraft_file(f).classification
    assert (c["faa_adg"], c["faa_tdg"], c["icao_code_letter"]) == ("III", "3", "C")
    seven = _write(tmp_path, MINIMAL + '[classification]\nfaa_tdg = "7"\n', "seven.toml")
    assert ac.load_aircraft_file(seven).classification["faa_tdg"] == "7"   # 13A's group 7


def test_a_bad_adg_in_code_is_an_error_not_a_crash():
    import dataclasses

    a = ac.find_aircraft("A320")
    bad = dataclasses.replace(a, classification={**a.classification, "faa_adg": "IX"})
    with pytest.raises(DxfturnError, match="ADG 'IX'"):
        st.gear_margin(bad, "faa")


def test_the_pc12s_13a_group_becomes_its_13b_group():
    c = ac.find_aircraft("PC12").classification
    assert (c["faa_tdg"], c["faa_tdg_13a"]) == ("2A", "2")
    assert any("13A group" in w for w in ac.find_aircraft("PC12").warnings)


# ---------------------------------------------------------------- library lookup


@pytest.mark.parametrize(
    "name,code",
    [("B744", "B744"), ("b744", "B744"), ("B747-400", "B744"), ("747-400", "B744"), ("B747", "B744"),
     ("boeing 747 400", "B744"), ("A380", "A388"), ("a380-800", "A388"), ("A388", "A388"),
     ("737", "B738"), ("B737", "B737"), ("A340", "A346"), ("Boeing 777-300ER", "B77W")],
)
def test_lookup(name, code):
    assert ac.find_aircraft(name).code == code


def test_lookup_miss_suggests():
    with pytest.raises(AircraftNotFound) as exc:
        ac.find_aircraft("B7444")
    msg = str(exc.value)
    assert "Did you mean" in msg and "B744" in msg and "dxfturn aircraft list" in msg


def test_ambiguous_alias_is_an_error(tmp_path):
    for stem in ("X1", "X2"):
        _write(tmp_path, MINIMAL.replace("Example", stem) + 'aliases = ["SAME"]\n', f"{stem}.toml")
    with pytest.raises(DxfturnError, match="ambiguous"):
        ac.find_aircraft("same", library_dir=tmp_path)
    assert ac.find_aircraft("x1", library_dir=tmp_path).name == "X1"


def test_list_and_filters():
    everything = ac.list_aircraft()
    assert len(everything) >= 385
    boeing = ac.list_aircraft("boeing")
    assert boeing and all("boeing" in (a.manufacturer or "").lower() or "boeing" in a.name.lower() for a in boeing)
    f = ac.list_aircraft(code_letter="F")
    assert {"A388", "B748"} <= {a.code for a in f}
    assert all(a.classification["icao_code_letter"] == "F" for a in f)
    assert all(a.classification["faa_tdg"] == "6" for a in ac.list_aircraft(tdg="6"))
    assert all(a.classification["faa_adg"] == "VI" for a in ac.list_aircraft(adg="vi"))


# ---------------------------------------------------------------- library contents


def test_every_library_file_loads_and_passes_the_gate():
    files = sorted(aircraft_dir().glob("*.toml"))
    assert len(files) >= 385
    for p in files:
        a = ac.load_aircraft_file(p)
        assert ac.plausibility_problems(a) == [], p.name
        assert set(a.provenance) == set(ac.PROVENANCE_FIELDS), p.name
        for f, how in a.provenance.items():
            assert how in ("source", "estimated", "default", "absent", "uncited"), (p.name, f)
            assert how == "absent" or a.sources.get(f) or f in ("gear", "wingtip", "stabiliser_tip"), (p.name, f)
        assert a.cockpit_to_main_gear > 0 and a.main_gear_width > 0
        assert len(a.outline) >= 3 and ac.signed_area(a.outline) > 0
        assert a.classification.get("faa_tdg") and a.classification.get("faa_adg")
        assert any("FAA Aircraft Characteristics Database" in s for s in a.sources.values()), p.name


# FAA rows the generator corrects from a cited source, and rows it leaves out (CMG or
# wheelbase longer than the aircraft): scripts/make_aircraft_library.py.
CORRECTED = {"B38M"}
LEFT_OUT = {"AT5T", "CH7B"}


@needs_faa
def test_generated_files_match_the_faa_rows():
    rows = list(csv.DictReader(open(FAA_CSV, newline="", encoding="utf-8")))
    assert len(rows) == 387
    by_code = {a.icao_code: a for a in ac.library()}
    for r in rows:
        if r["ICAO_Code"] in LEFT_OUT:
            assert r["ICAO_Code"] not in by_code
            continue
        a = by_code[r["ICAO_Code"]]
        if r["ICAO_Code"] in CORRECTED:
            continue
        # a 13A group that 13B split (the PC-12's "2") is kept as faa_tdg_13a
        assert a.classification.get("faa_tdg_13a", a.classification["faa_tdg"]) == r["TDG"]
        assert a.classification["faa_tdg"] in ac.CLASSIFICATION_VALUES["faa_tdg"], r["ICAO_Code"]
        assert a.classification["faa_adg"] == r["ADG"]
        if "hand_checked = true" in Path(a.path).read_text():
            continue
        assert a.cockpit_to_main_gear == pytest.approx(float(r["Cockpit_to_Main_Gear_ft"]) * FT, abs=1e-9)
        assert a.main_gear_width == pytest.approx(float(r["Main_Gear_Width_ft"]) * FT, abs=1e-9)
        assert a.nose_gear_to_main_gear == pytest.approx(float(r["Wheelbase_ft"]) * FT, abs=1e-9)


def test_known_row_issues_are_flagged():
    assert any("gear track" in w and "corrected" in w for w in ac.find_aircraft("B38M").warnings)
    assert any("winglet" in w for w in ac.find_aircraft("B744").warnings)
    assert ac.find_aircraft("B764").warnings  # seed table swaps its length and span


def test_hand_checked_multi_leg_gear():
    a = ac.find_aircraft("A388")
    legs = {g.name: g for g in a.gear_legs}
    assert legs["wing"].x == pytest.approx(30.244 - 28.606)
    assert legs["body"].x == pytest.approx(30.244 - 31.882)
    assert 2 * legs["wing"].y_outer == pytest.approx(a.main_gear_width)
    assert a.cockpit_to_main_gear == pytest.approx(2.05 + 30.244)
    b = ac.find_aircraft("B744")
    assert {g.name: g.x for g in b.gear_legs} == {"wing": 1.535, "body": -1.535}
    assert b.cockpit_to_main_gear == pytest.approx(2.34 + 24.07 + 3.07 / 2)
    c = ac.find_aircraft("A346")
    assert {g.name for g in c.gear_legs} == {"wing", "centre"}
    assert c.cockpit_to_main_gear == pytest.approx(4.18 + (32.889 + 33.637) / 2)


def test_ntua_templates_in_body_frame():
    a = ac.find_aircraft("A319")
    assert a.nose_x == pytest.approx(5.070 + 11.039)
    assert a.wingtip[1] == pytest.approx(17.891)
    assert a.nose_x - a.tail_x == pytest.approx(33.84)
    b = ac.find_aircraft("B738")
    assert b.wingtip == pytest.approx((-20.900 + 15.600, 17.160))


# ---------------------------------------------------------------- classification

# ITA and NTUA tables of aircraft.md; the B757-200 is code D by wingspan (the NTUA
# column says C because of its wheelbase).
EXPECTED_LETTERS = {"A388": "F", "A346": "E", "B744": "E", "B773": "E", "A319": "C", "A320": "C",
                    "A321": "C", "B738": "C", "B752": "D", "B763": "D", "B748": "F"}


@pytest.mark.parametrize("code,letter", sorted(EXPECTED_LETTERS.items()))
def test_code_letters_match_the_seed_tables(code, letter):
    a = ac.find_aircraft(code)
    assert a.classification["icao_code_letter"] == letter
    assert ac.icao_code_letter(a.wingspan, a.main_gear_width, "2013") == letter


def test_code_letter_rules():
    assert ac.icao_code_letter(14.9) == "A"
    assert ac.icao_code_letter(15.0) == "B"
    assert ac.icao_code_letter(35.99) == "C" and ac.icao_code_letter(36.0) == "D"
    assert ac.icao_code_letter(80.0) is None
    # the older rule takes the more demanding of wingspan and OMGWS
    assert ac.icao_code_letter(30.0, 9.5, "2018") == "C"
    assert ac.icao_code_letter(30.0, 9.5, "2013") == "D"
    assert ac.icao_code_letter(60.0, 14.5, "2013") == "F"


def test_adg_rules():
    assert ac.faa_adg(48.9 * FT) == "I"
    assert ac.faa_adg(49.0 * FT) == "II"
    assert ac.faa_adg(100 * FT, 46 * FT) == "IV"  # tail height more demanding
    assert ac.faa_adg(261.7 * FT, 79.0 * FT) == "VI"


@needs_faa
def test_tdg_classifier_agrees_with_the_faa():
    rows = list(csv.DictReader(open(FAA_CSV, newline="", encoding="utf-8")))
    agree = sum(
        ac.faa_tdg(float(r["Main_Gear_Width_ft"]) * FT, float(r["Cockpit_to_Main_Gear_ft"]) * FT) == r["TDG"]
        for r in rows
    )
    # Measured 385 / 387 (99.5 %): C414 and the PC-12 (which carries the 13A group "2").
    assert agree / len(rows) >= 0.99, agree


@pytest.mark.parametrize("content,words", [
    (b'name = "X\xff"\ncockpit_to_main_gear = 22.0\nmain_gear_width = 8.0\n', "UTF-8"),
    (b'name = "X"\ncockpit_to_main_gear = 1e-300\nmain_gear_width = 8.0\n', "cannot be meant"),
    (b'name = "X"\ncockpit_to_main_gear = 22.0\nmain_gear_width = 8e9\n', "cannot be meant"),
])
def test_absurd_or_unreadable_files_are_refused(tmp_path, content, words):
    f = tmp_path / "bad.toml"
    f.write_bytes(content)
    with pytest.raises(DxfturnError, match=words):
        ac.load_aircraft_file(f)


# ---------------------------------------------------------------- the plausibility gate

WING = """
wingspan = 40.0
[outline]
left = [[24, 0], [20, 2], [8, 2], [-4, 20], [-6, 20], [-1, 2], [-15, 2], [-19, 7], [-20, 7], [-21, 0]]
"""


def _refused(tmp_path, text, *needles):
    p = _write(tmp_path, text, "bad.toml")
    with pytest.raises(DxfturnError) as exc:
        ac.load_aircraft_file(p)
    msg = str(exc.value)
    assert "bad.toml" in msg and "not plausible" in msg, msg
    for n in needles:
        assert n in msg, msg
    return msg


def test_b38m_is_corrected_to_its_gear_width():
    a = ac.find_aircraft("B38M")
    assert a.main_gear_width == pytest.approx(23.1 * FT) and a.main_gear_track == pytest.approx(18.8 * FT)
    assert a.provenance["main_gear_width"] == "source" and "B37M" in a.sources["main_gear_width"]
    assert a.classification["faa_tdg"] == "3" and a.classification["faa_tdg_source"] == "computed"
    b738 = ac.find_aircraft("B738")
    for standard in ("icao", "faa"):
        assert (st.gear_margin(a, standard, on_curve=True).value
                == st.gear_margin(b738, standard, on_curve=True).value)
    assert st.gear_margin(a, "faa", on_curve=True).value == pytest.approx(10 * FT)


def test_a_track_given_as_gear_width_is_refused(tmp_path):
    # the B38M row as the FAA gives it: MGW 18.8 ft is the track
    text = MINIMAL.replace("8.0", str(18.8 * FT)) + f"main_gear_track = {18.8 * FT}\n"
    msg = _refused(tmp_path, text, "main_gear_width", "main_gear_track", "outer tyre edge")
    ok = MINIMAL + "main_gear_track = 7.0\n"
    assert ac.load_aircraft_file(_write(tmp_path, ok)).main_gear_track == 7.0
    assert "ACAP" in msg


def test_wingspan_below_gear_width_and_length_below_cmg_are_refused(tmp_path):
    _refused(tmp_path, MINIMAL + "wingspan = 7.5\n", "wingspan 7.5", "main_gear_width 8")
    _refused(tmp_path, MINIMAL + "length = 20.0\n", "length 20", "cockpit_to_main_gear 22")


def test_outline_must_match_the_wingspan(tmp_path):
    assert ac.load_aircraft_file(_write(tmp_path, MINIMAL + WING)).wingspan == 40.0
    # within the stated tolerance (1 %, at least 0.1 m)
    assert ac.load_aircraft_file(_write(tmp_path, MINIMAL + WING.replace("40.0", "40.3"))).wingspan == 40.3
    small = MINIMAL + WING.replace("40.0", "35.8").replace("20]", "8]")
    _refused(tmp_path, small, "half the wingspan is 17.900", "8.000")
    _refused(tmp_path, MINIMAL + WING.replace("40.0", "44.0"), "wingspan")
    tip = MINIMAL + WING + "wingtip = [-6, 12]\n"
    _refused(tmp_path, tip, "wingtip")


def test_an_estimated_outline_is_scaled_to_a_sourced_wingspan_with_a_note(tmp_path):
    text = MINIMAL + 'estimated = ["outline"]\n' + WING.replace("40.0", "44.0")
    a = ac.load_aircraft_file(_write(tmp_path, text))
    assert a.wingtip[1] == pytest.approx(22.0) and float(a.outline[:, 1].max()) == pytest.approx(22.0)
    assert a.corrections and "scaled" in a.corrections[0]
    _, notes = ac.aircraft_for_run(a)
    assert any("scaled" in n for n in notes)


def test_a_self_intersecting_outline_is_refused_naming_the_vertex(tmp_path):
    # the stabiliser tip (index 7, 8) is drawn ahead of the wing root: the edges cross
    bad = WING.replace("[-19, 7], [-20, 7]", "[2, 7], [-20, 7]")
    msg = _refused(tmp_path, MINIMAL + bad, "crosses itself", "outline.left[")
    assert "outline.left[6]" in msg or "outline.left[7]" in msg
    # the wingtip's leading and trailing points swapped: the wing's edges cross
    swapped = WING.replace("[-4, 20], [-6, 20]", "[-6, 20], [-4, 20]")
    msg = _refused(tmp_path, MINIMAL + swapped, "crosses itself", "outline.left[2]", "outline.left[4]")


def test_outline_crossing_finder():
    square = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)
    assert ac.outline_crossing(square) is None
    bowtie = np.array([[0, 0], [1, 1], [1, 0], [0, 1]], float)
    assert ac.outline_crossing(bowtie) == (0, 2)
    repeated = np.array([[0, 0], [1, 0], [1, 1], [0.5, 0], [0, 1]], float)
    assert ac.outline_crossing(repeated) is not None


@pytest.mark.parametrize("line,field", [
    ("cockpit_to_main_gear = nan", "cockpit_to_main_gear"),
    ("main_gear_width = inf", "main_gear_width"),
    ("wingspan = -inf", "wingspan"),
    ("wingspan = 1e-300", "wingspan"),
    ("length = 1e9", "length"),
    ("tail_height = nan", "tail_height"),
    ("nose_gear_to_main_gear = 1e12", "nose_gear_to_main_gear"),
    ("max_steering_angle = nan", "max_steering_angle"),
    ("main_gear_track = inf", "main_gear_track"),
    ("[[gear]]\nname = 'main'\nx = nan\ny_outer = 4.0", "gear.x"),
    ("[[gear]]\nname = 'main'\nx = 0.0\ny_outer = 1e-300", "gear.y_outer"),
    ("[outline]\nleft = [[24, 0], [0, inf], [-21, 0]]", "outline.left[1]"),
    ("[outline]\nleft = [[24, 0], [0, 2], [-2e9, 0]]", "outline.left[2]"),
])
def test_non_finite_and_absurd_values_name_field_and_file(tmp_path, line, field):
    body = MINIMAL.replace(f"{field} = ", "#") if field in MINIMAL else MINIMAL
    p = _write(tmp_path, body + line + "\n", "bad.toml")
    with pytest.raises(DxfturnError) as exc:
        ac.load_aircraft_file(p)
    msg = str(exc.value)
    assert "bad.toml" in msg and field in msg and "file" in msg, msg


def test_one_validation_helper_for_options_and_files():
    from dxfturn import pipeline
    from dxfturn import values

    assert pipeline.finite_number is values.finite_number
    assert values.finite_number("--step", "2.5", 0.0, False) == 2.5
    assert values.finite_number("--margin", None) is None
    for bad, words in ((float("nan"), "finite"), ("x", "give a number"), (True, "give a number"),
                       (-1.0, "more than 0"), (1e9, "cannot be meant")):
        with pytest.raises(DxfturnError, match=words) as exc:
            values.finite_number("--step", bad, 0.0, False, magnitude=(1e-3, 1e4))
        assert str(exc.value).startswith("--step")


# ---------------------------------------------------------------- steering limits and provenance


def test_default_steering_limit_is_marked_and_noted_for_the_run():
    a = ac.find_aircraft("C172")
    assert a.max_steering_angle == ac.DEFAULT_MAX_STEERING_ANGLE
    assert a.provenance["max_steering_angle"] == "default" and a.sources["max_steering_angle"].startswith("default")
    _, notes = ac.aircraft_for_run("C172")
    assert any("default" in n and "steering" in n for n in notes)
    b, notes = ac.aircraft_for_run("B738")
    assert b.provenance["max_steering_angle"] == "source" and b.max_steering_angle == 78.0 and notes == []


def test_cited_steering_limits_keep_their_citation():
    cited = [a for a in ac.library() if a.provenance["max_steering_angle"] != "default"]
    assert len(cited) >= 33
    for a in cited:
        assert "seed" in a.sources["max_steering_angle"] or "NTUA" in a.sources["max_steering_angle"], a.code
    # the default is at or below all cited limits but one (the A300B-B2's 50 deg turn)
    assert sum(a.max_steering_angle < ac.DEFAULT_MAX_STEERING_ANGLE for a in cited) == 1


def test_aircraft_built_in_code_pass_the_same_gate():
    import dataclasses

    b738 = ac.find_aircraft("B738")
    c, notes = ac.aircraft_for_run(dataclasses.replace(b738, max_steering_angle=None))
    assert c.max_steering_angle == ac.DEFAULT_MAX_STEERING_ANGLE and any("default" in n for n in notes)
    with pytest.raises(DxfturnError, match="half the wingspan"):
        ac.aircraft_for_run(dataclasses.replace(b738, wingspan=60.0))
    with pytest.raises(DxfturnError, match="gear track"):
        ac.aircraft_for_run(dataclasses.replace(b738, main_gear_track=7.0))


def _show(capsys, *args):
    from dxfturn.cli.main import main

    rc = main(["aircraft", "show", *map(str, args)])
    out = capsys.readouterr()
    return rc, out.out, out.err


def test_show_says_where_each_field_comes_from(capsys):
    rc, out, _ = _show(capsys, "C172")
    assert rc == 0
    assert "max nose steering angle" in out
    line = next(x for x in out.splitlines() if "max nose steering angle" in x)
    assert "(default)" in line and "60.000 deg" in line
    assert "(source)" in next(x for x in out.splitlines() if "main gear width" in x)
    assert "(estimated)" in next(x for x in out.splitlines() if "plan outline" in x)
    assert "(absent)" in next(x for x in out.splitlines() if "main gear track" in x)
    rc, out, _ = _show(capsys, "--json", "C172")
    data = __import__("json").loads(out)
    assert data["provenance"]["max_steering_angle"] == "default"
    assert data["provenance"]["wingspan"] == "source" and data["provenance"]["outline"] == "estimated"
    rc, out, _ = _show(capsys, "--json", "B38M")
    data = __import__("json").loads(out)
    assert data["main_gear_width"] == pytest.approx(7.04088) and data["faa_tdg"] == "3"


def test_show_refuses_an_implausible_file_with_what_to_fix(tmp_path, capsys):
    p = _write(tmp_path, MINIMAL + "wingspan = 7.5\n", "bad.toml")
    rc, out, err = _show(capsys, p)
    assert rc == 2 and "bad.toml" in err and "wingspan" in err and "Traceback" not in err


def test_uncited_values_in_a_user_file_say_so(tmp_path):
    a = ac.load_aircraft_file(_write(tmp_path, MINIMAL + 'wingspan = 40.0\n[sources]\nwingspan = "maker"\n'))
    assert a.provenance["wingspan"] == "source" and a.provenance["cockpit_to_main_gear"] == "uncited"


@needs_faa
def test_generator_is_up_to_date_so_regenerating_keeps_the_fixes(tmp_path, capsys):
    import importlib.util

    spec = importlib.util.spec_from_file_location("make_aircraft_library",
                                                  Path(__file__).resolve().parents[1] / "scripts" /
                                                  "make_aircraft_library.py")
    gen = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(gen)
    assert gen.main([str(FAA_CSV), "--out", str(aircraft_dir()), "--check"]) == 0, capsys.readouterr().out


def test_a_run_notes_the_default_steering_limit_and_refuses_an_implausible_aircraft(turn_dxf, tmp_path):
    import dxfturn

    f = _write(tmp_path, MINIMAL)
    result = dxfturn.run(turn_dxf, str(f), fillets="none")
    assert any("default" in w and "steering" in w for w in result.warnings)
    rep = result.report()
    assert any("default" in w and "steering" in w for w in rep["warnings"])
    assert rep["aircraft"]["provenance"]["max_steering_angle"] == "default"
    assert rep["routes"][0]["steering_limit_deg"] == ac.DEFAULT_MAX_STEERING_ANGLE
    bad = _write(tmp_path, MINIMAL + "wingspan = 7.5\n", "bad.toml")
    with pytest.raises(DxfturnError, match="bad.toml.*not plausible"):
        dxfturn.run(turn_dxf, str(bad), fillets="none")
