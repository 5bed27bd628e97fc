"""Where the shipped data folders (``aircraft/``, ``templates/``) are found.

Installed, they are package data (``dxfturn.aircraft_data``, ``dxfturn.templates_data``,
see ``setup.cfg``); in a source checkout they are the top-level folders beside the
package. The checkout wins when both exist so that editing a data file in a clone
takes effect without reinstalling.
"""
from __future__ import annotations

from importlib import resources
from pathlib import Path

_CHECKOUT = Path(__file__).resolve().parent.parent


def _data_dir(folder: str, package: str) -> Path:
    local = _CHECKOUT / folder
    if local.is_dir():
        return local
    try:
        return Path(str(resources.files(package)))
    except ModuleNotFoundError:  # pragma: no cover - broken install
        raise FileNotFoundError(
            f"dxfturn's {folder}/ data is missing; reinstall with `pip install .`"
        ) from None


def aircraft_dir() -> Path:
    """Folder of the aircraft library, one TOML file per type."""
    return _data_dir("aircraft", "dxfturn.aircraft_data")


def templates_dir() -> Path:
    """Folder of the layer templates and symbol definitions."""
    return _data_dir("templates", "dxfturn.templates_data")
