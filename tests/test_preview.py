"""The preview: files and pages written, violation markers where the violations are,
legend and scale bar present and true, widths in page units."""
import json
from pathlib import Path
import re

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

import dxfturn  # noqa: E402
import ezdxf  # noqa: E402
from dxfturn.io import preview  # noqa: E402
from dxfturn.resources import templates_dir  # noqa: E402

from conftest import make_turn_dxf  # noqa: E402
from conftest import invoke  # noqa: E402


@pytest.fixture(scope="module")
def turn_result(tmp_path_factory):
    """A B744 on a 90 degree turn without fillets in the pavement: gear and wingtip
    violations, and an exact fillet proposal."""
    folder = tmp_path_factory.mktemp("preview")
    src = make_turn_dxf(folder / "turn.dxf")
    doc = __import__("ezdxf").readfile(src)
    # a building beside the outer side of the turn, inside the wingtip clearance
    doc.modelspace().add_lwpolyline([(40, -20), (60, -20), (60, -5), (40, -5)], close=True,
                                    dxfattribs={"layer": "OBSTACLES"})
    doc.saveas(src)
    return dxfturn.run(src, "B744", fillets="exact")


@pytest.fixture(scope="module")
def feet_result(tmp_path_factory):
    src = make_turn_dxf(tmp_path_factory.mktemp("feet") / "feet.dxf", units=2, scale=1 / 0.3048)
    return dxfturn.run(src, "B744", fillets="none")


def pdf_pages(path) -> int:
    return len(re.findall(rb"/Type\s*/Page\b(?!s)", path.read_bytes()))


def overview_sheet(result):
    """The overview page as render() draws it, to read its artists and transform."""
    sheet = preview.Sheet(result, preview.PAGE_SIZE)
    sheet.draw(preview.places(result))
    sheet.overview()
    sheet.fig.canvas.draw()
    return sheet


def test_places_are_numbered_worst_first(turn_result):
    every = preview.places(turn_result)
    viol = [p for p in every if p.kind == "violation"]
    assert viol and [p.number for p in every] == list(range(1, len(every) + 1))
    assert every[:len(viol)] == viol, "violations come before fillets"
    lengths = [p.rank for p in viol if p.check != "steering"]
    assert lengths == sorted(lengths, reverse=True)
    assert {p.check for p in viol} >= {"pavement", "obstacle"}
    assert any(p.kind == "fillet" and "exact fillet" in p.caption for p in every)
    for p in every:
        x0, y0, x1, y1 = p.frame
        assert x0 < p.xy[0] < x1 and y0 < p.xy[1] < y1


def test_png_overview_and_pages(turn_result, tmp_path):
    files, every = preview.render(turn_result, tmp_path / "p.png", pages=2)
    assert files == [tmp_path / "p.png", tmp_path / "p-1.png", tmp_path / "p-2.png"]
    assert files == preview.page_paths(tmp_path / "p.png", 2)
    for f in files:
        assert f.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    img = mpimg.imread(files[0])
    w, h = preview.PAGE_SIZE
    assert img.shape[:2] == (round(h * preview.DPI), round(w * preview.DPI))
    # not blank: the page holds many colours, and plenty of non-white pixels
    assert (img[..., :3].min(axis=2) < 0.9).mean() > 0.02
    # more pages than places: one page per place, no more
    files, _ = preview.render(turn_result, tmp_path / "all.png", pages=50)
    assert len(files) == 1 + len(every)
    files, _ = preview.render(turn_result, tmp_path / "none.png", pages=0)
    assert files == [tmp_path / "none.png"]


def test_svg_and_pdf(turn_result, tmp_path):
    files, _ = preview.render(turn_result, tmp_path / "p.svg", pages=1)
    assert [f.name for f in files] == ["p.svg", "p-1.svg"]
    assert b"<svg" in files[1].read_bytes()[:2000]
    files, every = preview.render(turn_result, tmp_path / "p.pdf", pages=3)
    assert files == [tmp_path / "p.pdf"]
    assert files[0].read_bytes()[:5] == b"%PDF-"
    assert pdf_pages(files[0]) == 1 + min(3, len(every))
    assert not list(tmp_path.glob(".*tmp")), "no temporary file left behind"


def test_violation_marker_is_drawn_at_the_violation(turn_result, tmp_path):
    sheet = overview_sheet(turn_result)
    every = preview.places(turn_result)
    files, _ = preview.render(turn_result, tmp_path / "p.png", pages=0)
    img = mpimg.imread(files[0])[..., :3]
    height = img.shape[0]
    red = (img[..., 0] > 0.75) & (img[..., 1] < 0.25) & (img[..., 2] < 0.25)
    ring = 7.5 * preview.DPI / 72      # the marker's radius, pixels (15 points across)
    for p in every:
        if p.kind != "violation":
            continue
        x, y = turn_result.drawing.to_drawing(p.xy)
        px, py = sheet.ax.transData.transform((x, y)) * preview.DPI / sheet.fig.dpi
        col, row = int(round(px)), int(round(height - py))
        # the ring: red on its circle in most directions around the worst point
        hits = 0
        for a in np.linspace(0, 2 * np.pi, 16, endpoint=False):
            r, c = int(round(row - ring * np.sin(a))), int(round(col + ring * np.cos(a)))
            hits += red[r - 2:r + 3, c - 2:c + 3].any()
        assert hits >= 12, (p.caption, hits)
    # and no red far from every violation (the map's top-left corner)
    pos = sheet.ax.get_position()
    r0 = int(height * (1 - pos.y1)) + 10
    c0 = int(img.shape[1] * pos.x0) + 10
    assert not red[r0:r0 + 100, c0:c0 + 100].any()
    plt.close(sheet.fig)


def test_legend_lists_what_is_drawn_once(turn_result):
    sheet = overview_sheet(turn_result)
    labels = [t.get_text() for t in sheet.legend.get_texts()]
    assert len(labels) == len(set(labels))
    for want in ("pavement (as read)", "obstacles", "outer main wheel tracks", "wingtip tracks",
                 "gear edge margin offset", "swept envelope", "exact fillet", "violation stretch",
                 "violation place (numbered)"):
        assert want in labels, want
    # methods not asked for are not in the legend
    assert "ICAO fillet" not in labels and "FAA fillet" not in labels
    assert sheet.legend.get_gid() == "legend"
    plt.close(sheet.fig)


def _bar(sheet):
    parts = [a for a in sheet.ax.patches if a.get_zorder() == 30]
    assert len(parts) == 4 and parts[0].get_gid() == "scalebar"
    return sum(p.get_width() for p in parts), parts


@pytest.mark.parametrize("name", ["turn_result", "feet_result"])
def test_scale_bar_is_a_round_length_in_drawing_units(name, request):
    result = request.getfixturevalue(name)
    sheet = overview_sheet(result)
    length, unit = sheet.scale
    assert unit == ("ft" if name == "feet_result" else "m")
    mantissa = length / 10 ** np.floor(np.log10(length))
    assert mantissa in (1.0, 2.0, 5.0)
    width, parts = _bar(sheet)
    assert width == pytest.approx(length)
    x0, x1 = sheet.ax.get_xlim()
    assert (x1 - x0) / 12.5 <= length <= (x1 - x0) / 5
    texts = [t.get_text() for t in sheet.ax.texts]
    assert f"{length:g} {unit}" in texts
    # the bar's length on the page agrees with the drawing's scale
    ends = sheet.ax.transData.transform([(parts[0].get_x(), 0), (parts[0].get_x() + length, 0)])
    page = sheet.ax.transData.transform([(x0, 0), (x1, 0)])
    assert (ends[1, 0] - ends[0, 0]) / (page[1, 0] - page[0, 0]) == pytest.approx(length / (x1 - x0))
    if name == "feet_result":
        # a feet drawing is drawn in feet: the same turn spans 1 / 0.3048 as much
        frame = preview.overview_frame(result)
        assert x1 - x0 >= (frame[2] - frame[0]) / 0.3048 - 1e-6
    plt.close(sheet.fig)


def test_inset_pages_frame_their_place(turn_result):
    sheet = overview_sheet(turn_result)
    overview = sheet.ax.get_xlim()
    for p in preview.places(turn_result)[:3]:
        sheet.inset(p)
        (x0, x1), (y0, y1) = sheet.ax.get_xlim(), sheet.ax.get_ylim()
        x, y = turn_result.drawing.to_drawing(p.xy)
        assert x0 < x < x1 and y0 < y < y1
        assert x1 - x0 < overview[1] - overview[0]
        assert sheet.caption.get_text().startswith(f"{p.number}: ")
        assert f"place {p.number}" in sheet.title.get_text()
        length, _ = sheet.scale
        assert _bar(sheet)[0] == pytest.approx(length) and length <= (x1 - x0) / 5
    plt.close(sheet.fig)


def test_widths_and_markers_grow_with_the_page(turn_result):
    small = preview.Sheet(turn_result, preview.PAGE_SIZE)
    big = preview.Sheet(turn_result, (16.54, 11.69))       # A3
    for s in (small, big):
        s.draw(preview.places(turn_result))
    k = big.k / small.k
    assert k == pytest.approx(2 ** 0.5, rel=0.01)
    lw = [c.get_linewidth()[0] for _, c in small.legend_entries]
    lw_big = [c.get_linewidth()[0] for _, c in big.legend_entries]
    assert lw_big == pytest.approx([w * k for w in lw])
    assert big.title.get_fontsize() == pytest.approx(small.title.get_fontsize() * k)
    plt.close(small.fig)
    plt.close(big.fig)


def test_report_and_terminal_list_the_preview(turn_dxf, tmp_path):
    out, pdf = tmp_path / "o.dxf", tmp_path / "o.pdf"
    res = invoke(turn_dxf, "-a", "B744", "-o", out, "--fillet", "none", "--preview", pdf, "--preview-pages", "1")
    assert res.exit_code == 0, res.output
    rep = json.loads(out.with_suffix(".json").read_text())
    entry = rep["preview"]
    assert entry["files"] == [str(pdf)] and pdf_pages(pdf) == 2
    first = entry["places"][0]
    assert first["number"] == 1 and first["page"] == f"{pdf} page 2"
    assert all(p["page"] is None for p in entry["places"][1:])
    assert f"preview: {pdf}" in res.output and first["caption"] in res.output


def test_preview_pages_needs_a_preview(turn_dxf, tmp_path):
    res = invoke(turn_dxf, "-a", "B744", "-o", tmp_path / "o.dxf", "--preview-pages", "2")
    assert res.exit_code == 2 and "--preview" in res.output
    res = invoke(turn_dxf, "-a", "B744", "--preview", tmp_path / "p.png", "--preview-pages", "-1")
    assert res.exit_code == 2


def test_scale_length():
    assert preview.scale_length(1000.0) == 200.0
    assert preview.scale_length(730.0) == 100.0
    assert preview.scale_length(49.0) == 5.0
    assert preview.scale_length(3.2) == pytest.approx(0.5)


def test_a_fleet_is_drawn_on_one_preview(turn_dxf, tmp_path):
    png = tmp_path / "fleet.png"
    res = invoke(turn_dxf, "-a", "A320,B744", "-o", tmp_path / "f.dxf", "--fillet", "none", "--preview", png,
                 "--preview-pages", "1")
    assert res.exit_code == 0, res.output
    entry = json.loads((tmp_path / "f.json").read_text())["preview"]
    assert entry["files"] == [str(png), str(tmp_path / "fleet-1.png")]
    # the places say which aircraft fails there
    captions = [p["caption"] for p in entry["places"]]
    assert any("(A320 route" in c for c in captions) and any("(B744 route" in c for c in captions)


def test_the_template_colours_violations_and_warnings(tmp_path):
    """Another violation colour, another warning colour and another linetype in the
    template: the written DXF and the preview both follow (the template rules the
    drawing)."""
    # a tight turn: the gear leaves the pavement and the steering angle passes the FAA's
    # 50 degree warning and the aircraft's limit
    src = make_turn_dxf(tmp_path / "tight.dxf", radius=15.0, deflection=120.0)
    text = (templates_dir() / "layers-default.toml").read_text(encoding="utf-8")
    mine = text.replace("color = 1\nwarning_color = 30\n", "color = 140\nwarning_color = 50\n")
    assert mine != text
    # and the wingtip tracks dashed
    mine = mine.replace('color = 6\ndescription = "wingtip tracks"',
                        'color = 6\nlinetype = "DASHED"\ndescription = "wingtip tracks"')
    assert 'linetype = "DASHED"\ndescription = "wingtip tracks"' in mine
    (tmp_path / "mine.toml").write_text(mine, encoding="utf-8")
    result = dxfturn.run(src, "B744", fillets="none", layers=str(tmp_path / "mine.toml"))
    found = {v.severity for rr in result.routes for d in rr.directions for v in d.checks.violations}
    assert found == {"violation", "warning"}
    out = tmp_path / "out.dxf"
    dxfturn.write(result, out)

    doc = ezdxf.readfile(out)
    layer = result.template.layer("violations", "B744", "FWD")[0]
    assert doc.layers.get(layer).color == 140
    drawn = [e for e in doc.modelspace() if e.dxf.layer == layer]
    by_kind = {}
    for e in drawn:
        by_kind.setdefault(e.dxftype(), set()).add(e.dxf.color)
    assert by_kind["LWPOLYLINE"] == {140, 50}       # violation and warning stretches
    assert by_kind["CIRCLE"] == {140, 50}           # their worst-point markers
    assert {e.dxf.color for e in drawn} == {140, 50}   # nothing in the old red or orange

    sheet = preview.Sheet(result, preview.PAGE_SIZE)
    sheet.draw(preview.places(result))
    handles = dict(zip([t.get_text() for t in sheet.legend.get_texts()], sheet.legend.legend_handles))
    for label, aci in (("violation stretch", 140), ("warning stretch", 50)):
        assert np.allclose(matplotlib.colors.to_rgb(handles[label].get_color()), preview.rgb(aci)), label
    assert handles["wingtip tracks"].get_linestyle() == "--"
    assert handles["outer main wheel tracks"].get_linestyle() == "-"
    plt.close(sheet.fig)


def test_the_preview_numbers_the_places_the_report_counts(tmp_path):
    """One "same place" rule (dxfturn.analysis.places): on a network where a B744 fails
    at several places, some of them shared by several movements, the preview numbers
    exactly the report's violation places (count, positions, movements) and the terminal
    says that count."""
    src = Path(__file__).parents[1] / "samples" / "network.dxf"
    png = tmp_path / "net.png"
    res = invoke(src, "-a", "B744", "-o", tmp_path / "net.dxf", "--fillet", "none", "--preview", png,
                 "--preview-pages", "0")
    assert res.exit_code == 0, res.output
    rep = json.loads((tmp_path / "net.json").read_text())
    report = rep["network"]["violation_places"]
    shown = [p for p in rep["preview"]["places"] if p["kind"] == "violation"]
    assert len(report) > 3 and any(len(p["movements"]) > 1 for p in report)
    assert len(shown) == len(report)
    assert (sorted((round(p["x"], 3), round(p["y"], 3), tuple(p["movements"])) for p in report)
            == sorted((p["x"], p["y"], tuple(p["routes"])) for p in shown))
    assert f"; {len(report)} places with violations" in res.output
