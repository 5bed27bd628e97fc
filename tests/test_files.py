"""Safe writes: the drawing, report and preview as one set, and interrupted runs'
temporary files cleaned up."""
import os
import subprocess
import sys
import time

import pytest

from dxfturn import pipeline
from dxfturn.errors import DxfturnError
from dxfturn.io.files import FileSet, STALE_AFTER, TEMP_SUFFIX, remove_stale_temporaries, replace_atomically

from conftest import make_turn_dxf


def test_a_failing_member_leaves_every_file_as_it_was(tmp_path):
    a, b = tmp_path / "a.dxf", tmp_path / "a.json"
    a.write_text("old drawing")
    b.write_text("old report")
    with pytest.raises(RuntimeError):
        with FileSet():
            replace_atomically(a, lambda tmp: open(tmp, "w").write("new drawing"))
            replace_atomically(b, lambda tmp: (_ for _ in ()).throw(RuntimeError("disk full")))
    assert a.read_text() == "old drawing" and b.read_text() == "old report"
    assert not [p for p in os.listdir(tmp_path) if p.endswith(TEMP_SUFFIX)]


def test_a_failing_preview_writes_no_new_drawing(tmp_path, monkeypatch):
    src = make_turn_dxf(tmp_path / "t.dxf")
    res = pipeline.run(src, "B744", fillets="none")
    out = tmp_path / "o.dxf"
    import dxfturn.io.preview

    def broken(*a, **k):
        raise DxfturnError("cannot render")

    monkeypatch.setattr(dxfturn.io.preview, "render", broken)
    with pytest.raises(DxfturnError):
        pipeline.write(res, out, preview=tmp_path / "o.png")
    assert not out.exists() and not out.with_suffix(".json").exists()


def test_stale_temporaries_of_dead_runs_are_removed(tmp_path):
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True,
                          text=True).stdout.strip()
    stale = tmp_path / f".o-{dead}-abc123{TEMP_SUFFIX}"
    mine = tmp_path / f".o-{os.getpid()}-def456{TEMP_SUFFIX}"
    fresh = tmp_path / f".p-{dead}-ghi789{TEMP_SUFFIX}"
    other = tmp_path / ".o-1-designer.tmp"               # not a name dxfturn makes
    for p in (stale, mine, fresh, other):
        p.write_text("x")
    old = time.time() - 2 * STALE_AFTER
    for p in (stale, mine, other):
        os.utime(p, (old, old))
    assert remove_stale_temporaries(tmp_path) == 1
    assert not stale.exists() and mine.exists() and fresh.exists() and other.exists()
