"""How results are worded: the verdict and the counts of violations.

One place for the verdict rule (:func:`verdict`, from the number of violations and
what could not be checked) and for the texts that say it, so that the summary, the
command line, the drawing's labels and the preview say the same. Numbers in text are
written by :func:`fixed`.
"""
from __future__ import annotations


def verdict(violations: int, incomplete) -> str:
    """``fail`` when anything violates, else ``incomplete`` when something could not be
    checked (a refused entity, a check without its input), else ``pass``."""
    return "fail" if violations else ("incomplete" if incomplete else "pass")


def verdict_line(report: dict) -> str:
    """The run's last line: PASS, FAIL (how many) or INCOMPLETE (why)."""
    v = report["verdict"]
    if v == "fail":
        n = len(report.get("failing_routes") or [])
        return f"VERDICT: FAIL - {n} route{'s' * (n != 1)} with violations"
    if v == "incomplete":
        reasons = report.get("incomplete_reasons") or []
        return (f"VERDICT: INCOMPLETE - not everything could be checked ({len(reasons)} reason"
                f"{'s' * (len(reasons) != 1)}): " + "; ".join(reasons[:3]) + (" ..." if len(reasons) > 3 else ""))
    return "VERDICT: PASS - no violations"


def fixed(x, nd=2):
    return "-" if x is None else f"{x:.{nd}f}"
