"""The cases file of the regression suite (``tests/expected/cases.toml``): the drawings,
aircraft and options whose expected results ``scripts/update_expected.py`` writes.
"""
from __future__ import annotations

import tomllib
from pathlib import Path

from dxfturn.errors import DxfturnError
from dxfturn.regress.expected import expected_from_report
from dxfturn.regress.recorded import as_tuples


def load_cases(path: str | Path, root: str | Path) -> dict:
    """A TOML file of cases, one table each: ``drawing`` (path from ``root``),
    ``aircraft`` and ``options`` (:class:`dxfturn.pipeline.Options` fields).

    Returns
    -------
    dict
        Name to ``{"drawing": Path, "aircraft": str, "options": dict}``, in file order.
    """
    try:
        data = tomllib.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, tomllib.TOMLDecodeError) as exc:
        raise DxfturnError(f"cannot read the cases {path}: {exc}") from None
    cases = {}
    for name, case in data.items():
        if not isinstance(case, dict) or not {"drawing", "aircraft"} <= set(case):
            raise DxfturnError(f"{path}: case {name!r} needs a drawing and an aircraft")
        cases[name] = {"drawing": Path(root) / case["drawing"], "aircraft": case["aircraft"],
                       "options": dict(case.get("options") or {})}
    return cases


def expected_from_case(case: dict) -> dict:
    """Run one case of :func:`load_cases` and return its expected results."""
    from dxfturn.pipeline import Options, run

    options = Options(**{k: as_tuples(v) for k, v in case["options"].items()})
    result = run(case["drawing"], case["aircraft"], options)
    return expected_from_report(result.report(), options, case["aircraft"])
