"""The drawing a run is sized and named for: plot scale, detail, DXF-safe names.

Everything drawn is sized for one plot scale 1:N (``--plot-scale``): text is a paper
height times N, dashes a paper length times N, and tracks are thinned to a chord
tolerance that is a paper distance times N (``--detail``). The rules behind the
numbers are in :mod:`dxfturn.present.annotation`. :class:`PlotScale` lives here, below
the presenters, because the run's settings carry it (and the aircraft's name as used in
layer and block names, :func:`safe_name`); nothing here knows of ezdxf.
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass

from dxfturn.errors import DxfturnError

#: Text height on paper (metres): ISO 3098-0's 2.5 mm.
TEXT_HEIGHT = 2.5e-3
#: Length on paper (metres) over which a linetype's pattern repeats once.
DASH_PERIOD = 6.0e-3
#: Chord tolerance on paper (metres) per ``--detail`` level.
DETAIL = {"coarse": 0.2e-3, "normal": 0.05e-3, "fine": 0.01e-3}
#: Closing radius on paper (metres) of the drawn swept envelope.
ENVELOPE_CLOSING = 1.0e-3
#: The default plot scale 1:N.
DEFAULT_PLOT_SCALE = 1000.0


@dataclass(frozen=True)
class PlotScale:
    """Sizes for a plot scale 1:``denominator`` and a detail level, in metres.

    Attributes
    ----------
    denominator : float
        N of 1:N.
    detail : str
        A key of :data:`DETAIL`.
    """

    denominator: float = DEFAULT_PLOT_SCALE
    detail: str = "normal"

    def __post_init__(self) -> None:
        if self.detail not in DETAIL:
            raise DxfturnError(f"--detail {self.detail!r}: use one of {', '.join(DETAIL)}")
        if not (math.isfinite(self.denominator) and self.denominator > 0):
            raise DxfturnError(f"--plot-scale 1:{self.denominator:g}: give a positive scale such as 1:1000")

    @property
    def text_height(self) -> float:
        """Text height in the plan (metres)."""
        return TEXT_HEIGHT * self.denominator

    @property
    def dash_period(self) -> float:
        """Length in the plan (metres) over which a dash pattern repeats."""
        return DASH_PERIOD * self.denominator

    @property
    def chord_tolerance(self) -> float:
        """Largest distance (metres) of a drawn track from the exact one."""
        return DETAIL[self.detail] * self.denominator

    @property
    def envelope_closing(self) -> float:
        """Closing radius (metres) of the drawn swept envelope: 1 mm on paper."""
        return ENVELOPE_CLOSING * self.denominator

    @property
    def thinning(self) -> float:
        """Douglas-Peucker tolerance (metres): nine tenths of the chord tolerance, the
        last tenth left to the rounding of the written coordinates."""
        return 0.9 * self.chord_tolerance

    def decimals(self, units_per_metre: float) -> int:
        """Decimals of the written coordinates in drawing units: rounding moves a point
        by at most a tenth of the chord tolerance."""
        return max(0, math.ceil(-math.log10(0.2 * self.chord_tolerance * units_per_metre)))


def safe_name(text: str) -> str:
    """Upper-case text usable in a DXF layer or block name."""
    return re.sub(r"[^A-Z0-9_\-]+", "_", text.upper()).strip("_") or "AIRCRAFT"
