"""Where the shipped data folders (``aircraft/``, ``templates/``) are found.

Installed, they sit inside the package as ``dxfturn/aircraft_data`` and
``dxfturn/templates_data`` (``package_dir`` in setup.cfg maps the top-level folders
there); in a source checkout they are the top-level folders beside the package. The
checkout wins when both exist, so that editing a data file in a clone takes effect
without reinstalling.
"""
from __future__ import annotations

from pathlib import Path

from dxfturn.errors import DxfturnError

_PACKAGE = Path(__file__).resolve().parent


def _data_dir(folder: str, installed: str) -> Path:
    for candidate in (_PACKAGE.parent / folder, _PACKAGE / installed):
        if candidate.is_dir():
            return candidate
    raise DxfturnError(f"dxfturn's {folder}/ data is missing; reinstall with `pip install .`")


def aircraft_dir() -> Path:
    """Folder of the aircraft library, one TOML file per type."""
    return _data_dir("aircraft", "aircraft_data")


def templates_dir() -> Path:
    """Folder of the layer templates and symbol definitions."""
    return _data_dir("templates", "templates_data")
