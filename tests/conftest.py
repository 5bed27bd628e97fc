"""Shared test helpers: the command line through click's CliRunner, small drawings made
here, and the ../shared material (skipped when absent)."""
import math
from pathlib import Path

import ezdxf
import pytest
from click.testing import CliRunner, Result

from dxfturn.cli.main import cli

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


def make_turn_dxf(path, radius=45.6, deflection=90.0, lead=150.0, width=23.0, units=6,
                  scale=1.0, offset=(0.0, 0.0), version="R2013", left=True):
    """A straight - arc - straight centerline on TWY_CL, a plain taxiway on PAVEMENT.

    ``scale`` converts metres to drawing units (1/0.3048 for feet), ``offset`` is added
    in drawing units.
    """
    doc = ezdxf.new(version, setup=True)
    doc.header["$INSUNITS"] = units
    msp = doc.modelspace()
    for name, color in (("TWY_CL", 2), ("PAVEMENT", 8), ("OBSTACLES", 1)):
        doc.layers.add(name, color=color)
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
    from shapely.geometry import LineString
    import numpy as np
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
