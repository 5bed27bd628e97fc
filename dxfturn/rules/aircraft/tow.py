"""Towing (push-back): the tow steering limit of a type and the tug's plan outline.

A :class:`Tow` says how far the nose gear may be turned while the aircraft is towed or
pushed back (``steering_limit_deg``, with its source) and which tug moves it (kind and
dimensions, with their source). A type whose towing limit a document gives carries it
in its aircraft file as a ``[tow]`` table (read by
:mod:`~dxfturn.rules.aircraft.load` into :attr:`Aircraft.tow`); every other type gets
the defaults of ``dxfturn/rules/tow.toml``: its own nose-gear steering limit
``max_steering_angle`` as the towing limit, and the tug of its ICAO code letter.

The tug frame of :meth:`Tow.outline`: origin at the nose gear, x along the tug's axis
pointing away from the aircraft's tail (the tug is ahead of the nose), y to the left,
metres. The tug's axis turns with the nose wheel: the motion places the tug at the nose
gear at the nose-wheel angle. That is exact for a towbarless tug, whose cradle holds the
nose wheels (tug and nose wheel are one rigid body about the nose gear's vertical axis).
For a towbar it is the straight-line configuration (bar and tug in line with the nose
wheel); a towbar's two hinges let the tug stand at another angle in a turn, which this
outline does not follow.
"""
from __future__ import annotations

import functools
import math
import tomllib
import dataclasses
from collections.abc import Hashable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from dxfturn.errors import DxfturnError
from dxfturn.rules.aircraft.model import Aircraft

#: The defaults' file, in ``dxfturn/rules`` (shipped as package data like standards.toml).
DATA_FILE = Path(__file__).resolve().parent.parent / "tow.toml"

#: Tug kinds.
KINDS = ("towbarless", "towbar")

#: Range a towing steering limit can have (degrees): below 30 no stand could be left
#: by a tug; towing limits read reach 95 (A320 family), and beyond about 100 the nose
#: wheel would roll sideways into the gear bay.
STEERING_LIMIT_RANGE = (30.0, 100.0)

#: Width of a towbar as drawn (m): assumption (a towbar is a steel tube on a small
#: undercarriage, some 0.3 m wide); only its outline uses it.
TOWBAR_WIDTH = 0.3

#: Statuses of a steering limit: ``manufacturer`` (a manufacturer's document read, or a
#: copy of its text), ``secondary`` (a third party quoting one), ``unverified`` (given
#: in a file without a reading) and ``default`` (:data:`DATA_FILE`'s rule).
STEERING_LIMIT_STATUSES = ("manufacturer", "secondary", "unverified", "default")


@dataclass(frozen=True)
class Tow:
    """The towing setup of one aircraft type.

    Attributes
    ----------
    steering_limit_deg : float
        Largest nose-gear angle to the aircraft axis allowed while towing or pushing
        back, degrees.
    steering_limit_source : str
        Where it comes from (document and section as read), or ``"default: ..."``.
    steering_limit_status : str
        One of :data:`STEERING_LIMIT_STATUSES`.
    kind : str
        ``"towbarless"`` or ``"towbar"``.
    tug_length, tug_width : float
        The tug's plan rectangle, metres.
    towbar_length : float
        Nose gear to the tug's rear hitch, metres; 0 when towbarless.
    behind_nose_gear : float
        How far the tug reaches behind the nose gear (towards the tail), metres: half
        the tug's length for a towbarless tug (its cradle is in its centre), 0 with a
        towbar.
    tug_source : str
        Where the tug's dimensions come from, or ``"assumption: ..."``.
    tug_status : str
        ``"source"``, ``"assumption"`` or ``"file"`` (given in the aircraft file).
    """

    steering_limit_deg: float
    steering_limit_source: str
    steering_limit_status: str
    kind: str
    tug_length: float
    tug_width: float
    towbar_length: float
    behind_nose_gear: float
    tug_source: str
    tug_status: str

    @property
    def steering_limit_provenance(self) -> str:
        """``"default"`` for the defaults' rule, else ``"source"``."""
        return "default" if self.steering_limit_status == "default" else "source"

    def outline(self) -> np.ndarray:
        """The tug's (and towbar's) plan outline in the tug frame.

        Returns
        -------
        numpy.ndarray
            ``(k, 2)`` counter-clockwise, first point not repeated; origin at the nose
            gear, x along the tug's axis away from the aircraft's tail, y left. A
            towbarless tug is its rectangle from ``-behind_nose_gear`` to
            ``tug_length - behind_nose_gear``; a towbar tug is the bar
            (:data:`TOWBAR_WIDTH` wide) from the nose gear to ``towbar_length``, then
            the tug's rectangle ahead of it.
        """
        h = 0.5 * self.tug_width
        if self.kind == "towbarless" or self.towbar_length <= 0:
            x0, x1 = -self.behind_nose_gear, self.tug_length - self.behind_nose_gear
            pts = [(x0, -h), (x1, -h), (x1, h), (x0, h)]
        else:
            b, lb = 0.5 * min(TOWBAR_WIDTH, self.tug_width), self.towbar_length
            x1 = lb + self.tug_length
            pts = [(0.0, -b), (lb, -b), (lb, -h), (x1, -h), (x1, h), (lb, h), (lb, b), (0.0, b)]
        out = np.array(pts, dtype=float)
        out.setflags(write=False)
        return out

    def placed(self, nose_gear_x: float, angle_deg: float) -> np.ndarray:
        """The outline in the aircraft's body frame, the tug at the nose gear at an angle.

        Parameters
        ----------
        nose_gear_x : float
            Body x of the nose gear (the aircraft's ``nose_gear_to_main_gear``), metres.
        angle_deg : float
            Nose-wheel angle to the aircraft axis, degrees, positive to the left
            (counter-clockwise seen from above: the sign of kinematics.md's nose-wheel
            angle and of a left turn's curvature). The tug's axis turns with it.

        Returns
        -------
        numpy.ndarray
            ``(k, 2)`` body-frame points (origin U, x forward, y left), counter-clockwise.
        """
        a = math.radians(angle_deg)
        c, s = math.cos(a), math.sin(a)
        return self.outline() @ np.array([[c, s], [-s, c]]) + np.array([nose_gear_x, 0.0])

    def towed(self, aircraft: Aircraft) -> Aircraft:
        """The aircraft as the checks see it under tow: its steering limit the tow limit.

        One object for one aircraft and tow (remembered): what the checks derive from an
        aircraft once and remember by its identity (its parts,
        :func:`dxfturn.checks.parts.aircraft_parts`) is then derived once for all of a
        run's push-backs, not once for each (34 times for a C150 on Krakow's stands).
        """
        if not isinstance(aircraft, Hashable):      # (a test's stand-in)
            return _towed.__wrapped__(self, aircraft)
        return _towed(self, aircraft)

    def describe(self) -> str:
        """One line: the limit and the tug, each with its provenance."""
        bar = f" + towbar {self.towbar_length:g} m" if self.kind == "towbar" else (
            f", {self.behind_nose_gear:g} m of it behind the nose gear")
        return (f"tow steering limit {self.steering_limit_deg:g} deg ({self.steering_limit_source}) · "
                f"tug {self.kind} {self.tug_length:g} x {self.tug_width:g} m{bar} ({self.tug_source})")


@functools.lru_cache(maxsize=64)
def _towed(tow: Tow, aircraft: Aircraft) -> Aircraft:
    """:meth:`Tow.towed`, remembered (an Aircraft is compared by identity)."""
    return dataclasses.replace(aircraft, max_steering_angle=tow.steering_limit_deg)


def tow_problems(tow: Tow) -> list[str]:
    """What cannot be true of a towing setup; each item says how to fix it."""
    lo, hi = STEERING_LIMIT_RANGE
    out = []
    if not (math.isfinite(tow.steering_limit_deg) and lo <= tow.steering_limit_deg <= hi):
        out.append(f"tow steering limit {tow.steering_limit_deg:g} deg is outside {lo:g}-{hi:g} deg: give the "
                   "towing limit of the manufacturer's document in degrees ([tow] steering_limit_deg)")
    if not tow.steering_limit_source.strip():
        out.append("the tow steering limit has no source: give [tow] steering_limit_source")
    if tow.steering_limit_status not in STEERING_LIMIT_STATUSES:
        out.append(f"tow steering limit status {tow.steering_limit_status!r} is not one of "
                   f"{', '.join(STEERING_LIMIT_STATUSES)}")
    if tow.kind not in KINDS:
        out.append(f"tug kind {tow.kind!r} is not one of {', '.join(KINDS)}")
    for name in ("tug_length", "tug_width"):
        value = getattr(tow, name)
        if not (math.isfinite(value) and value > 0):
            out.append(f"{name} {value:g} m must be positive (metres)")
    for name in ("towbar_length", "behind_nose_gear"):
        value = getattr(tow, name)
        if not (math.isfinite(value) and value >= 0):
            out.append(f"{name} {value:g} m must be zero or positive (metres)")
    if tow.kind == "towbar" and not tow.towbar_length > 0:
        out.append("a towbar tug needs towbar_length > 0 (metres)")
    if tow.kind == "towbarless" and tow.towbar_length != 0:
        out.append("a towbarless tug has towbar_length 0")
    if math.isfinite(tow.behind_nose_gear) and tow.behind_nose_gear >= tow.tug_length:
        out.append(f"the tug reaches {tow.behind_nose_gear:g} m behind the nose gear but is only "
                   f"{tow.tug_length:g} m long: it would not be ahead of the nose")
    if not tow.tug_source.strip():
        out.append("the tug's dimensions have no source: give tug_source")
    return out


@functools.lru_cache(maxsize=None)
def defaults() -> dict[str, Any]:
    """The parsed ``tow.toml``, checked (cached; treat as read-only).

    Raises
    ------
    DxfturnError
        When the file is missing a table or a tug (kind, code letter) pair, or a tug's
        numbers fail :func:`tow_problems`.
    """
    with open(DATA_FILE, "rb") as fh:
        data = tomllib.load(fh)
    for key in ("steering_limit", "kind", "tug"):
        if key not in data:
            raise DxfturnError(f"{DATA_FILE}: table [{key}] is missing; reinstall dxfturn")
    tugs: dict[tuple[str, str], dict] = {}
    for entry in data["tug"]:
        for letter in entry["code_letters"]:
            tugs[(entry["kind"], letter)] = entry
    for kind in KINDS:
        for letter in "ABCDEF":
            if (kind, letter) not in tugs:
                raise DxfturnError(f"{DATA_FILE}: no {kind} tug for code letter {letter}; add it")
            probe = _with_tug(60.0, "probe", "default", tugs[(kind, letter)])
            problems = tow_problems(probe)
            if problems:
                raise DxfturnError(f"{DATA_FILE}: the {kind} tug for code letter {letter}: " + "; ".join(problems))
    data["tugs"] = tugs
    return data


def _with_tug(limit: float, source: str, status: str, tug: dict, tug_status: str | None = None) -> Tow:
    return Tow(
        steering_limit_deg=float(limit), steering_limit_source=source, steering_limit_status=status,
        kind=tug["kind"], tug_length=float(tug["tug_length"]), tug_width=float(tug["tug_width"]),
        towbar_length=float(tug["towbar_length"]), behind_nose_gear=float(tug["behind_nose_gear"]),
        tug_source=tug["source"], tug_status=tug_status or tug["status"],
    )


def default_kind(code_letter: str | None) -> str:
    """The tug kind of ``tow.toml`` ``[kind]`` for an ICAO code letter (towbarless when unknown)."""
    return "towbar" if code_letter in defaults()["kind"]["towbar"] else "towbarless"


def default_tug(code_letter: str | None, kind: str) -> dict:
    """The ``tow.toml`` tug entry of a kind for an ICAO code letter (C when unknown)."""
    if kind not in KINDS:
        raise DxfturnError(f"tug kind {kind!r} is not one of {', '.join(KINDS)}")
    letter = code_letter if code_letter in tuple("ABCDEF") else "C"
    return defaults()["tugs"][(kind, letter)]


def file_tow(values: dict[str, Any], code_letter: str | None) -> Tow:
    """The :class:`Tow` of an aircraft file's checked ``[tow]`` values.

    Parameters
    ----------
    values : dict
        ``steering_limit_deg``, ``steering_limit_source``, optional
        ``steering_limit_status`` (default ``"unverified"``), ``kind`` and the tug
        override ``tug_length``, ``tug_width``, ``towbar_length``,
        ``behind_nose_gear``, ``tug_source`` (all or none; the loader checks that).
    code_letter : str or None
        The aircraft's ICAO code letter, for the default tug.
    """
    kind = values.get("kind") or default_kind(code_letter)
    tug = default_tug(code_letter, kind)
    tug_status = None
    if values.get("tug_length") is not None:
        behind = values.get("behind_nose_gear")
        tug = {"kind": kind, "tug_length": values["tug_length"], "tug_width": values["tug_width"],
               "towbar_length": values.get("towbar_length") or 0.0,
               "behind_nose_gear": (0.5 * values["tug_length"] if kind == "towbarless" else 0.0)
               if behind is None else behind,
               "source": values["tug_source"]}
        tug_status = "file"
    return _with_tug(values["steering_limit_deg"], values["steering_limit_source"],
                     values.get("steering_limit_status") or "unverified", tug, tug_status)


def tow_for(aircraft: Aircraft, kind: str | None = None) -> Tow:
    """The towing setup of an aircraft: its file's ``[tow]``, else the defaults.

    Parameters
    ----------
    aircraft : Aircraft
    kind : {"towbarless", "towbar"}, optional
        Another tug kind than the file's or the default (the defaults' tug of that kind
        for the aircraft's code letter; the steering limit stays).

    Returns
    -------
    Tow
        The file's setup, or the type's own ``max_steering_angle`` as steering limit
        (provenance ``default``, :data:`DATA_FILE`'s rule) with the tug of its ICAO
        code letter (towbarless for C-F, towbar for A-B).
    """
    letter = aircraft.classification.get("icao_code_letter")
    if aircraft.tow is not None:
        base = aircraft.tow
        if kind is None or kind == base.kind:
            return base
        return _with_tug(base.steering_limit_deg, base.steering_limit_source, base.steering_limit_status,
                         default_tug(letter, kind))
    rule = defaults()["steering_limit"]
    steer = aircraft.max_steering_angle
    if steer is None:
        raise DxfturnError(f"{aircraft.code} has no max_steering_angle, so it has no default tow steering limit; "
                           "give [tow] steering_limit_deg in its aircraft file")
    how = aircraft.provenance.get("max_steering_angle", "absent")
    source = f"{rule['source']}; here {steer:g} deg ({how})"
    tow = _with_tug(steer, source, rule["status"], default_tug(letter, kind or default_kind(letter)))
    problems = tow_problems(tow)
    if problems:
        raise DxfturnError(f"{aircraft.code}: its default towing setup is not plausible: " + "; ".join(problems)
                           + "; give [tow] steering_limit_deg with its source in its aircraft file")
    return tow
