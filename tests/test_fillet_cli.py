"""Fillet proposals through the command line: the calculator and the drawing run."""
import json
import math

import ezdxf
import pytest


from conftest import make_turn_dxf
from conftest import invoke
from conftest import new_drawing

ICAO_KEYS = ("lambda_max", "r", "lambda_allowed", "beta_max_deg", "beta_residual_deg", "F", "l")
FAA_KEYS = ("A_max_deg", "B_max_deg", "F", "L")


def test_calculator_json_keys_and_values():
    res = invoke("fillet", "--aircraft", "B744", "--angle", "90", "--radius", "45.6", "--width", "23",
                 "--margin", "4.5", "--json")
    assert res.exit_code == 0, res.output
    out = json.loads(res.output)
    for k in ICAO_KEYS:
        assert isinstance(out["icao"][k], float), k
    for k in FAA_KEYS:
        assert isinstance(out["faa"][k], float), k
    i = out["icao"]
    # ICAO identities (kinematics.md), exact to the report's rounding (1e-6)
    assert i["lambda_allowed"] == pytest.approx(23 / 2 - (4.5 + 12.6 / 2), abs=2e-6)
    assert i["r"] == pytest.approx(45.6 - (i["lambda_max"] + 4.5 + 12.6 / 2), abs=2e-6)
    assert i["l"] == pytest.approx(i["F"] - 27.945, abs=2e-6)
    assert out["faa"]["A_max_deg"] == pytest.approx(math.degrees(math.asin(27.945 / 45.6)), abs=2e-6)


def test_calculator_feet_input_gives_the_same_metres():
    ft = 0.3048
    m = json.loads(invoke("fillet", "-a", "A321", "--angle", "90", "--radius", "35", "--width", "15",
                          "--margin", "3", "--json", "--method", "icao").output)
    f = json.loads(invoke("fillet", "-a", "A321", "--angle", "90", "--radius", 35 / ft, "--width", 15 / ft,
                          "--margin", 3 / ft, "--units", "ft", "--json", "--method", "icao").output)
    # the answers come in the units asked in (feet), the same figures as the metre run
    assert f["units"] == "ft" and m["units"] == "m"
    for k in ICAO_KEYS:
        if k.endswith("_deg"):
            assert f["icao"][k] == pytest.approx(m["icao"][k], abs=1e-6), k
        elif isinstance(m["icao"][k], float):
            assert f["icao"][k] * ft == pytest.approx(m["icao"][k], abs=1e-5), k
    assert f["icao"]["proposal"]["added_area"] * ft * ft == pytest.approx(m["icao"]["proposal"]["added_area"],
                                                                         rel=1e-4)


def test_calculator_table_and_errors():
    res = invoke("fillet", "-a", "B744", "--angle", "90", "--radius", "45.6", "--width", "23")
    assert res.exit_code == 0 and "ICAO arc-and-tangent" in res.output and "FAA" in res.output
    res = invoke("fillet", "-a", "B744", "--angle", "0", "--radius", "45.6", "--width", "23")
    assert res.exit_code == 2 and "--angle" in res.output


@pytest.fixture(scope="module")
def drawn(tmp_path_factory):
    d = tmp_path_factory.mktemp("fil")
    src = make_turn_dxf(d / "t.dxf")
    out = d / "o.dxf"
    res = invoke(src, "-a", "B744", "--no-envelope", "-o", out, "--standard", "icao-2013", "--fillet", "all", "-v")
    assert res.exit_code == 0, res.output
    return out, json.loads(out.with_suffix(".json").read_text()), res.output


def test_each_method_on_its_own_layer(drawn):
    out, _, _ = drawn
    doc = ezdxf.readfile(out)
    for method in ("ICAO", "ICAO-COMPOSITE", "FAA", "EXACT"):
        layer = f"DXFTURN-B744-FILLET-{method}"
        ents = doc.modelspace().query(f'*[layer=="{layer}"]')
        kinds = {e.dxftype() for e in ents}
        assert {"LINE", "ARC", "HATCH", "LWPOLYLINE"} <= kinds, (layer, kinds)


def test_report_fillet_objects(drawn):
    _, rep, text = drawn
    (curve,) = rep["routes"][0]["curves"]
    fil = curve["fillet"]
    assert fil["taxiway_width"] == pytest.approx(23.0, abs=1e-6)
    for method in ("icao", "icao-composite", "faa", "exact"):
        p = fil[method]
        for k in ("verified", "min_margin", "added_area", "missing_area"):
            assert k in p, (method, k)
        assert p["added_area"] > 0
    for k in ICAO_KEYS:
        assert k in fil["icao"]
    for k in FAA_KEYS:
        assert k in fil["faa"]
    assert fil["exact"]["verified"] is True
    assert fil["faa_tdg_table"]
    assert "fillets for taxiway width" in text


def test_verified_fillets_keep_the_margin_when_re_swept(drawn, tmp_path):
    """Independent re-check: pave the drawing with each verified fillet's area and run
    dxfturn again; the gear margin around that curve must be >= M - 5 mm (the tolerance
    of 'verified')."""
    out, rep, _ = drawn
    doc = ezdxf.readfile(out)
    msp = doc.modelspace()
    margin = rep["settings"]["margin"]
    route = rep["routes"][0]
    curve = route["curves"][0]
    for method in ("icao", "faa", "exact"):
        if not curve["fillet"][method]["verified"]:
            continue
        layer = f"DXFTURN-B744-FILLET-{method.upper()}"
        test_doc = ezdxf.readfile(out)
        tmsp = test_doc.modelspace()
        for e in tmsp.query(f'LWPOLYLINE[layer=="{layer}"]'):
            if e.closed:
                e.dxf.layer = "PAVEMENT"
        p = tmp_path / f"{method}.dxf"
        test_doc.saveas(p)
        res = invoke(p, "-a", "B744", "--no-envelope", "--fillet", "none", "--standard", "icao-2013",
                     "-o", tmp_path / f"{method}_out.dxf")
        assert res.exit_code == 0, res.output
        again = json.loads((tmp_path / f"{method}_out.json").read_text())["routes"][0]
        inner = [v for v in again["violations"] if v["kind"] == "pavement"
                 and curve["station_start"] - 30 < v["station"] < curve["station_end"] + 120]
        assert all(v["worst"] >= margin - 0.005 for v in inner), (method, inner)
    assert len(list(msp)) > 0


def test_no_fillet_option(tmp_path):
    src = make_turn_dxf(tmp_path / "t.dxf")
    res = invoke(src, "-a", "B744", "--no-envelope", "--fillet", "none")
    assert res.exit_code == 0
    rep = json.loads((tmp_path / "t_dxfturn.json").read_text())
    assert rep["routes"][0]["curves"][0]["fillet"] is None


def test_feet_drawing_fillet_in_feet(tmp_path):
    ft = 0.3048
    src = make_turn_dxf(tmp_path / "ft.dxf", units=2, scale=1 / ft)
    met = make_turn_dxf(tmp_path / "m.dxf")
    for p in (src, met):
        # the same standard for both: a feet drawing defaults to FAA
        assert invoke(p, "-a", "B744", "--no-envelope", "--fillet", "icao", "--standard", "icao").exit_code == 0
    f = json.loads((tmp_path / "ft_dxfturn.json").read_text())["routes"][0]["curves"][0]["fillet"]["icao"]
    m = json.loads((tmp_path / "m_dxfturn.json").read_text())["routes"][0]["curves"][0]["fillet"]["icao"]
    assert f["r"] * ft == pytest.approx(m["r"], abs=1e-5)
    assert f["l"] * ft == pytest.approx(m["l"], abs=1e-5)
    assert f["added_area"] * ft * ft == pytest.approx(m["added_area"], rel=1e-3)


def test_right_turn_mirrors_left(tmp_path):
    left = make_turn_dxf(tmp_path / "l.dxf")
    right = make_turn_dxf(tmp_path / "r.dxf", left=False)
    for p in (left, right):
        assert invoke(p, "-a", "A388", "--no-envelope", "--fillet", "icao").exit_code == 0
    a = json.loads((tmp_path / "l_dxfturn.json").read_text())["routes"][0]["curves"][0]
    b = json.loads((tmp_path / "r_dxfturn.json").read_text())["routes"][0]["curves"][0]
    assert (a["direction"], b["direction"]) == ("left", "right")
    for k in ICAO_KEYS:
        assert a["fillet"]["icao"][k] == pytest.approx(b["fillet"]["icao"][k], abs=1e-6)
    assert a["fillet"]["icao"]["added_area"] == pytest.approx(b["fillet"]["icao"]["added_area"], rel=1e-3)


def test_s_bend_spline_is_two_curves_with_fillets():
    """The junction sample's SPLINE S-bend: two bends, opposite directions, each with
    fillets built on an idealised arc (the spline is not one arc)."""
    from conftest import REPO
    import shutil, tempfile
    from pathlib import Path

    tmp = Path(tempfile.mkdtemp())
    src = tmp / "junction.dxf"
    shutil.copy(REPO / "samples" / "junction.dxf", src)
    res = invoke(src, "-a", "A320", "--no-envelope", "--fillet", "icao")
    assert res.exit_code == 0, res.output
    rep = json.loads((tmp / "junction_dxfturn.json").read_text())
    spline = [r for r in rep["routes"] if len(r["handles"]) == 1 and r["curves"]
              and all("spline" in c["note"] for c in r["curves"])]
    (route,) = spline
    a, b = route["curves"]
    assert {a["direction"], b["direction"]} == {"left", "right"}
    for c in (a, b):
        p = c["fillet"]["icao"]
        assert p["verified"] is not None
        assert any("idealised arc" in n for n in p["notes"])


def test_compound_curve_gets_fillets_on_an_idealised_arc(tmp_path):
    """Two tangent arcs (R 40 then R 60, 45 degrees each): fillets are still proposed,
    built on one idealised arc and proved on the drawn geometry."""
    doc, msp = new_drawing()
    b = math.tan(math.radians(45) / 4)
    p1 = (40 * math.sin(math.radians(45)), 40 - 40 * math.cos(math.radians(45)))
    c2 = (p1[0] - 60 * math.sin(math.radians(45)), p1[1] + 60 * math.cos(math.radians(45)))
    p2 = (c2[0] + 60, c2[1])
    msp.add_lwpolyline([(-150, 0, 0, 0, 0), (0, 0, 0, 0, b), (*p1, 0, 0, b), (*p2, 0, 0, 0),
                        (p2[0], p2[1] + 150, 0, 0, 0)], format="xyseb", dxfattribs={"layer": "TWY_CL"})
    path = tmp_path / "compound.dxf"
    doc.saveas(path)
    res = invoke(path, "-a", "B744", "--no-envelope", "--fillet", "all", "--taxiway-width", "23")
    assert res.exit_code == 0, res.output
    (curve,) = json.loads((tmp_path / "compound_dxfturn.json").read_text())["routes"][0]["curves"]
    assert curve["compound"] and curve["deflection_deg"] == pytest.approx(90, abs=1e-6)
    fil = curve["fillet"]
    assert fil["taxiway_width_source"] == "--taxiway-width"
    for m in ("icao", "faa", "exact"):
        assert fil[m]["verified"] is not None, m
        assert fil[m]["added_area"] > 0
    assert fil["exact"]["verified"] is True
    # the idealised radius lies between the two drawn radii
    lam, r, M, T = fil["icao"]["lambda_max"], fil["icao"]["r"], 4.0, 12.6
    assert 40 < r + lam + M + T / 2 < 60


def test_calculator_table_says_why_a_method_does_not_apply():
    # review: the table said "icao not proved"; the reason was only in the JSON notes
    res = invoke("fillet", "--aircraft", "A388", "--angle", "90", "--radius", "20", "--width", "25")
    assert res.exit_code == 0, res.output
    for method in ("icao", "icao-composite"):
        line = next(x for x in res.output.splitlines() if x.strip().startswith(method + " "))
        assert "not applicable: fillet radius r -3.57 m <= 0" in line, line


def _plane(tmp_path, extra=""):
    p = tmp_path / "plane.toml"
    p.write_text('name = "Checked plane"\ncockpit_to_main_gear = 22.0\nmain_gear_width = 8.0\n'
                 'max_steering_angle = 70.0\nwarnings = ["gear track read off a drawing: check it"]\n' + extra,
                 encoding="utf-8")
    return p


def test_an_unknown_faa_group_is_refused_by_run_and_fillet(tmp_path):
    # review: faa_adg "IX" crashed --standard faa with StopIteration
    plane = _plane(tmp_path, '[classification]\nfaa_adg = "IX"\n')
    src = make_turn_dxf(tmp_path / "t.dxf")
    for args in (("fillet", "-a", plane, "--angle", "90", "--radius", "45.6", "--width", "23", "--standard", "faa"),
                 ("run", src, "-a", plane, "--standard", "faa", "--fillet", "none", "-o", tmp_path / "o.dxf")):
        res = invoke(*args)
        assert res.exit_code == 2, res.output
        assert "plane.toml" in res.output and "classification.faa_adg" in res.output, res.output


def test_aircraft_warnings_are_in_the_terminal_summary(tmp_path):
    plane = _plane(tmp_path)
    src = make_turn_dxf(tmp_path / "t.dxf")
    warning = "aircraft plane data warning: gear track read off a drawing: check it"
    res = invoke(src, "-a", plane, "--fillet", "none", "--no-envelope", "-o", tmp_path / "o.dxf")
    assert res.exit_code == 0, res.output
    lines = res.output.splitlines()
    assert warning in lines
    assert lines.index(warning) < next(i for i, x in enumerate(lines) if x.startswith("VERDICT"))
    fleet = invoke(src, "-a", f"{plane},A320", "--fillet", "none", "--no-envelope", "-o", tmp_path / "f.dxf")
    assert fleet.exit_code == 0, fleet.output
    assert warning in fleet.output.splitlines()
    assert any(x.startswith("aircraft A320 data warning: wingspan 35.8 m") for x in fleet.output.splitlines())
