"""The aircraft of a run: one, several, or a fleet file.

Contract: :func:`fleet_aircraft` turns what ``run`` was given into a list of aircraft
(each named once), or raises DxfturnError saying what is wrong.
"""
from __future__ import annotations

import tomllib
from pathlib import Path
from typing import TYPE_CHECKING

from dxfturn.errors import DxfturnError
from dxfturn.rules.aircraft import Aircraft, find_aircraft

if TYPE_CHECKING:
    from collections.abc import Sequence


def fleet_aircraft(aircraft: str | Path | Aircraft | Sequence[str | Path | Aircraft]) -> list:
    """The aircraft of a run: one (an Aircraft, a code, a name or a TOML file), several
    (a list, or codes separated by commas: ``"A320,B744,A388"``), or a fleet file
    (``fleet.toml`` with ``aircraft = ["A320", "B744", ...]``)."""
    if not isinstance(aircraft, (str, Path, list, tuple)):
        return [aircraft]
    if isinstance(aircraft, (str, Path)):
        text = str(aircraft)
        if "," in text:
            items = [a.strip() for a in text.split(",") if a.strip()]
        elif Path(text).suffix.lower() == ".toml" and Path(text).is_file() and _is_fleet_file(Path(text)):
            items = _fleet_file(Path(text))
        else:
            items = [text]
    else:
        items = list(aircraft)
    if not items:
        raise DxfturnError("no aircraft given: name one (--aircraft B744) or several (--aircraft A320,B744)")
    out = [a if isinstance(a, Aircraft) else find_aircraft(a) for a in items]
    codes = [a.code for a in out]
    dup = sorted({c for c in codes if codes.count(c) > 1})
    if dup:
        raise DxfturnError(f"aircraft {', '.join(dup)} given twice: name each aircraft of a fleet once")
    return out


def _is_fleet_file(path: Path) -> bool:
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError):
        return False
    return isinstance(data.get("aircraft"), list)


def _fleet_file(path: Path) -> list:
    """The aircraft a fleet file lists; relative TOML paths are relative to the file."""
    data = tomllib.loads(path.read_text(encoding="utf-8"))
    unknown = sorted(set(data) - {"aircraft", "name", "description"})
    if unknown:
        raise DxfturnError(f"fleet file {path}: unknown key(s) {', '.join(unknown)}; a fleet file holds "
                           "`aircraft = [...]` (and optionally `name`, `description`)")
    items = []
    for a in data["aircraft"]:
        if not isinstance(a, str):
            raise DxfturnError(f"fleet file {path}: each entry of `aircraft` is a code, name or TOML file "
                               f"(a string), not {a!r}")
        p = path.parent / a
        items.append(str(p) if a.lower().endswith(".toml") and p.is_file() else a)
    return items
