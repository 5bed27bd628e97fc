"""Reading real CAD files from ``../shared/data`` (not written by this project).

Sources, as given by ``../shared/data/real-dxf/README.md`` (repository : path @ commit):

- floorplan.dxf: jscad/sample-files : dxf/dxf-parser/floorplan.dxf @ f6f6485 (AutoCAD R2004, mm)
- korean_map_7111_7114.dxf: huifeng-kooboo/dxftoshp : 7111_7114.dxf @ 7a26145 (AutoCAD Map R2007, m)
- libredwg_example_2018.dxf: LibreDWG/libredwg : test/test-data/example_2018.dxf @ 318a874 (AutoCAD R2018, mm)
- libredwg_example_r12.dxf: LibreDWG/libredwg : test/test-data/example_r12.dxf @ 318a874 (AutoCAD R12, mm)
- libredwg_gh109_proxy.dxf: LibreDWG/libredwg : test/test-data/2013/gh109_1.dxf @ 318a874 (AutoCAD R2013)
- ezdxf_hatches_1.dxf: mozman/ezdxf : examples_dxf/hatches_1.dxf @ 5ffc690 (R2018, in)
- ezdxf_poli_all210_r12.dxf: mozman/ezdxf : integration_tests/data/POLI-ALL210_12.DXF @ 5ffc690 (R12)
- ezdxf_recover01_broken.dxf: mozman/ezdxf : integration_tests/data/recover01.dxf @ 5ffc690 (damaged)
- dxfparser_blocks_malformed.dxf: gdsestimating/dxf-parser : test/data/blocks.dxf @ 0df7a37 (malformed)

and ``../shared/data/real-airports/EPKK_Krakow.dxf``, converted from
github.com/miloszes/X-Plane-Airports-EPKK (``apt.dat``, ``earth.wed.xml`` @ 3aa9d64c, GPL-2.0).
"""
from __future__ import annotations

from collections import Counter
from pathlib import Path

import pytest

from dxfturn.io.read.dxfread import open_drawing, read_obstacles, read_pavement, read_routes
from dxfturn.errors import DrawingError

SHARED = Path(__file__).resolve().parents[1].parent / "shared"
REAL = SHARED / "data" / "real-dxf"
KRAKOW = SHARED / "data" / "real-airports" / "EPKK_Krakow.dxf"

pytestmark = pytest.mark.skipif(not REAL.is_dir(), reason=f"shared test data not found at {SHARED}")

FILES = sorted(p.name for p in REAL.glob("*.dxf")) if REAL.is_dir() else []


@pytest.mark.parametrize("name", FILES)
def test_open_never_tracebacks(name):
    """Every file opens, is recovered with a warning, or gives a DrawingError saying what to do."""
    try:
        d = open_drawing(REAL / name)
    except DrawingError as exc:
        assert "re-export" in str(exc)
        return
    if d.recovered:
        assert any("recovered" in w for w in d.warnings)
    assert d.metres_per_unit > 0


def test_recover01_is_recovered():
    """mozman/ezdxf integration_tests/data/recover01.dxf: damaged, ezdxf.recover reads it."""
    d = open_drawing(REAL / "ezdxf_recover01_broken.dxf")
    assert d.recovered and "damaged" in d.warnings[0]
    assert read_routes(d, ["0"])  # its 1441 LINEs are readable


def test_malformed_blocks_gives_clear_error():
    """gdsestimating/dxf-parser test/data/blocks.dxf: malformed beyond recovery."""
    with pytest.raises(DrawingError, match="not a readable DXF file.*SAVEAS"):
        open_drawing(REAL / "dxfparser_blocks_malformed.dxf")


def _polyline_layers(d):
    return sorted({e.dxf.layer for e in d.doc.modelspace() if e.dxftype() in ("LWPOLYLINE", "POLYLINE")})


@pytest.mark.parametrize("name, units, minimum", [
    ("libredwg_example_2018.dxf", "mm", 5),   # LibreDWG example_2018: bulges, INSERT, SPLINE
    ("libredwg_example_r12.dxf", "m", 5),     # LibreDWG example_r12: old POLYLINE (no $INSUNITS)
    ("floorplan.dxf", "mm", 100),             # jscad floorplan: bulges, closed, xref layers
    ("korean_map_7111_7114.dxf", "m", 204),   # dxftoshp 7111_7114: 204 LWPOLYLINE at 180000/304000
    ("ezdxf_poli_all210_r12.dxf", "m", 30),   # ezdxf POLI-ALL210_12: tilted-OCS POLYLINEs with bulges
])
def test_routes_on_polyline_layers(name, units, minimum):
    d = open_drawing(REAL / name)
    assert d.units == units
    routes = read_routes(d, _polyline_layers(d))
    assert len(routes) >= minimum
    assert all(r.guideline.length > 0 for r in routes)


def test_korean_map_origin_keeps_coordinates_small():
    """huifeng-kooboo/dxftoshp 7111_7114.dxf: map coordinates about 180000/304000 m."""
    d = open_drawing(REAL / "korean_map_7111_7114.dxf")
    assert d.origin[0] % 1000 == 0 and d.origin[0] > 1e5
    routes = read_routes(d, _polyline_layers(d))
    pts = [abs(c) for r in routes for c in r.guideline.point([0.0])[0]]
    assert max(pts) < 1e4


def test_hatch_file_pavement_and_obstacles():
    """mozman/ezdxf examples_dxf/hatches_1.dxf: HATCH boundaries (edge and polyline paths)."""
    d = open_drawing(REAL / "ezdxf_hatches_1.dxf")
    area, _ = read_pavement(d, ["0"])
    assert area.area > 0 and area.is_valid
    obstacles = read_obstacles(d, ["0"])
    assert Counter(o.dxftype for o in obstacles)["HATCH"] == 10


def test_proxy_entities_do_not_crash():
    """LibreDWG test-data/2013/gh109_1.dxf: 25 ACAD_PROXY_ENTITY, units not given."""
    d = open_drawing(REAL / "libredwg_gh109_proxy.dxf")
    assert any("--units" in w for w in d.warnings)
    assert read_routes(d, ["DOTE"])


# --------------------------------------------------------------------------- Krakow

needs_krakow = pytest.mark.skipif(not KRAKOW.is_file(), reason=f"{KRAKOW} not found")


@pytest.fixture(scope="module")
def krakow():
    return open_drawing(KRAKOW)


@needs_krakow
def test_krakow_routes(krakow):
    """TWY_CL: 54 polylines of 9.1 km; polylines are never chained, so 54 routes."""
    routes = read_routes(krakow, ["TWY_CL"])
    assert len(routes) == 54
    total = sum(r.guideline.length for r in routes)
    assert total == pytest.approx(9100, rel=0.02)
    assert sum(1 for r in routes for sg in r.guideline.segments if sg.kind == "arc") > 50


@needs_krakow
def test_krakow_pavement_matches_merged_layer(krakow):
    """PAVEMENT (overlapping rings) minus PAVEMENT_HOLES equals PAVEMENT_MERGED read even-odd."""
    area, _ = read_pavement(krakow, ["PAVEMENT"], ["PAVEMENT_HOLES"])
    merged, _ = read_pavement(krakow, ["PAVEMENT_MERGED"])
    assert area.area == pytest.approx(merged.area, rel=0.005)
    assert area.symmetric_difference(merged).area < 0.005 * merged.area


@needs_krakow
def test_krakow_obstacles(krakow):
    buildings = read_obstacles(krakow, ["BUILDINGS"])
    assert len(buildings) == 8 and all(o.kind == "building" and o.geometry.area > 0 for o in buildings)
    stands = read_obstacles(krakow, ["STANDS"])
    assert Counter(o.kind for o in stands) == {"point": 28, "line": 28}
    assert read_obstacles(krakow, ["FENCES"]) == []  # listed in the README, empty in the file
