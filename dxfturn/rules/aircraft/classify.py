"""Classification of an aircraft: ICAO code letter, FAA ADG and TDG, as plain strings.

:mod:`dxfturn.rules.standards` has the same look-ups with their provenance; these give
the value alone. :func:`classification` is what the loader stores in
:attr:`~dxfturn.rules.aircraft.model.Aircraft.classification`: the values a file gives,
checked against :data:`CLASSIFICATION_VALUES`, plus the computed ones.
"""
from __future__ import annotations

from typing import Any

from dxfturn.errors import DxfturnError
from dxfturn.rules import standards

#: Values a file may give in [classification]: ICAO code letters, FAA ADGs, and the FAA
#: TDGs of AC 150/5300-13B plus 13A's group 7 (its fillet table is shipped;
#: shared/reference/standards.md); ``faa_tdg_13a`` keeps a 13A group as the FAA
#: database gives it. Anything else would be looked up in no table.
CLASSIFICATION_VALUES = {
    "icao_code_letter": standards.CODE_LETTERS,
    "icao_code_letter_2013": standards.CODE_LETTERS,
    "faa_adg": standards.ADG_GROUPS,
    "faa_tdg": (*standards.TDG_GROUPS, "7"),
    "faa_tdg_13a": ("1", "2", "3", "4", "5", "6", "7"),
}


def icao_code_letter(wingspan: float | None, omgws: float | None = None, edition: str = "2018") -> str | None:
    """ICAO code letter: ``"2018"`` by wingspan only, ``"2013"`` by the more demanding
    of wingspan and OMGWS. ``None`` when unknown or beyond code F. Metres."""
    return standards.icao_code_letter(wingspan, omgws, edition).value


def faa_adg(wingspan: float | None, tail_height: float | None = None) -> str | None:
    """FAA ADG (``"I"``..``"VI"``) by the more demanding of wingspan and tail height (m)."""
    return standards.faa_adg(wingspan, tail_height).value


def faa_tdg(main_gear_width: float, cockpit_to_main_gear: float) -> str:
    """FAA 13B TDG from MGW and CMG in metres (chart boxes [unverified])."""
    return standards.faa_tdg(main_gear_width, cockpit_to_main_gear).value


def checked_classification(given: dict, where: str) -> dict:
    """The file's [classification] with its code letters and groups checked and upper-cased."""
    cls = dict(given)
    for key, allowed in CLASSIFICATION_VALUES.items():
        if key not in cls:
            continue
        value = cls[key]
        text = str(value).strip().upper() if isinstance(value, (str, int)) and not isinstance(value, bool) else None
        if text not in allowed:
            raise DxfturnError(
                f"{where}: classification.{key} = {value!r} is not one of {', '.join(allowed)}; correct it "
                "(the FAA database or the ICAO code letter of the type) or remove the key to have it computed")
        cls[key] = text
    return cls


def classification(given: Any, where: str, wingspan: float | None, main_gear_width: float,
                   cockpit_to_main_gear: float, tail_height: float | None) -> tuple[dict, list[str]]:
    """The classification of a file's aircraft: FAA-assigned values as given, plus computed ones.

    Parameters
    ----------
    given : Any
        The file's ``[classification]`` (``{}`` when it has none).
    where : str
        Names the file in messages.
    wingspan, main_gear_width, cockpit_to_main_gear, tail_height : float or None
        Metres, as the loader settled them (estimates included).

    Returns
    -------
    classification : dict
        See :attr:`~dxfturn.rules.aircraft.model.Aircraft.classification`.
    warnings : list of str
        Where a code letter the file gives differs from the rule's.

    Raises
    ------
    DxfturnError
        When ``[classification]`` is not a table or holds a value no table knows.
    """
    if not isinstance(given, dict):
        raise DxfturnError(f"{where}: [classification] must be a table")
    T, d = main_gear_width, cockpit_to_main_gear
    warnings = []
    cls = checked_classification(given, where)
    letter = icao_code_letter(wingspan, T, "2018")
    letter_old = icao_code_letter(wingspan, T, "2013")
    for key, value in (("icao_code_letter", letter), ("icao_code_letter_2013", letter_old)):
        if key in cls and cls[key] != value:
            warnings.append(f"classification.{key} = {cls[key]!r} in the file, {value!r} by the rule")
        cls.setdefault(key, value)
    adg_c = faa_adg(wingspan, tail_height)
    tdg_c = faa_tdg(T, d)
    cls["faa_adg_computed"] = adg_c
    cls["faa_tdg_computed"] = tdg_c
    for key, value in (("faa_adg", adg_c), ("faa_tdg", tdg_c)):
        if key not in cls:
            cls[key] = value
            cls[f"{key}_source"] = "computed"
        else:
            cls.setdefault(f"{key}_source", "faa")
    cls["outer_main_gear_wheel_span"] = T
    return cls, warnings
