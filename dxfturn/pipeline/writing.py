"""Writing a run's result: the drawing with dxfturn's layers, the preview and the JSON
report, as one set.

Contract: :func:`write` writes all three or none, and returns the report written; it
never changes the result (the writer's own notes go into the report).
"""
from __future__ import annotations

from pathlib import Path
from typing import Callable

from dxfturn.io import preview as pv
from dxfturn.io import write as dxfwrite
from dxfturn.io.files import FileSet, write_report
from dxfturn.pipeline.result import FleetResult, Result


def write(result: Result | FleetResult, output: str | Path, report: str | Path | None = None,
          preview: str | Path | None = None, progress: Callable[[str], None] | None = None,
          preview_pages: int | None = None) -> dict:
    """Write the result: the drawing with dxfturn's layers, a preview, the JSON report,
    as one set (:class:`dxfturn.io.files.FileSet`): when one fails, none is replaced.

    Parameters
    ----------
    output : str or Path
        The output drawing (replaced atomically).
    report : str or Path, optional
        The JSON report; default beside the output with ``.json``.
    preview : str or Path, optional
        A PNG, SVG or PDF preview of the analysed routes (:func:`dxfturn.io.preview.render`).
    preview_pages : int, optional
        Inset pages of the preview, one per worst place (default
        :data:`dxfturn.io.preview.DEFAULT_PAGES`); the report's ``preview`` lists the files
        and the numbered places.

    Returns
    -------
    dict
        The report written.
    """
    say = progress or (lambda text: None)
    output = Path(output)
    report_path = Path(report) if report else output.with_suffix(".json")
    runs = result.results if isinstance(result, FleetResult) else [result]
    first = runs[0]
    say("writing the drawing")
    features = [f for r in runs for f in r.features]
    blocks = [b for r in runs for b in r.blocks]
    codes = [r.settings.aircraft_code for r in runs]
    # the drawing, the report and the preview are written as one set: all or none
    with FileSet():
        notes = dxfwrite.write_output(first.drawing, features, blocks, first.template, output,
                                      codes[0] if len(codes) == 1 else codes, first.settings.paper)
        rep = result.report(output, notes)
        if preview and first.found:
            say("rendering the preview")
            pages = pv.DEFAULT_PAGES if preview_pages is None else preview_pages
            files, places = pv.render(result, Path(preview), pages)
            rep["preview"] = pv.report_entry(files, places, pages, first.drawing)
        write_report(rep, report_path)
    return rep
