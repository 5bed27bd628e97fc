"""``dxfturn fillet``: the fillet figures of a textbook turn, without a drawing.

The calculator of :func:`dxfturn.fillets.fillet.calculate`, printed as a table or as
JSON. Its options share the registry's definitions where they mean what ``run``'s mean,
in the calculator's own words and units.
"""
from __future__ import annotations

import json
import math
from typing import Any

import click
import numpy as np

from dxfturn.cli.helpers import fail
from dxfturn.cli.options import option, options
from dxfturn.fillets.calculator import calculate
from dxfturn.fillets.proposal import METHODS
from dxfturn.fillets.handbook import DEFAULT_M1
from dxfturn.present.calculator import calculator_entry, calculator_table
from dxfturn.rules.aircraft import find_aircraft
from dxfturn.rules.standards import default_standard
from dxfturn.units import parse_units

#: The units the calculator takes and answers in.
CALCULATOR_UNITS = ("m", "ft")


@click.command("fillet")
@option("aircraft_name", required=True, help="Aircraft code, name or TOML file.")
@click.option("--angle", type=float, required=True, help="Change of direction of the turn, degrees.")
@click.option("--radius", type=float, required=True, help="Centerline radius R.")
@click.option("--width", type=float, required=True, help="Taxiway width X.")
@option("margin", help="Gear edge margin M (default from --standard).")
@click.option("--method", type=click.Choice((*METHODS, "all")), default="all", show_default=True)
@options("guide", "standard", "m1", guide={"help": None},
         standard={"help": "Rule for the default margin (default: faa with --units ft, else icao)."},
         m1={"help": "Reduced margin of the composite fillet, in --units (default 1.5 m)."})
@click.option("--right", is_flag=True, help="A right turn (default left; the figures are the mirror image).")
@option("two_way", help="The taxiway is used both ways (the exact fillet serves both).")
@click.option("--units", type=click.Choice(CALCULATOR_UNITS), default="m", show_default=True,
              help="Units of --radius, --width, --margin and --m1, and of the results (angles in degrees).")
@click.option("--json", "as_json", is_flag=True, help="Print a JSON object instead of a table.")
def fillet_cmd(aircraft_name: str, angle: float, radius: float, width: float, margin: float | None, method: str,
               guide: str, standard: str | None, m1: float | None, right: bool, two_way: bool, units: str,
               as_json: bool) -> None:
    """Fillet figures for a textbook turn, without a drawing.

    ICAO arc-and-tangent (lambda_max, r, lambda_allowed, beta_max, beta_residual, F, l),
    the ICAO composite variant, the FAA analytic method (A_max, B_max, F, L), the 13A TDG
    table row, and the exact fillet; each proposal proved by re-sweeping the aircraft.
    """
    if not all(math.isfinite(v) for v in (angle, radius, width)):
        fail("--angle, --radius and --width must be finite numbers")
    if angle < 2 or angle > 360 or radius <= 0 or width <= 0:
        fail("--angle must be in [2, 360] degrees (smaller changes of direction are not curves) "
             "and --radius, --width positive")
    for name, value in (("--margin", margin), ("--m1", m1)):
        if value is not None and not (math.isfinite(value) and value > 0):
            fail(f"{name} must be a positive number")
    standard, _ = default_standard(standard, units)
    ac = find_aircraft(aircraft_name)
    if m1 is None:
        m1 = DEFAULT_M1 / parse_units(units).metres   # 1.5 m, given in --units
    res = calculator_entry(calculate(ac, angle, radius, width, margin=margin, method=method, guide=guide,
                                     standard=standard, m1=m1, left=not right, units=units,
                                     both_directions=two_way))
    if as_json:
        click.echo(json.dumps(res, indent=2, default=_json_default, allow_nan=False))
    else:
        click.echo(calculator_table(res))


def _json_default(obj: Any) -> Any:
    """numpy scalars and arrays as JSON numbers and lists."""
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    raise TypeError(f"not JSON serialisable: {type(obj).__name__}")
