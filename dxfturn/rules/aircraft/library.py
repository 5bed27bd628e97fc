"""The aircraft library: finding an aircraft by name or file, listing the library, and
the aircraft a run uses.

The library is the folder of aircraft TOML files (default
:func:`dxfturn.resources.aircraft_dir`), parsed once and cached until a file changes.
:func:`aircraft_for_run` is the last gate before an analysis: it refuses an
implausible aircraft and applies the loud corrections.
"""
from __future__ import annotations

import dataclasses
import difflib
import functools
import re
from pathlib import Path

from dxfturn.errors import AircraftNotFound, DxfturnError
from dxfturn.resources import aircraft_dir
from dxfturn.rules.aircraft.estimates import DEFAULT_MAX_STEERING_ANGLE, default_source
from dxfturn.rules.aircraft.load import load_aircraft_file
from dxfturn.rules.aircraft.model import Aircraft
from dxfturn.rules.aircraft.plausibility import plausibility_problems, refusal


def _norm(text: str) -> str:
    return re.sub(r"[^0-9A-Z]", "", text.upper())


def _library_dir(library: str | Path | None) -> Path:
    if library is not None:
        return Path(library)
    return aircraft_dir()


@functools.lru_cache(maxsize=8)
def _load_library(folder: str, signature: tuple) -> tuple[Aircraft, ...]:
    # `signature` (file names and mtimes) is only the cache key: an edited file
    # invalidates the cache.
    return tuple(load_aircraft_file(Path(folder) / name) for name, _ in signature)


def library(folder: str | Path | None = None) -> tuple[Aircraft, ...]:
    """All aircraft in the library folder, parsed once and cached.

    Parameters
    ----------
    folder : path, optional
        Library folder; default ``dxfturn.resources.aircraft_dir()``.
    """
    root = _library_dir(folder)
    if not root.is_dir():
        raise DxfturnError(f"aircraft library folder {root} not found")
    files = sorted(root.glob("*.toml"))
    signature = tuple((f.name, f.stat().st_mtime_ns) for f in files)
    return _load_library(str(root.resolve()), signature)


def _keys(ac: Aircraft) -> tuple[list[str], list[str]]:
    """Strong keys (codes, file stem) and weak keys (aliases, name) of an aircraft."""
    strong = [k for k in (ac.icao_code, ac.faa_designator, Path(ac.path).stem if ac.path else None) if k]
    weak = [*ac.aliases, ac.name]
    return strong, weak


def find_aircraft(name_or_path: str | Path, library_dir: str | Path | None = None) -> Aircraft:
    """Find an aircraft by file path or by name in the library.

    Parameters
    ----------
    name_or_path : str or path
        An existing file (or anything ending in ``.toml``) is loaded. Otherwise it is
        matched, case-insensitively, against ICAO codes, FAA designators and file
        stems, then aliases and names, then the same with spaces, hyphens and other
        punctuation ignored. A generic name such as ``B747`` resolves through the
        aliases of the documented default variant (``aircraft/README.md``).
    library_dir : path, optional
        Library folder; default ``dxfturn.resources.aircraft_dir()``.

    Raises
    ------
    AircraftNotFound
        With close matches and a hint to run ``dxfturn aircraft list``.
    DxfturnError
        When a name matches several aircraft equally well.
    """
    text = str(name_or_path).strip()
    p = Path(text)
    if text.lower().endswith(".toml") or (p.exists() and p.is_file()):
        return load_aircraft_file(p)
    if not text:
        raise AircraftNotFound("no aircraft name given; run `dxfturn aircraft list` to see the library")
    lib = library(library_dir)
    up, nk = text.upper(), _norm(text)
    levels: list[list[Aircraft]] = [[], [], []]
    for ac in lib:
        strong, weak = _keys(ac)
        if any(k.upper() == up for k in strong):
            levels[0].append(ac)
        elif any(k.upper() == up for k in weak):
            levels[1].append(ac)
        elif nk and any(_norm(k) == nk for k in strong + weak):
            levels[2].append(ac)
    for found in levels:
        if len(found) == 1:
            return found[0]
        if len(found) > 1:
            names = ", ".join(f"{a.code} ({a.name})" for a in found)
            raise DxfturnError(f"aircraft name {text!r} is ambiguous: it matches {names}; use the ICAO code")
    choices: dict[str, str] = {}
    for ac in lib:
        strong, weak = _keys(ac)
        for k in strong + weak:
            choices.setdefault(k.upper(), k)
    near = difflib.get_close_matches(up, list(choices), n=6, cutoff=0.6)
    hint = f" Did you mean {', '.join(choices[n] for n in near)}?" if near else ""
    raise AircraftNotFound(
        f"no aircraft {text!r} in the library ({len(lib)} types).{hint} "
        "Run `dxfturn aircraft list` to see them, or give the path of an aircraft .toml file."
    )


def list_aircraft(
    filter: str | None = None,
    *,
    code_letter: str | None = None,
    tdg: str | None = None,
    adg: str | None = None,
    library_dir: str | Path | None = None,
) -> list[Aircraft]:
    """Aircraft in the library, optionally filtered, sorted by code.

    Parameters
    ----------
    filter : str, optional
        Case-insensitive substring of the code, FAA designator, name, manufacturer or
        an alias.
    code_letter : str, optional
        ICAO code letter by the 2018 rule (``"E"``).
    tdg, adg : str, optional
        FAA TDG (``"5"``, ``"2A"``) and ADG (``"V"``), FAA-assigned where given.
    library_dir : path, optional
        Library folder; default ``dxfturn.resources.aircraft_dir()``.
    """
    out = []
    sub = filter.strip().lower() if filter else None
    for ac in library(library_dir):
        if sub:
            hay = [ac.icao_code, ac.faa_designator, ac.name, ac.manufacturer, *ac.aliases]
            if not any(sub in h.lower() for h in hay if h):
                continue
        c = ac.classification
        if code_letter and str(c.get("icao_code_letter") or "").upper() != code_letter.strip().upper():
            continue
        if tdg and str(c.get("faa_tdg") or "").upper() != tdg.strip().upper():
            continue
        if adg and str(c.get("faa_adg") or "").upper() != adg.strip().upper():
            continue
        out.append(ac)
    return sorted(out, key=lambda a: a.code)


def aircraft_for_run(aircraft: str | Path | Aircraft) -> tuple[Aircraft, list[str]]:
    """The aircraft a run uses, through the plausibility gate, and the run's notes.

    Refused (:class:`~dxfturn.errors.DxfturnError` naming the file and how to fix it):
    every item of :func:`plausibility_problems`, because each either makes the
    analysis unsafe (a track taken for the gear width, a wing of the wrong size) or
    leaves nothing to say which value is right.

    Corrected, with a loud note in the run's warnings and report:

    - no cited maximum nose-wheel steering angle: :data:`DEFAULT_MAX_STEERING_ANGLE`
      (the loader sets it; an aircraft built in code without one gets it here);
    - a file's outline marked estimated whose half-span disagrees with a sourced
      wingspan: the loader scales the outline's y to the wingspan
      (:attr:`Aircraft.corrections`).

    Parameters
    ----------
    aircraft : str, Path or Aircraft
        A name or file for :func:`find_aircraft`, or an aircraft. Objects that are not
        :class:`Aircraft` (stand-ins in tests) pass unchanged.

    Returns
    -------
    aircraft : Aircraft
    notes : list of str
        For the run's warnings.
    """
    ac = find_aircraft(aircraft) if isinstance(aircraft, (str, Path)) else aircraft
    if not isinstance(ac, Aircraft):
        return ac, []
    problems = plausibility_problems(ac)
    if problems:
        raise refusal(ac, problems)
    if ac.max_steering_angle is None:
        ac = dataclasses.replace(ac, max_steering_angle=DEFAULT_MAX_STEERING_ANGLE,
                                 provenance={**ac.provenance, "max_steering_angle": "default"},
                                 sources={**ac.sources, "max_steering_angle": default_source("max_steering_angle")})
    notes = [f"aircraft {ac.code}: {c}" for c in ac.corrections]
    if ac.provenance.get("max_steering_angle") == "default":
        notes.append(f"aircraft {ac.code}: no cited maximum nose-wheel steering angle; the default "
                     f"{ac.max_steering_angle:g} deg is used for the steering check (give max_steering_angle "
                     "with its source in the aircraft file)")
    return ac, notes
