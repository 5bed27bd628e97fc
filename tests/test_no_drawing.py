"""A run without its drawing (Options.draw False): the same results, nothing to write.

For a report or a compatibility matrix alone, what is drawn (a third or more of a
network run's time) is not built. The oracle is the run with its drawing: the report
must be the same key by key.
"""
from pathlib import Path

import pytest

import dxfturn
from dxfturn.errors import DxfturnError
from test_twins import _without

SAMPLES = Path(__file__).resolve().parents[1] / "samples"


def test_a_run_without_its_drawing_reports_the_same_and_refuses_to_write(tmp_path):
    src = SAMPLES / "junction.dxf"
    full = dxfturn.run(src, "A320")
    bare = dxfturn.run(src, "A320", draw=False)
    assert full.features and not bare.features and not bare.blocks
    assert _without(bare.report()) == _without(full.report())
    with pytest.raises(DxfturnError, match="without its drawing"):
        dxfturn.write(bare, tmp_path / "out.dxf")
    assert not (tmp_path / "out.dxf").exists()
