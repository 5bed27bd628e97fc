"""Shared test helpers: the command line through click's CliRunner, the drawing builders
every test file draws its small DXF drawings with, and the ../shared material (skipped
when absent).

Builders save (or return) ezdxf documents whose entities are fixed by their parameters:
turns, straight taxiways with the obstacles and islands beside them, a junction of
split centerlines, routes of pieces from the oracle, and the seed study's layout.
"""
from __future__ import annotations

import math
import shutil
import subprocess
from collections.abc import Iterable, Mapping
from pathlib import Path

import ezdxf
import numpy as np
import pytest
import shapely
import shapely.ops
from click.testing import CliRunner, Result
from ezdxf.acis import api as acis
from ezdxf.document import Drawing
from ezdxf.layouts import Modelspace
from ezdxf.render.mesh import MeshBuilder
from shapely.geometry import LineString

from dxfturn.cli.main import cli
from dxfturn.rules.aircraft import find_aircraft

from oracle import Route as OracleRoute

REPO = Path(__file__).resolve().parents[1]
SHARED = REPO.parent / "shared"


@pytest.fixture
def shared():
    """The project's shared folder (real DXF files, FAA data); skip when CI lacks it."""
    if not SHARED.is_dir():
        pytest.skip(f"../shared not found at {SHARED}: real-data tests need it")
    return SHARED


#: The subcommands that take no drawing (``invoke(..., fillets=False)`` leaves them alone).
NO_DRAWING = ("fillet", "aircraft")


def invoke(*args: object, fillets: bool = True) -> Result:
    """The ``dxfturn`` command line on ``args`` (each passed through ``str``), in-process.

    Parameters
    ----------
    *args
        The command line after ``dxfturn``: paths, options and values.
    fillets
        False adds ``--fillet none`` to a drawing run that names no ``--fillet``, to skip
        the fillet design in tests that never inspect it (tests/test_fillet_cli.py and
        tests/test_route_proof.py do).

    Returns
    -------
    click.testing.Result
        Exit code and output (stderr mixed in). Exceptions other than ``SystemExit``
        propagate, so a crash shows its traceback instead of a bare exit code 1.
    """
    argv = [str(a) for a in args]
    if not fillets and argv and argv[0] not in NO_DRAWING and "--fillet" not in argv:
        argv += ["--fillet", "none"]
    return CliRunner().invoke(cli, argv, catch_exceptions=False)


def ogrinfo(path: Path, *args: str) -> str:
    """What GDAL's ``ogrinfo -ro -q -al ARGS PATH`` prints (the independent DXF reader);
    the test skips when gdal-bin is not installed, and fails when ogrinfo does."""
    exe = shutil.which("ogrinfo")
    if exe is None:
        pytest.skip("ogrinfo (gdal-bin) not installed")
    p = subprocess.run([exe, "-ro", "-q", "-al", *args, str(path)], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    return p.stdout


# -- drawings: a new document and its saving ---------------------------------------------------

def new_drawing(version: str = "R2013", units: int | None = 6, setup: bool = False,
                layers: Mapping[str, int | None] | Iterable[str] = ()) -> tuple[Drawing, Modelspace]:
    """A new ezdxf document and its modelspace.

    Parameters
    ----------
    version
        The DXF version, ``"R2013"`` or ``"R12"``.
    units
        The ``$INSUNITS`` code (6: metres, 2: feet); None leaves ezdxf's header as it is.
    setup
        ezdxf's standard linetypes, text and dimension styles.
    layers
        Layers to add first: names, or a mapping of name to ACI colour (None: ezdxf's).
    """
    doc = ezdxf.new(version, setup=setup)
    if units is not None:
        doc.header["$INSUNITS"] = units
    colours = layers if isinstance(layers, Mapping) else dict.fromkeys(layers)
    for name, colour in colours.items():
        if colour is None:
            doc.layers.add(name)
        else:
            doc.layers.add(name, color=colour)
    return doc, doc.modelspace()


def save(folder: Path, doc: Drawing, name: str = "t.dxf", insunits: int | None = 6) -> Path:
    """Save ``doc`` as ``folder / name``, first setting ``$INSUNITS`` unless it is None."""
    if insunits is not None:
        doc.header["$INSUNITS"] = insunits
    path = folder / name
    doc.saveas(path)
    return path


# -- turns ------------------------------------------------------------------------------------

def make_turn_dxf(path, radius=45.6, deflection=90.0, lead=150.0, width=23.0, units=6,
                  scale=1.0, offset=(0.0, 0.0), version="R2013", left=True):
    """A straight - arc - straight centerline on TWY_CL, a plain taxiway on PAVEMENT.

    ``scale`` converts metres to drawing units (1/0.3048 for feet), ``offset`` is added
    in drawing units.
    """
    doc, msp = new_drawing(version, units=units, setup=True,
                           layers={"TWY_CL": 2, "PAVEMENT": 8, "OBSTACLES": 1})
    sign = 1.0 if left else -1.0
    delta = math.radians(deflection)
    ox, oy = offset
    p0 = (-lead, 0.0)
    pc = (0.0, 0.0)
    cx, cy = 0.0, sign * radius
    pt = (cx + radius * math.sin(delta), cy - sign * radius * math.cos(delta))
    h = sign * delta
    p3 = (pt[0] + lead * math.cos(h), pt[1] + lead * math.sin(h))
    bulge = sign * math.tan(delta / 4)

    def d(p):
        return (p[0] * scale + ox, p[1] * scale + oy)

    if version == "R12":
        pl = msp.add_polyline2d([d(p0), d(pc), d(pt), d(p3)], dxfattribs={"layer": "TWY_CL"})
        pl.vertices[1].dxf.bulge = bulge
    else:
        msp.add_lwpolyline([(*d(p0), 0, 0, 0), (*d(pc), 0, 0, bulge), (*d(pt), 0, 0, 0), (*d(p3), 0, 0, 0)],
                           format="xyseb", dxfattribs={"layer": "TWY_CL"})
    # pavement: two straight strips and the curved strip, as closed outlines
    arc_pts = [(cx + radius * math.sin(t), cy - sign * radius * math.cos(t)) for t in np.linspace(0, delta, 90)]
    cl = LineString([p0] + arc_pts + [p3])
    pave = cl.buffer(width / 2, cap_style="flat", join_style="mitre")
    ring = [d(p) for p in pave.exterior.coords[:-1]]
    if version == "R12":
        msp.add_polyline2d(ring, close=True, dxfattribs={"layer": "PAVEMENT"})
    else:
        msp.add_lwpolyline(ring, close=True, dxfattribs={"layer": "PAVEMENT"})
    doc.saveas(path)
    return path


@pytest.fixture
def turn_dxf(tmp_path):
    return make_turn_dxf(tmp_path / "turn.dxf")


def two_piece_curve(msp: Modelspace, gap: float) -> None:
    """The turn of make_turn_dxf as LINE - ARC - LINE, with ``gap`` between the arc and the exit."""
    r = 45.6
    msp.add_line((-150, 0), (0, 0), dxfattribs={"layer": "TWY_CL"})
    msp.add_arc((0, r), r, -90, 0, dxfattribs={"layer": "TWY_CL"})
    msp.add_line((r, r + gap), (r, r + 150), dxfattribs={"layer": "TWY_CL"})


def turn_ways(radius: float, deflection: float, gap: float, angle: float, mirror: bool,
              width: float = 23.0) -> list[tuple[str, Drawing, dict]]:
    """The same left turn as (name, doc, run options) triples: one polyline, LINE/ARC
    pieces with gaps, three polylines, and the one polyline inside a block placed with a
    transform (rotated by ``angle`` degrees, mirrored if asked)."""
    lead = 120.0
    d = math.radians(deflection)
    pc, centre = (0.0, 0.0), (0.0, radius)
    pt = (radius * math.sin(d), radius - radius * math.cos(d))
    p3 = (pt[0] + lead * math.cos(d), pt[1] + lead * math.sin(d))
    bulge = math.tan(d / 4)
    far = np.add(p3, 40.0 * np.array([math.cos(d), math.sin(d)]))
    arc = [(radius * math.sin(t), radius - radius * math.cos(t)) for t in np.linspace(0.0, d, 120)]
    strip = shapely.LineString([(-lead - 40.0, 0.0)] + arc + [tuple(far)]).buffer(
        width / 2, cap_style="flat", join_style="mitre")
    pave = [tuple(p) for p in strip.exterior.coords[:-1]]

    ways = []
    doc, msp = new_drawing()
    msp.add_lwpolyline([(-lead, 0, 0, 0, 0), (*pc, 0, 0, bulge), (*pt, 0, 0, 0), (*p3, 0, 0, 0)],
                       format="xyseb", dxfattribs={"layer": "TWY_CL"})
    msp.add_lwpolyline(pave, close=True, dxfattribs={"layer": "PAVEMENT"})
    both = {"directions": ("FWD", "REV"), "network": False}
    ways.append(("polyline", doc, both))

    doc, msp = new_drawing()
    msp.add_line((-lead, 0), (-gap, 0), dxfattribs={"layer": "TWY_CL"})
    msp.add_arc(centre, radius, -90, -90 + deflection, dxfattribs={"layer": "TWY_CL"})
    shift = np.array([math.cos(d), math.sin(d)]) * gap
    msp.add_line(tuple(np.add(pt, shift)), p3, dxfattribs={"layer": "TWY_CL"})
    msp.add_lwpolyline(pave, close=True, dxfattribs={"layer": "PAVEMENT"})
    ways.append(("line-arc pieces", doc, both))

    doc, msp = new_drawing()
    msp.add_lwpolyline([(-lead, 0), pc], dxfattribs={"layer": "TWY_CL"})
    msp.add_lwpolyline([(*pc, 0, 0, bulge), (*pt, 0, 0, 0)], format="xyseb", dxfattribs={"layer": "TWY_CL"})
    msp.add_lwpolyline([pt, p3], dxfattribs={"layer": "TWY_CL"})
    msp.add_lwpolyline(pave, close=True, dxfattribs={"layer": "PAVEMENT"})
    ways.append(("three polylines", doc, {"network": True}))

    doc, msp = new_drawing()
    blk = doc.blocks.new("TURN")
    blk.add_lwpolyline([(-lead, 0, 0, 0, 0), (*pc, 0, 0, bulge), (*pt, 0, 0, 0), (*p3, 0, 0, 0)],
                       format="xyseb", dxfattribs={"layer": "0"})
    blk.add_lwpolyline(pave, close=True, dxfattribs={"layer": "PAVEMENT"})
    ref = msp.add_blockref("TURN", (5000.0, -300.0), dxfattribs={"layer": "TWY_CL", "rotation": angle})
    if mirror:
        ref.dxf.xscale = -1.0
    ways.append(("block", doc, both))
    return ways


# -- straight taxiways and what stands beside them -------------------------------------------

#: The layers :func:`taxiway` declares: every role a straight-taxiway test draws on.
TAXIWAY_LAYERS = ("TWY_CL", "PAVEMENT", "OBSTACLES", "PAVEMENT_HOLES", "WALLS")
#: The A320's semi-span, m: :func:`straight_taxiway` places its building from it.
A320_SEMI_SPAN = find_aircraft("A320").wingspan / 2


def taxiway(version: str = "R2013", *, centerline: tuple[float, float] = (-150.0, 50.0),
            paved: tuple[float, float] = (-200.0, 60.0), width: float = 23.0, layer: str = "TWY_CL",
            units: int = 6, layers: Iterable[str] = TAXIWAY_LAYERS) -> tuple[Drawing, Modelspace]:
    """A straight centerline on ``layer`` along the x axis from ``centerline[0]`` to
    ``centerline[1]``, inside a PAVEMENT strip ``width`` wide from ``paved[0]`` to
    ``paved[1]``; by default 200 m of centerline in a 23 m strip. Not saved: (doc, msp)."""
    doc, msp = new_drawing(version, units=units, layers=layers)
    msp.add_lwpolyline([(centerline[0], 0), (centerline[1], 0)], dxfattribs={"layer": layer})
    y = width / 2
    msp.add_lwpolyline([(paved[0], -y), (paved[1], -y), (paved[1], y), (paved[0], y)], close=True,
                       dxfattribs={"layer": "PAVEMENT"})
    return doc, msp


def straight_taxiway(path: Path, layer: str = "TWY_CL", obstacle_at: float = A320_SEMI_SPAN + 7.3,
                     units: int = 6, obstacle_layer: str = "BUILDINGS") -> Path:
    """A 300 m straight centerline on ``layer``, 23 m of pavement, and a 10 m building
    whose near face is ``obstacle_at`` from the centerline (7.3 m from the A320's
    wingtip: short of the taxiway clearance, enough for a stand taxilane); saved."""
    doc, msp = taxiway(centerline=(0, 300), paved=(-60, 360), layer=layer, units=units, layers=())
    y = obstacle_at
    msp.add_lwpolyline([(140, y), (150, y), (150, y + 10), (140, y + 10)], close=True,
                       dxfattribs={"layer": obstacle_layer})
    doc.saveas(path)
    return path


#: The obstacle beside :func:`taxiway`: a 4 m square whose near side is 19 m left of the
#: taxiway axis (A320 half-span 17.9 m: about 1.1 m, well inside any wingtip clearance)
SQUARE = [(-60.0, 19.0), (-56.0, 19.0), (-56.0, 23.0), (-60.0, 23.0)]
#: The square's nearest point to the axis, where a point obstacle stands instead.
NEAR = (-58.0, 19.0)


def far_mast():
    """A small obstacle 300 m from the taxiway: read, never in the way."""
    return [(0, 300), (1, 300), (1, 301), (0, 301)]


def on_layer(entity, layer):
    """``entity`` moved to ``layer`` (add_wipeout ignores dxfattribs)."""
    entity.dxf.layer = layer
    return entity


def square_region(msp, layer="OBSTACLES"):
    mesh = MeshBuilder()
    mesh.add_face([(x, y, 0) for x, y in SQUARE])
    region = msp.add_region(dxfattribs={"layer": layer})
    acis.export_dxf(region, [acis.body_from_mesh(mesh)])
    return region


def square_mline(msp, layer="OBSTACLES"):
    # a multiline of the standard style (offsets 0.5 and -0.5), centred, along the square's middle
    ml = msp.add_mline([(-60, 21), (-56, 21)], dxfattribs={"layer": layer, "justification": 1})
    ml.dxf.scale_factor = 4.0
    ml.update_geometry()
    return ml


def square_mesh(msp, layer="OBSTACLES"):
    mesh = msp.add_mesh(dxfattribs={"layer": layer})
    with mesh.edit_data() as data:
        data.vertices = [(x, y, 5.0) for x, y in SQUARE] + [(x, y, 0.0) for x, y in SQUARE]
        data.faces = [(0, 1, 2, 3), (0, 1, 5, 4)]
    return mesh


def square_polyface(msp, layer="OBSTACLES"):
    pf = msp.add_polyface(dxfattribs={"layer": layer})
    pf.append_face([(x, y, 3.0) for x, y in SQUARE])
    return pf


#: The square drawn every way CAD allows, by entity kind: each adds it to a modelspace.
SQUARE_WAYS = {
    "LWPOLYLINE": lambda msp: msp.add_lwpolyline(SQUARE, close=True, dxfattribs={"layer": "OBSTACLES"}),
    "REGION": square_region,
    "MLINE": square_mline,
    "MESH": square_mesh,
    "POLYFACE": square_polyface,
    "WIPEOUT": lambda msp: on_layer(msp.add_wipeout(SQUARE), "OBSTACLES"),
    "3D POLYLINE": lambda msp: msp.add_polyline3d([(x, y, 4.0) for x, y in SQUARE], close=True,
                                                  dxfattribs={"layer": "OBSTACLES"}),
}

#: A mast at the square's nearest point, drawn as a point in every way CAD allows.
POINT_WAYS = {
    "POINT": lambda msp: msp.add_point(NEAR, dxfattribs={"layer": "OBSTACLES"}),
    "zero-length LINE": lambda msp: msp.add_line(NEAR, NEAR, dxfattribs={"layer": "OBSTACLES"}),
    "one-vertex LWPOLYLINE": lambda msp: msp.add_lwpolyline([NEAR], dxfattribs={"layer": "OBSTACLES"}),
}


def island(msp, kind):
    """An unpaved island inside :func:`taxiway`'s strip, under the left main gear, drawn
    as ``kind`` (LWPOLYLINE, WIPEOUT or REGION) on PAVEMENT_HOLES."""
    pts = [(-60, 3), (-40, 3), (-40, 9), (-60, 9)]
    layer = {"layer": "PAVEMENT_HOLES"}
    if kind == "LWPOLYLINE":
        return msp.add_lwpolyline(pts, close=True, dxfattribs=layer)
    if kind == "WIPEOUT":
        return on_layer(msp.add_wipeout(pts), "PAVEMENT_HOLES")
    mesh = MeshBuilder()
    mesh.add_face([(x, y, 0) for x, y in pts])
    region = msp.add_region(dxfattribs=layer)
    acis.export_dxf(region, [acis.body_from_mesh(mesh)])
    return region


# -- a junction of split centerlines, and routes of pieces ------------------------------------

def draw_junction(path: Path) -> OracleRoute:
    """A side taxiway with a 30 deg bend, then a 90 deg lead-in curve (its own polyline)
    ending on the interior of the main taxiway, which is drawn against the direction of
    travel; all on TWY_CL, a wide apron as pavement. Returns the chained path (bend,
    lead-in, main) as an oracle route."""
    doc, msp = new_drawing()
    # side taxiway: from (0, 300) heading -y, a 30 deg left bend (R 60), straight to the lead-in
    side = OracleRoute([("line", 100.0), ("arc", 60.0, math.radians(30)), ("line", 60.0)],
                       start=(0.0, 300.0), heading=-math.pi / 2)
    lead = OracleRoute([("arc", 50.0, math.radians(60))], start=tuple(side.end), heading=float(side.heading(
        np.array([side.length]))[0]))
    msp.add_lwpolyline(side.lwpolyline_vertices(), format="xyb", dxfattribs={"layer": "TWY_CL"})
    msp.add_lwpolyline(lead.lwpolyline_vertices(), format="xyb", dxfattribs={"layer": "TWY_CL"})
    # the main taxiway through the lead-in's end, tangent to it, drawn the other way
    end, h = np.asarray(lead.end), float(lead.heading(np.array([lead.length]))[0])
    u = np.array([math.cos(h), math.sin(h)])
    msp.add_lwpolyline([tuple(end + 300 * u), tuple(end - 300 * u)], dxfattribs={"layer": "TWY_CL"})
    msp.add_lwpolyline([(-800, -800), (800, -800), (800, 800), (-800, 800)], close=True,
                       dxfattribs={"layer": "PAVEMENT"})
    doc.saveas(path)
    chained = OracleRoute([("line", 100.0), ("arc", 60.0, math.radians(30)), ("line", 60.0),
                           ("arc", 50.0, math.radians(60)), ("line", 300.0)], start=(0.0, 300.0),
                          heading=-math.pi / 2)
    return chained


def draw_route(path: Path, pieces: list[tuple], lead: float = 80.0, tail: float = 200.0,
               width: float = 23.0) -> tuple[OracleRoute, shapely.Polygon]:
    """The oracle route ``lead`` straight, ``pieces``, ``tail`` straight on TWY_CL as one
    bulge polyline, and its band ``width`` wide (60 m longer at both ends) on PAVEMENT;
    saved. Returns (route, band)."""
    route = OracleRoute([("line", lead), *pieces, ("line", tail)])
    doc, msp = new_drawing()
    msp.add_lwpolyline(route.lwpolyline_vertices(), format="xyb", dxfattribs={"layer": "TWY_CL"})
    band = route.band(width, extend=60.0)
    msp.add_lwpolyline(list(band.exterior.coords)[:-1], close=True, dxfattribs={"layer": "PAVEMENT"})
    doc.saveas(path)
    return route, band


# -- the seed study's layout (tests/test_scenarios.py) ----------------------------------------

#: Curve radius, taxiway width and curve widening on each side of the seed study, m.
SCENARIO_RADIUS, SCENARIO_TAXIWAY, SCENARIO_WIDENING = 50.0, 15.0, 6.0


def scenario_centerline():
    """Runway centerline start -> turn-off -> link -> turn -> parallel taxiway:
    (runway points, first arc, link end, second arc, end)."""
    R = SCENARIO_RADIUS
    pts = [(-400.0, 0.0), (0.0, 0.0)]                      # on the runway, heading +x
    arc1 = [(R * math.sin(t), R - R * math.cos(t)) for t in np.linspace(0, math.pi / 2, 46)]
    link_end = (R, R + 150.0)
    c2 = (R + R, link_end[1])                               # right turn back to +x
    arc2 = [(c2[0] - R * math.cos(t), c2[1] + R * math.sin(t)) for t in np.linspace(0, math.pi / 2, 46)]
    end = (c2[0] + 400.0, c2[1] + R)
    return pts, arc1, link_end, arc2, end


def draw_scenario(path, *, runway_only=False, obstacle_on_wingtip=False, wingtip_y=None):
    """The seed study's layout: a 45 m runway, a 90-degree turn-off onto a link taxiway,
    a 90-degree turn onto a parallel taxiway, the curves widened from 30 m before them to
    90 m after them; without the taxiways if ``runway_only``; with a mast ``wingtip_y``
    left of the parallel taxiway's axis if ``obstacle_on_wingtip``. Saved."""
    R, TAXIWAY, WIDENING = SCENARIO_RADIUS, SCENARIO_TAXIWAY, SCENARIO_WIDENING
    doc, msp = new_drawing(setup=True)
    pts, arc1, link_end, arc2, end = scenario_centerline()
    # the route: exact bulge arcs (left 90, then right 90)
    b = math.tan(math.radians(90) / 4)
    msp.add_lwpolyline([(*pts[0], 0, 0, 0), (0.0, 0.0, 0, 0, b), (R, R, 0, 0, 0),
                        (*link_end, 0, 0, -b), (link_end[0] + R, link_end[1] + R, 0, 0, 0), (*end, 0, 0, 0)],
                       format="xyseb", dxfattribs={"layer": "TWY_CL"})
    runway = shapely.box(-600, -22.5, 600, 22.5)
    cl = LineString([pts[0]] + arc1 + [link_end] + arc2 + [end])
    taxi = cl.buffer(TAXIWAY / 2, cap_style="flat", join_style="round")
    # curve widening from 30 m before each curve to 90 m after it (lambda_max comes after the PT)
    s1 = 400.0 + R * math.pi / 2
    curves = shapely.union_all([shapely.ops.substring(cl, a, b).buffer(TAXIWAY / 2 + WIDENING, cap_style="flat")
                                for a, b in ((370.0, s1 + 90.0), (s1 + 120.0, s1 + 150.0 + R * math.pi / 2 + 90.0))])
    taxi = taxi.union(curves).union(shapely.box(end[0] - 1, end[1] - 40, end[0] + 60, end[1] + 40))
    pieces = [runway] if runway_only else [runway, taxi]
    for poly in pieces:
        msp.add_lwpolyline(list(poly.exterior.coords)[:-1], close=True, dxfattribs={"layer": "PAVEMENT"})
    if obstacle_on_wingtip:
        # a light mast right on the left wingtip's path along the parallel taxiway
        msp.add_circle((end[0] - 200.0, end[1] + wingtip_y), 0.3, dxfattribs={"layer": "OBSTACLES"})
    doc.saveas(path)
    return path


def nose_in_stand(folder: Path, kind: str = "misc", name: str = "s.dxf") -> Path:
    """A taxilane along y = 0, a straight lead-in north to a dead end at (0, 60) with a
    stand there (nose north, XDATA name Stand 5 and type ``kind``), a terminal 12 m
    beyond it, on a wide apron (issue 18's stand tests)."""
    doc, msp = new_drawing(layers=["TWY_CL", "PAVEMENT", "BUILDINGS", "STANDS"])
    msp.add_lwpolyline([(-300, 0), (300, 0)], dxfattribs={"layer": "TWY_CL"})
    msp.add_lwpolyline([(0, 0), (0, 60)], dxfattribs={"layer": "TWY_CL"})
    msp.add_lwpolyline([(-400, -150), (400, -150), (400, 250), (-400, 250)], close=True,
                       dxfattribs={"layer": "PAVEMENT"})
    msp.add_lwpolyline([(-60, 72), (60, 72), (60, 90), (-60, 90)], close=True, dxfattribs={"layer": "BUILDINGS"})
    p = msp.add_point((0, 60), dxfattribs={"layer": "STANDS"})
    p.set_xdata("AIRPORT_SRC", [(1000, "name=Stand 5"), (1000, "heading_true=0.0"), (1000, f"type={kind}")])
    return save(folder, doc, name)


def digitised_curve(rng: np.random.Generator, n: int, radius: float, forward: bool, heading: float = 0.0) -> list:
    """A curve of ``radius`` digitised as ``n`` chords of about a metre, with 1 cm noise,
    ending (``forward`` False) or starting at the origin, leaving it at ``heading``."""
    from dxfturn.geom.segments import Line

    ang = np.cumsum(rng.uniform(0.5, 1.5, n)) / radius
    pts = radius * np.stack([np.sin(ang), 1.0 - np.cos(ang)], axis=1) + rng.normal(0.0, 0.01, (n, 2))
    pts = np.vstack([[0.0, 0.0], pts])
    if not forward:
        pts = -pts[::-1]
    c, s = math.cos(heading), math.sin(heading)
    pts = pts @ np.array([[c, s], [-s, c]])
    return [Line(tuple(p), tuple(q)) for p, q in zip(pts[:-1], pts[1:])]


def random_chain(rng: np.random.Generator, pieces: int, length, radius, vertex: float = 0.0) -> list:
    """``pieces`` lines and arcs end to end from the origin in a random direction, each
    tangent to the one before (or at a vertex of up to 1 radian, with probability
    ``vertex``); ``length()`` and ``radius()`` draw each piece's length and arc radius."""
    from dxfturn.geom.segments import Arc, Line

    p, h, out = np.zeros(2), rng.uniform(-3.0, 3.0), []
    for _ in range(pieces):
        size = length()
        if rng.random() < 0.5:
            q = p + size * np.array([np.cos(h), np.sin(h)])
            out.append(Line(tuple(p), tuple(q)))
        else:
            r, sign = radius(), rng.choice([-1.0, 1.0])
            c = p + sign * r * np.array([-np.sin(h), np.cos(h)])
            arc = Arc(tuple(c), r, float(np.arctan2(p[1] - c[1], p[0] - c[0])), sign * size / r)
            out.append(arc)
            q, h = np.asarray(arc.end, float), float(arc.end_heading)
        p = q
        if rng.random() < vertex:
            h += rng.uniform(-1.0, 1.0)           # a vertex: the steering angle jumps
    return out
