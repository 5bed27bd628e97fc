"""Writing a run's result: the drawing with dxfturn's layers, the preview and the JSON
report, as one set.

Contract: :func:`write` writes all three or none, and returns the report written; it
never changes the result (the writer's own notes go into the report). Before anything is
written, :func:`check_outputs` refuses a set in which two files are one (the report over
a preview page), a file that may not be replaced (read-only, a device, a page or backup
dxfturn did not make, a link at the backup); :class:`~dxfturn.io.files.OutputLock` keeps
a second run off the same files while the set is written.
"""
from __future__ import annotations

import os
import shutil
from pathlib import Path
from typing import Callable

from dxfturn.errors import DxfturnError
from dxfturn.io import html as view
from dxfturn.io import preview as pv
from dxfturn.io import write as dxfwrite
from dxfturn.io.files import FileSet, OutputLock, check_distinct, check_target, replace_atomically, write_report
from dxfturn.io.marks import backup_is_ours, report_is_ours
from dxfturn.pipeline.result import FleetResult, Result

#: ``--in-place`` keeps the drawing's previous version as ``IN.dxf.dxfturn-backup``.
BACKUP_SUFFIX = ".dxfturn-backup"


def backup_path(drawing: str | Path) -> Path:
    """Where ``--in-place`` keeps the previous version of ``drawing``."""
    drawing = Path(drawing)
    return drawing.with_name(drawing.name + BACKUP_SUFFIX)


def planned_outputs(output: Path, report: Path, preview: Path | None = None, pages: int | None = None,
                    backup: Path | None = None, html: Path | None = None) -> list[tuple[str, Path]]:
    """Every file a run may write, with what it is: the drawing, the report, the preview
    and each of its ``pages`` inset pages (:func:`dxfturn.io.preview.page_paths`), the
    backup, the interactive view (``--html``)."""
    files = [("the output drawing", Path(output)), ("the report", Path(report))]
    if html is not None:
        files.append(("the view", Path(html)))
    if preview is not None:
        overview, *inset = pv.page_paths(preview, pv.most_pages(pv.DEFAULT_PAGES if pages is None else pages))
        files.append(("the preview", overview))
        files += [(f"preview page {i}", p) for i, p in enumerate(inset, 1)]
    if backup is not None:
        files.append(("the backup", Path(backup)))
    return files


def check_outputs(output: str | Path, report: str | Path, preview: str | Path | None = None,
                  pages: int | None = None, backup: str | Path | None = None, report_named: bool = True,
                  html: str | Path | None = None) -> None:
    """Refuse an output set that cannot be written safely, before anything is written.

    Two of its files (:func:`planned_outputs`) must not be one file; none may be a
    read-only file, a device or a folder; a preview page may replace only a page dxfturn
    made (:func:`dxfturn.io.preview.check_pages`); the backup may not be a link, nor
    replace a file dxfturn did not make (:func:`dxfturn.io.marks.backup_is_ours`); a
    report nobody named (``report_named`` False: the default beside the drawing) may
    replace only a dxfturn report (:func:`dxfturn.io.marks.report_is_ours`); the view
    (``html``) must be named ``.html`` or ``.htm``.

    Raises
    ------
    DxfturnError
        Saying which file and what to do.
    """
    files = planned_outputs(Path(output), Path(report), None if preview is None else Path(preview), pages,
                            None if backup is None else Path(backup), None if html is None else Path(html))
    if html is not None and Path(html).suffix.lower() not in view.SUFFIXES:
        raise DxfturnError(f"--html {html}: the view is one HTML page; give a file name ending in .html")
    check_distinct(files)
    for role, path in files:
        if not role.startswith("preview page"):
            check_target(path, links=role != "the backup")
    if preview is not None:
        pv.check_pages(preview, pv.most_pages(pv.DEFAULT_PAGES if pages is None else pages))
    if not report_named and os.path.lexists(report) and not report_is_ours(report):
        raise DxfturnError(f"{report} is not a dxfturn report, and the report would replace it: name the "
                           "report with --report, or move that file away")
    if backup is not None and os.path.lexists(backup) and not backup_is_ours(backup, output, report):
        raise DxfturnError(f"{backup} was not made by dxfturn (the report {report} does not name it as the "
                           "drawing's previous version): move it away, or delete it if it is not needed, "
                           "and run again")


def write(result: Result | FleetResult, output: str | Path, report: str | Path | None = None,
          preview: str | Path | None = None, progress: Callable[[str], None] | None = None,
          preview_pages: int | None = None, backup: str | Path | None = None,
          html: str | Path | None = None) -> dict:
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
    backup : str or Path, optional
        Keep the file now at ``output`` under this name first (``--in-place``:
        :func:`backup_path`), written like the others and never through a link.
    html : str or Path, optional
        The interactive view, one self-contained HTML page (:func:`dxfturn.io.html.write_view`);
        the report's ``view`` names it.

    Returns
    -------
    dict
        The report written.

    Raises
    ------
    DxfturnError
        When the set cannot be written (:func:`check_outputs`), or another run is writing
        one of its files (:class:`dxfturn.io.files.OutputLock`).
    """
    say = progress or (lambda text: None)
    output = Path(output)
    report_path = Path(report) if report else output.with_suffix(".json")
    runs = result.results if isinstance(result, FleetResult) else [result]
    first = runs[0]
    if not all(r.drawn for r in runs):
        raise DxfturnError("this result was made without its drawing (draw=False): run it again with "
                           "draw=True to write the drawing, a preview or a view")
    preview = Path(preview) if preview and first.found else None
    html = Path(html) if html and first.found else None
    pages = pv.DEFAULT_PAGES if preview_pages is None else preview_pages
    say("writing the drawing")
    features = [f for r in runs for f in r.features]
    blocks = [b for r in runs for b in r.blocks]
    codes = [r.settings.aircraft_code for r in runs]
    # the drawing, the report and the preview are written as one set, by one run at a time
    with OutputLock(output, report_path, preview, html):
        check_outputs(output, report_path, preview, pages, backup, report_named=report is not None, html=html)
        with FileSet():
            if backup is not None and output.exists():
                # staged first, so renamed into place before the drawing it keeps is replaced
                replace_atomically(backup, lambda tmp: shutil.copy2(output, tmp), links=False,
                                   mode=os.stat(output).st_mode & 0o777)
            notes = dxfwrite.write_output(first.drawing, features, blocks, first.template, output,
                                          codes[0] if len(codes) == 1 else codes, first.settings.paper)
            rep = result.report(output, notes)
            if preview is not None:
                say("rendering the preview")
                files, places = pv.render(result, preview, pages)
                rep["preview"] = pv.report_entry(files, places, pages, first.drawing)
                _say_kept_pages(rep, preview, pages)
            if html is not None:
                say("writing the view")
                rep["view"] = {"file": str(html)}
                view.write_view(result, rep, html)
            write_report(rep, report_path)
    return rep


def _say_kept_pages(rep: dict, preview: Path, pages: int) -> None:
    """Name, in the report's ``preview.kept`` and its warnings, the files beside the
    preview named like its pages that dxfturn did not make and so left as they are."""
    kept = pv.kept_pages(preview, pages)
    if kept:
        rep["preview"]["kept"] = [str(p) for p in kept]
        rep.setdefault("warnings", []).append(
            f"{len(kept)} file{'s' * (len(kept) != 1)} beside the preview named like its pages "
            f"({', '.join(p.name for p in kept[:3])}{' ...' if len(kept) > 3 else ''}) not made by dxfturn: "
            "kept as they are; they are not pages of this run")
