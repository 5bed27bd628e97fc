"""Saving and loading an expected file.

:func:`save_expected` writes JSON with sorted keys atomically, so that saving twice from
the same drawing and code gives the same bytes; :func:`load_expected` reads one back and
refuses, with what to do, a file that is missing, of another schema or damaged (its
structure by :mod:`dxfturn.regress.structure`, its options by
:mod:`dxfturn.regress.recorded`).
"""
from __future__ import annotations

import json
from pathlib import Path

from dxfturn.errors import DxfturnError
from dxfturn.io.files import replace_atomically
from dxfturn.regress.expected import SCHEMA
from dxfturn.regress.recorded import run_inputs
from dxfturn.regress.structure import Malformed, check_file


def save_expected(expected: dict, path: str | Path) -> None:
    """Write an expected file atomically (:func:`dxfturn.io.files.replace_atomically`)."""
    text = json.dumps(expected, indent=1, sort_keys=True, allow_nan=False) + "\n"
    try:
        replace_atomically(path, lambda tmp: Path(tmp).write_text(text, encoding="utf-8"))
    except DxfturnError as exc:
        raise DxfturnError(f"cannot write the expected file: {exc}") from None


def load_expected(path: str | Path) -> dict:
    """Read an expected file, checking its schema and its whole structure.

    ``results`` must hold ``units``, ``verdict`` and ``routes`` (each route its
    ``verdict``, ``violation_count``, ``violations`` and ``curves``); every section and
    known value must have its type and every number be finite; the tolerances must be
    finite, at least 0 and at most :data:`TOLERANCE_CAP` times the defaults; the
    recorded options must be ones ``run`` accepts (:data:`OPTION_KINDS`, then
    ``Options.validate``). A check cannot pass on a file that says nothing.

    Raises
    ------
    DxfturnError
        When the file is missing, not JSON, not an expected file this dxfturn reads, or
        damaged: the message names the key and says to save the file again.
    """
    path = Path(path)
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise DxfturnError(f"expected file {path} not found; write one with "
                           f"`dxfturn run IN.dxf ... --save-expected {path}`") from None
    except (OSError, UnicodeDecodeError, ValueError) as exc:
        raise DxfturnError(f"cannot read the expected file {path} ({exc}); save it again with "
                           "`dxfturn run ... --save-expected`") from None
    if not isinstance(data, dict) or "dxfturn_expected" not in data:
        raise DxfturnError(f"{path} is not an expected file of dxfturn (no \"dxfturn_expected\" key); "
                           "write one with `dxfturn run ... --save-expected`")
    if data["dxfturn_expected"] != SCHEMA:
        raise DxfturnError(f"{path} has expected-file schema {data['dxfturn_expected']!r}; this dxfturn reads "
                           f"schema {SCHEMA}: save it again with this version's `dxfturn run ... --save-expected`")
    again = f"the file is damaged or was edited by hand: save it again with `dxfturn run IN.dxf ... --save-expected {path}`"
    try:
        check_file(data)
        run_inputs(data)
    except Malformed as exc:
        raise DxfturnError(f"{path}: {exc}; {again}") from None
    except DxfturnError as exc:       # Options.validate names the option by its flag
        raise DxfturnError(f"{path}: inputs.options: {exc}; {again}") from None
    return data


def cache_dir(expect: str | Path) -> Path:
    """The store of movement results beside an expected file (:mod:`dxfturn.pipeline.cache`):
    ``E.cache`` for ``E.json``."""
    p = Path(expect)
    return p.with_name(p.stem + ".cache")


def prune(cache: str | Path, since: float) -> None:
    """Remove the store's entries that no run has used since ``since`` (a time): after a
    run that saves expected results they belong to drawings no check compares with.
    A store entry used is touched (:class:`dxfturn.pipeline.store.Store`)."""
    folder = Path(cache)
    if not folder.is_dir():
        return
    for p in folder.glob("*.pickle"):
        try:
            if p.stat().st_mtime < since - 1.0:
                p.unlink()
        except OSError:
            pass        # another run's file, or gone already: left alone
