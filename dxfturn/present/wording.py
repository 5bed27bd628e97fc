"""How results are worded: the verdict, the counts of violations, numbers in text.

One place for the verdict rule and for the texts that say it, so that the report,
the summary, the command line, the drawing's labels and the preview say the same:

- :func:`verdict` turns the number of violations and what could not be checked into
  ``pass``, ``fail`` or ``incomplete`` (the rule itself is
  :func:`dxfturn.rules.criteria.verdict`; it is re-exported here so that presenters
  need one import); :func:`verdict_word` is how a table shows it (``PASS``);
- :func:`counted` is "N thing(s)" with the plural unless one, :func:`violations_text`
  "no violations" / "1 violation" / "N violations", :func:`violations_total` the
  verdict table's total (always plural: "1 violations", as it has always read);
- :func:`verdict_line` is the last line of every summary;
- :func:`proof_word` is a fillet proof's outcome (``verified``, ``SHORT``, ``not proved``);
- :func:`fixed` writes a number with a fixed number of decimals, ``-`` for None.

The texts are kept byte for byte as they were (reports and summaries are compared
before and after every change), quirks included.
"""
from __future__ import annotations

from dxfturn.rules.criteria import verdict

__all__ = ["counted", "fixed", "proof_word", "verdict", "verdict_line", "verdict_word", "violations_text",
           "violations_total"]

#: A fillet proof's outcome, by its ``verified`` (True, False, None: not proved).
_PROOF_WORDS = {True: "verified", False: "SHORT", None: "not proved"}


def counted(n: int, noun: str) -> str:
    """``n`` and ``noun``, in the plural unless ``n`` is one: "1 route", "0 routes"."""
    return f"{n} {noun}{'s' * (n != 1)}"


def violations_text(n: int) -> str:
    """How many violations, in words: "no violations", "1 violation", "3 violations"."""
    return "no violations" if not n else counted(n, "violation")


def violations_total(n: int) -> str:
    """The verdict table's total of violations: "N violations", plural even for one
    (kept as it has always read: summaries are compared byte for byte)."""
    return f"{n} violations"


def verdict_word(v: str) -> str:
    """A verdict as a summary's tables show it: ``PASS``, ``FAIL``, ``INCOMPLETE``."""
    return v.upper()


def proof_word(verified: bool | None) -> str:
    """A fillet proof's outcome: ``verified``, ``SHORT`` or ``not proved`` (None)."""
    return _PROOF_WORDS[verified]


def verdict_line(report: dict) -> str:
    """The run's last line: PASS, FAIL (how many) or INCOMPLETE (why)."""
    v = report["verdict"]
    if v == "fail":
        n = len(report.get("failing_routes") or [])
        return f"VERDICT: FAIL - {counted(n, 'route')} with violations"
    if v == "incomplete":
        reasons = report.get("incomplete_reasons") or []
        return (f"VERDICT: INCOMPLETE - not everything could be checked ({counted(len(reasons), 'reason')}): "
                + "; ".join(reasons[:3]) + (" ..." if len(reasons) > 3 else ""))
    return f"VERDICT: PASS - {violations_text(0)}"


def fixed(x: float | None, nd: int = 2) -> str:
    """A number with ``nd`` decimals, ``-`` for None."""
    return "-" if x is None else f"{x:.{nd}f}"
