"""Issue 21, the static preview at scale: clusters beyond about 30 places, inset pages with
only the movements causing their place, leaders unlike violation stretches and on their
own layer, the legend inside its frame."""
import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import ezdxf  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

import dxfturn  # noqa: E402
from dxfturn.io import preview  # noqa: E402
from dxfturn.io.preview import focus, sheet as sheet_module  # noqa: E402
from dxfturn.io.templates import load_template  # noqa: E402
from dxfturn.resources import templates_dir  # noqa: E402

from conftest import invoke  # noqa: E402

NETWORK = Path(__file__).parents[1] / "samples" / "network.dxf"


@pytest.fixture(scope="module")
def net_result():
    """A B744 on the sample network: several places, each caused by a few of its movements."""
    return dxfturn.run(NETWORK, "B744", fillets="none")


def _sheet(result):
    s = preview.Sheet(result, preview.PAGE_SIZE)
    every = preview.places(result)
    s.draw(every)
    return s, every


def test_clusters_group_places_within_a_distance_of_their_seed():
    """Seeded, not chained: a row of points 0.6 radius apart does not make one cluster."""
    row = np.array([[0.0, 0.0], [6.0, 0.0], [12.0, 0.0], [18.0, 0.0], [100.0, 0.0]])
    assert focus.clusters(row, 10.0) == [[0, 1], [2, 3], [4]]
    assert focus.clusters(row[:0], 10.0) == []


def test_overview_numbers_clusters_beyond_the_limit(net_result, monkeypatch):
    """Beyond CLUSTER_ABOVE places the overview labels clusters ("C1: 4 places"), each
    place in one, the counts summing to the places; within the limit, the places."""
    s, every = _sheet(net_result)
    try:
        s.overview()
        assert len(every) <= focus.CLUSTER_ABOVE and not s.cluster_art
        assert all(t.get_visible() for _, t in s.numbers)
        monkeypatch.setattr(sheet_module, "CLUSTER_ABOVE", 3)
        s.overview()
        labels = [a.get_text() for a in s.cluster_art]
        assert labels and all(t.startswith(f"C{n}: ") for n, t in enumerate(labels, 1))
        counts = [int(t.split(": ")[1].split()[0]) for t in labels]
        assert sum(counts) == len(every) and len(labels) < len(every)
        assert not any(t.get_visible() for _, t in s.numbers)
        assert all(p.cluster for p in every) and "clusters" in s.caption.get_text()
        # one place count: the caption's violation places are the title's places
        viol = sum(1 for p in every if p.kind == "violation")
        fillets = len(every) - viol
        caption = " ".join(s.caption.get_text().split())
        assert caption.startswith(f"Overview. {viol} violation place{'s' * (viol != 1)}")
        assert (f"{fillets} curve" in caption) == bool(fillets)
        if viol:
            assert f"at {viol} place{'s' * (viol != 1)}" in s.title.get_text()
        # cluster 1 holds place 1 (the most severe)
        assert every[0].cluster == 1
        # an inset page shows the places' own numbers again
        s.inset(every[0])
        assert not s.cluster_art and all(t.get_visible() for _, t in s.numbers)
    finally:
        plt.close(s.fig)


def test_inset_pages_draw_only_the_movements_causing_the_place(net_result):
    s, every = _sheet(net_result)
    try:
        place = next(p for p in every if p.kind == "violation")
        s.inset(place)
        assert s.movement_art and not any(a.get_visible() for a in s.movement_art)
        causing = focus.causing_directions(place, s.runs)
        ids = {(rr.route.id, dr.direction) for _, rr, dr in causing}
        assert ids and len(ids) < sum(len(rr.directions) for rr in net_result.routes)
        moves = set(place.found.movements)
        assert {rid if d == "FWD" else f"{rid}-REV" for rid, d in ids} == moves
        drawn = sum(len(a.get_segments()) for a in s.inset_art)
        expected = sum(len(focus.movement_lines(*c)) for c in causing)
        assert drawn == expected
        assert "only the" in s.caption.get_text()
        # the overview shows every movement again
        s.overview()
        assert all(a.get_visible() for a in s.movement_art) and not s.inset_art
    finally:
        plt.close(s.fig)


def test_the_legend_stays_inside_its_frame(net_result):
    """Measured on the rendered figure: the legend's box lies in the strip right of the
    map, and every text of it inside the legend's own frame."""
    s, _ = _sheet(net_result)
    try:
        s.overview()
        s.fig.canvas.draw()
        r = s.fig.canvas.get_renderer()
        x0, y0, x1, y1 = s.panel()
        strip = s.fig.transFigure.transform([[x0, y0], [x1, y1]])
        box = s.legend.get_window_extent(r)
        assert strip[0][0] - 1 <= box.x0 and box.x1 <= strip[1][0] + 1
        assert strip[0][1] - 1 <= box.y0 and box.y1 <= strip[1][1] + 1
        frame = s.legend.get_frame().get_window_extent(r)
        assert s.legend.get_frame_on()
        for t in s.legend.get_texts() + [s.legend.get_title()]:
            e = t.get_window_extent(r)
            assert frame.x0 - 1 <= e.x0 and e.x1 <= frame.x1 + 1 and frame.y0 - 1 <= e.y0 and e.y1 <= frame.y1 + 1
        assert box.x1 <= s.fig.bbox.x1
    finally:
        plt.close(s.fig)


def test_leaders_have_their_own_layer_thin_dashed_and_grey(tmp_path, net_result):
    """In both templates; in the drawing, every label's leader on it (colour BYLAYER, the
    template's); in the preview, thinner than a violation stretch, dashed, not red."""
    for name in ("layers-default.toml", "layers-ncs.toml"):
        assert "[layers.leaders]" in (templates_dir() / name).read_text()
    for t in ("default", "ncs"):
        lead, viol = load_template(t).layers["leaders"], load_template(t).layers["violations"]
        assert lead.linetype == "DASHED" and lead.color != viol.color and 0 < lead.lineweight < viol.lineweight
    out = tmp_path / "net.dxf"
    res = invoke(NETWORK, "-a", "B744", "-o", out, "--fillet", "none", "--preview", tmp_path / "p.png",
                 "--preview-pages", "0")
    assert res.exit_code == 0, res.output
    doc = ezdxf.readfile(out)
    leader_layers = [ly for ly in doc.layers if ly.dxf.name.endswith("-LEADERS")]
    assert leader_layers and all(ly.dxf.color == 8 and ly.dxf.linetype == "DASHED" for ly in leader_layers)
    names = {ly.dxf.name for ly in leader_layers}
    leaders = [e for e in doc.modelspace().query("LWPOLYLINE") if e.dxf.layer in names]
    assert leaders and all(len(e) == 2 and e.dxf.color == 256 for e in leaders)
    # no two-point polyline in a pass colour on a violations layer: the verdicts' leaders moved
    assert not [e for e in doc.modelspace().query("LWPOLYLINE")
                if "VIOLATIONS" in e.dxf.layer and len(e) == 2 and e.dxf.color == 3]
    rep = json.loads(out.with_suffix(".json").read_text())
    assert rep["violation_places"]
    s, _ = _sheet(net_result)
    try:
        lead = next(a for lbl, a in s.legend_entries if lbl == "leader to a label (in the drawing)")
        viol = next(a for lbl, a in s.legend_entries if lbl == "violation stretch")
        assert lead.get_linewidth()[0] < viol.get_linewidth()[0]
        assert lead.get_linestyle()[0][1] is not None                 # dashed
        assert tuple(lead.get_color()[0][:3]) != tuple(viol.get_color()[0][:3])
    finally:
        plt.close(s.fig)
