"""Classification by the standards' tables: ICAO code letter, FAA ADG and TDG.

Pure functions of an aircraft's dimensions (metres); each returns a
:class:`~dxfturn.rules.standards.provenance.StandardValue` whose provenance names the
table row that matched.
"""
from __future__ import annotations

from dxfturn.errors import DxfturnError
from dxfturn.rules.standards.names import ADG_GROUPS, CODE_LETTERS
from dxfturn.rules.standards.provenance import Provenance, StandardValue
from dxfturn.rules.standards.tables import in_band, matches, row_text, tables, to_ft


def _rank(letter: str) -> int:
    return CODE_LETTERS.index(letter)


def icao_code_letter(
    wingspan: float | None, omgws: float | None = None, edition: str = "2018"
) -> StandardValue:
    """ICAO aerodrome reference code letter.

    Parameters
    ----------
    wingspan : float or None
        Wingspan in metres.
    omgws : float, optional
        Outer main gear wheel span (outer tyre edge to outer tyre edge), metres. Used by
        the older rule only.
    edition : {"2018", "2013"}
        ``"2018"``: 8th edition rule, wingspan only. ``"2013"``: editions up to 2016,
        the more demanding of wingspan and OMGWS.

    Returns
    -------
    StandardValue
        ``value`` is the letter, or ``None`` when the dimensions are unknown or beyond
        code F (the provenance row then says why).
    """
    old = str(edition) in ("2013", "older", "icao-2013")
    data = tables()["icao_2013" if old else "icao_2018"]
    rows = data["code_letter"]
    notes: list[str] = []
    span_letter = None
    for row in rows:
        if wingspan is not None and in_band(wingspan, row.get("wingspan_min"), row.get("wingspan_max")):
            span_letter = row["letter"]
    letter = span_letter
    row_text = f"wingspan {wingspan:g} m -> {span_letter}" if wingspan is not None else "wingspan unknown"
    if old:
        gear_letter = None
        if omgws is not None:
            for row in rows:
                if in_band(omgws, row.get("omgws_min"), row.get("omgws_max")):
                    # D and E share the OMGWS band 9 to < 14 m: the first (D) is the
                    # letter the gear alone demands.
                    gear_letter = row["letter"]
                    break
        row_text += f"; OMGWS {omgws:g} m -> {gear_letter}" if omgws is not None else "; OMGWS unknown"
        candidates = [x for x in (span_letter, gear_letter) if x is not None]
        letter = max(candidates, key=_rank) if candidates else None
        if wingspan is None or omgws is None:
            notes.append("one of wingspan and OMGWS unknown: letter from the other alone")
    if wingspan is not None and span_letter is None and wingspan >= 80.0:
        notes.append("wingspan beyond code F (80 m)")
        letter = None
    return StandardValue(
        letter,
        "",
        Provenance(
            rule="aerodrome reference code letter",
            source=data["title"],
            edition=data["edition"],
            row=row_text,
            status=data["status"],
            citation=data["citation"],
            notes=tuple(notes),
        ),
        {"wingspan": wingspan, "omgws": omgws},
    )


def faa_adg(wingspan: float | None, tail_height: float | None = None) -> StandardValue:
    """FAA Airplane Design Group by the more demanding of wingspan and tail height.

    Parameters
    ----------
    wingspan, tail_height : float or None
        Metres. An unknown tail height leaves the group to the wingspan (noted).

    Returns
    -------
    StandardValue
        ``value`` is ``"I"``..``"VI"`` or ``None`` when out of the table.
    """
    data = tables()["faa"]["adg"]
    span_ft, tail_ft = to_ft(wingspan), to_ft(tail_height)
    by_span = by_tail = None
    for row in data["rows"]:
        if span_ft is not None and in_band(span_ft, row.get("wingspan_ft_min"), row.get("wingspan_ft_max")):
            by_span = row["group"]
        if tail_ft is not None and in_band(tail_ft, row.get("tail_height_ft_min"), row.get("tail_height_ft_max")):
            by_tail = row["group"]
    candidates = [g for g in (by_span, by_tail) if g is not None]
    group = max(candidates, key=ADG_GROUPS.index) if candidates else None
    notes = []
    if tail_height is None:
        notes.append("tail height unknown: group by wingspan only")
    if span_ft is not None and by_span is None:
        notes.append("wingspan outside the ADG table")
    return StandardValue(
        group,
        "",
        Provenance(
            rule="Airplane Design Group (ADG)",
            source="FAA AC 150/5300-13B",
            edition="13B",
            row=f"wingspan {span_ft} ft -> {by_span}; tail height {tail_ft} ft -> {by_tail}",
            status=data["status"],
            citation=data["citation"],
            notes=tuple(notes),
        ),
        {"wingspan": wingspan, "tail_height": tail_height},
    )


def faa_tdg(main_gear_width: float, cockpit_to_main_gear: float) -> StandardValue:
    """FAA Taxiway Design Group (13B groups) from MGW and CMG.

    Parameters
    ----------
    main_gear_width : float
        MGW, outer tyre edge to outer tyre edge, metres.
    cockpit_to_main_gear : float
        CMG, pilot's eye to main gear turn centre, metres.

    Returns
    -------
    StandardValue
        ``value`` is one of ``1A 1B 2A 2B 3 4 5 6``. The chart boxes are inferred
        from the FAA database ([unverified]); use the FAA-assigned TDG when there is one.
    """
    data = tables()["faa"]["tdg"]
    mgw_ft, cmg_ft = to_ft(main_gear_width), to_ft(cockpit_to_main_gear)
    for row in data["rows"]:
        if matches(row, {"mgw_ft": mgw_ft, "cmg_ft": cmg_ft}):
            text = row_text(row, {"mgw_ft": ("MGW", "ft"), "cmg_ft": ("CMG", "ft")}, f"TDG {row['group']}")
            return StandardValue(
                row["group"],
                "",
                Provenance(
                    rule="Taxiway Design Group (TDG)",
                    source="FAA AC 150/5300-13B",
                    edition="13B",
                    row=text,
                    status=data["status"],
                    citation=data["citation"],
                ),
                {"main_gear_width": main_gear_width, "cockpit_to_main_gear": cockpit_to_main_gear},
            )
    raise DxfturnError(  # pragma: no cover - the boxes cover the quadrant
        f"MGW {mgw_ft} ft / CMG {cmg_ft} ft is outside the TDG table"
    )
