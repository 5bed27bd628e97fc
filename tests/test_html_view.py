"""The interactive view (``--html``) in a real headless browser: Debian's chromium driven
through the system chromedriver (selenium; no driver is downloaded at run time).

The page loads with no console error, lists the report's places, zooms to a place when
one is clicked, shows a movement on demand and animates the aircraft, draws a side
profile of an overflight, and fetches nothing: no request leaves the file. Without a
browser the browser tests skip, saying why; the file's own checks run everywhere.
"""
import json
import math
import os
import re
import shutil
import time
from pathlib import Path

import ezdxf
import pytest

import dxfturn
from dxfturn.io import html as view
from dxfturn.io.html.page import is_view

from conftest import SHARED, draw_junction, invoke, make_turn_dxf

CHROMIUM = next((p for p in ("/usr/bin/chromium", "/usr/bin/chromium-browser", shutil.which("chromium") or "")
                 if p and os.path.exists(p)), None)
CHROMEDRIVER = "/usr/bin/chromedriver"



def waiting(fn, timeout=20.0):
    """``fn()`` polled every 0.1 s until it is truthy or ``timeout`` s have passed: the
    view redraws as the browser gets time, which a loaded machine gives late."""
    end = time.monotonic() + timeout
    while True:
        got = fn()
        if got or time.monotonic() > end:
            return got
        time.sleep(0.1)

def _no_browser() -> str | None:
    """Why the browser tests cannot run here, or None when they can."""
    try:
        import selenium  # noqa: F401
    except ImportError:
        return "selenium is not installed (pip install '.[test]')"
    if CHROMIUM is None:
        return "no chromium found (apt-get install chromium chromium-driver; .ci/run installs them)"
    if not os.path.exists(CHROMEDRIVER):
        return f"no chromedriver at {CHROMEDRIVER} (apt-get install chromium-driver)"
    return None


needs_browser = pytest.mark.skipif(_no_browser() is not None, reason=_no_browser() or "")


@pytest.fixture(scope="module")
def browser():
    """One headless chromium for the module, with its console and network logged."""
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    opts = webdriver.ChromeOptions()
    for arg in ("--headless=new", "--no-sandbox", "--disable-dev-shm-usage", "--window-size=1400,900",
                # WebGL without a GPU: the software rasteriser chromium ships
                "--use-angle=swiftshader", "--enable-unsafe-swiftshader"):
        opts.add_argument(arg)
    opts.binary_location = CHROMIUM
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL", "performance": "ALL"})
    try:
        driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=opts)
    except Exception as exc:  # noqa: BLE001 - a browser that will not start is a skip, said
        pytest.skip(f"chromium did not start: {exc}")
    yield driver
    driver.quit()


def open_view(driver, path: Path) -> dict:
    """Load the page and wait for the view to be drawn; the logs so far are emptied."""
    driver.get(path.resolve().as_uri())
    for _ in range(300):
        if driver.execute_script("return !!(window.dxfturnView && window.dxfturnView.ready)"):
            break
        time.sleep(0.05)
    else:
        pytest.fail(f"the view never became ready; console: {driver.get_log('browser')}")
    return driver.execute_script("return window.dxfturnView.data")


def console_errors(driver) -> list:
    return [e for e in driver.get_log("browser") if e["level"] == "SEVERE"]


def requests(driver) -> list[str]:
    """Every URL the page asked for (the network log since the last call)."""
    out = []
    for entry in driver.get_log("performance"):
        msg = json.loads(entry["message"])["message"]
        if msg["method"] == "Network.requestWillBeSent":
            out.append(msg["params"]["request"]["url"])
    return out


def ranges(driver) -> tuple:
    return tuple(driver.execute_script("const l = window.dxfturnView.gd._fullLayout; "
                                       "return [l.xaxis.range, l.yaxis.range]"))


@pytest.fixture(scope="module")
def network_view(tmp_path_factory):
    """A small network (a bend and a lead-in onto a main taxiway) with a building inside
    the wingtip clearance of the lead-in: network violation places. (view, report)"""
    folder = tmp_path_factory.mktemp("view")
    src = folder / "junction.dxf"
    draw_junction(src)
    doc = ezdxf.readfile(src)
    doc.modelspace().add_lwpolyline([(40, 60), (70, 60), (70, 90), (40, 90)], close=True,
                                    dxfattribs={"layer": "OBSTACLES"})
    doc.saveas(src)
    out, page = folder / "out.dxf", folder / "view.html"
    res = invoke("run", src, "-a", "A320", "-o", out, "--fillet", "none", "--html", page)
    assert res.exit_code == 0, res.output
    rep = json.loads(out.with_suffix(".json").read_text())
    return page, rep


@pytest.fixture(scope="module")
def turn_view(tmp_path_factory):
    """One route without a network (a B744 on a narrow turn), with one overflight added
    to its report: the route's violations are the places. (view, report)"""
    folder = tmp_path_factory.mktemp("turnview")
    src = make_turn_dxf(folder / "turn.dxf")
    result = dxfturn.run(src, "B744", fillets="none")
    rep = result.report()
    entry = rep["routes"][0]
    v = next(v for v in entry["violations"] if v["severity"] == "violation")
    entry["overflights"] = [{"part": "wingtip", "side": "left", "obstacle": "1F", "how": "over",
                             "x": v["x"] + 5.0, "y": v["y"], "plan_distance": 3.2, "required": 7.5,
                             "part_heights": {"bottom": 3.3, "top": 4.4, "source": "aircraft", "known": True},
                             "object_heights": {"bottom": 0.0, "top": 1.0, "source": "fence", "known": True},
                             "vertical": 2.3, "required_vertical": 1.0,
                             "text": "wingtip 3.3 m above a 1.0 m fence: passes over, 2.3 m vertical clearance"}]
    page = view.write_view(result, rep, folder / "turn.html")
    return page, rep


def test_the_file_is_one_page_that_fetches_nothing(network_view):
    page, rep = network_view
    text = page.read_text(encoding="utf-8")
    assert rep["view"] == {"file": str(page)} and is_view(page)
    # nothing to load: no element names another file or address (plotly.js is inline)
    assert not re.search(r"<(script|link|img|iframe)[^>]*\b(src|href)\s*=", text, re.IGNORECASE)
    assert "plotly.js" in text and text.count("<script") == 3
    data = page_data(page)
    assert len(data["places"]) == len(rep["network"]["violation_places"]) > 0
    assert len(data["movements"]) == len(rep["routes"])


def page_data(page: Path) -> dict:
    return json.loads(re.search(r'id="dxfturn-data">(.*?)</script>', page.read_text(encoding="utf-8"), re.S).group(1))


def test_no_text_of_the_drawing_ends_the_data_block():
    text = view.page({"name": "</script><script>alert(1)</script>"}, "t </title>")
    assert text.count("</script>") == 3 and "<\\/script>" in text
    assert "t &lt;/title&gt;" in text


def test_a_fleet_view_has_every_aircraft(tmp_path):
    src = make_turn_dxf(tmp_path / "t.dxf")
    page = tmp_path / "fleet.html"
    res = invoke("run", src, "-a", "A320,B744", "-o", tmp_path / "o.dxf", "--fillet", "none", "--html", page)
    assert res.exit_code == 0, res.output
    rep = json.loads((tmp_path / "o.json").read_text())
    data = page_data(page)
    assert sorted(data["aircraft"]) == ["A320", "B744"]
    assert [m["id"] for m in data["movements"]] == [r["id"] for r in rep["routes"]]
    count = sum(v["severity"] == "violation" for r in rep["routes"] for v in r["violations"])
    assert len(data["places"]) == count and all(p["movements"][0] in {m["id"] for m in data["movements"]}
                                                 for p in data["places"])


def test_a_page_not_named_html_is_refused(network_view, tmp_path):
    res = invoke("run", make_turn_dxf(tmp_path / "t.dxf"), "-a", "A320", "--html", tmp_path / "v.png")
    assert res.exit_code != 0 and "--html" in res.output and ".html" in res.output


@needs_browser
def test_the_page_loads_lists_the_places_and_zooms_to_one(browser, network_view):
    page, rep = network_view
    data = open_view(browser, page)
    assert console_errors(browser) == []
    assert browser.find_element("id", "verdict").text.startswith("VERDICT: " + rep["verdict"].upper())
    places = rep["network"]["violation_places"]
    items = browser.find_elements("css selector", "#places li")
    assert len(items) == len(places) == len(data["places"])
    before = ranges(browser)
    items[-1].click()
    waiting(lambda: ranges(browser) != before)
    (x0, x1), (y0, y1) = ranges(browser)
    p = places[-1]
    assert (x0, x1, y0, y1) != (*before[0], *before[1])
    assert x0 < p["x"] < x1 and y0 < p["y"] < y1
    assert (x1 - x0) < (before[0][1] - before[0][0]) / 2, "zoomed in"
    figures = browser.find_element("id", "figures").text
    assert p["kind"] in figures and p["part"] in figures
    # the place's movement is shown: its tracks drawn
    tracks = browser.execute_script("const v = window.dxfturnView; return v.gd.data[v.traces.tracks].x.length")
    assert tracks > 0
    assert console_errors(browser) == []
    assert [u for u in requests(browser) if not u.startswith("file:")] == []


def click_at(driver, x: float, y: float) -> None:
    """A left click at page pixel (x, y), through the DevTools protocol's mouse events."""
    for kind in ("mouseMoved", "mousePressed", "mouseReleased"):
        driver.execute_cdp_cmd("Input.dispatchMouseEvent", {"type": kind, "x": x, "y": y, "button": "left",
                                                             "clickCount": 1})
        time.sleep(0.1 if kind == "mouseMoved" else 0.02)


@needs_browser
def test_a_click_on_a_place_on_the_map_zooms_to_it(browser, network_view):
    page, rep = network_view
    open_view(browser, page)
    # where the last place's marker is on the page, in pixels
    js = ("const v = window.dxfturnView, l = v.gd._fullLayout, r = v.gd.getBoundingClientRect(); "
          "return [r.left + l._size.l + l.xaxis.l2p(arguments[0]), r.top + l._size.t + l.yaxis.l2p(arguments[1])]")
    p = rep["network"]["violation_places"][-1]
    x, y = browser.execute_script(js, p["x"], p["y"])
    click_at(browser, x, y)
    chosen = waiting(lambda: browser.find_elements("css selector", "#places li.chosen"))
    assert len(chosen) == 1, "the click chose a place"
    q = rep["network"]["violation_places"][int(chosen[0].get_attribute("data-i"))]
    (x0, x1), (y0, y1) = ranges(browser)
    assert x0 < q["x"] < x1 and y0 < q["y"] < y1
    assert math.hypot(q["x"] - p["x"], q["y"] - p["y"]) < 5.0, "the place under the pointer (or one beside it)"
    assert console_errors(browser) == []


@needs_browser
def test_a_movement_is_shown_and_animated(browser, network_view):
    page, rep = network_view
    open_view(browser, page)
    from selenium.webdriver.support.ui import Select

    menu = Select(browser.find_element("id", "movement"))
    assert len(menu.options) == len(rep["routes"]) + 1      # and "show a movement..."
    last = rep["routes"][-1]["id"]
    menu.select_by_visible_text(next(o.text for o in menu.options if o.text.startswith(last + ":")))
    n = browser.execute_script("const v = window.dxfturnView; return v.gd.data[v.traces.tracks].x.length")
    assert n > 0
    assert browser.find_element("id", "movement-info").text.startswith(last + ":")
    browser.find_element("id", "play").click()
    # the animation draws as the browser gets time: on a loaded machine the first frames
    # can take over a second, so wait for them (up to 20 s) rather than a fixed time
    swept, plane, waited = 0, [], 0.0
    while waited < 20.0:
        time.sleep(0.25)
        waited += 0.25
        swept = browser.execute_script("const v = window.dxfturnView; return v.gd.data[v.traces.swept].x.length")
        plane = browser.execute_script("const v = window.dxfturnView; return v.gd.data[v.traces.aircraft].x")
        if swept > 0 and len(plane) > 3:
            break
    assert swept > 0 and len(plane) > 3 and all(math.isfinite(c) for c in plane)
    # a layer toggle hides its kind
    box = browser.find_element("css selector", "input[data-kind='gear']")
    box.click()
    hidden = browser.execute_script("const v = window.dxfturnView; return v.kinds.gear.map(i => v.gd.data[i].visible)")
    assert hidden and all(h is False for h in hidden)
    assert console_errors(browser) == []
    assert [u for u in requests(browser) if not u.startswith("file:")] == []


@needs_browser
def test_route_violations_are_the_places_and_an_overflight_has_its_profile(browser, turn_view, tmp_path):
    page, rep = turn_view
    open_view(browser, page)
    assert console_errors(browser) == []
    count = sum(v["severity"] == "violation" for r in rep["routes"] for v in r["violations"])
    assert len(browser.find_elements("css selector", "#places li")) == count
    browser.find_element("css selector", "#overflights li").click()
    title = waiting(lambda: browser.execute_script("return document.getElementById('profile').data ? "
                                                   "document.getElementById('profile').layout.title.text : ''"))
    assert "vertical 2.3" in title and "required 1" in title
    browser.save_screenshot(str(tmp_path / "profile.png"))
    assert console_errors(browser) == []


@pytest.mark.slow
@needs_browser
def test_krakow_view(browser, tmp_path):
    """The whole of Krakow: a page of reasonable size that loads and lists every place."""
    src = SHARED / "data" / "real-airports" / "EPKK_Krakow.dxf"
    if not src.is_file():
        pytest.skip(f"{src} not found: the real-airport view needs ../shared")
    if not os.environ.get("DXFTURN_SLOW"):
        pytest.skip("the Krakow network run takes minutes: set DXFTURN_SLOW=1 to run it")
    out, page = tmp_path / "epkk.dxf", tmp_path / "epkk.html"
    res = invoke("run", src, "-a", "B738", "-o", out, "--fillet", "none", "--exclusion-layer", "PAVEMENT_HOLES",
                 "--html", page, "-q")
    assert res.exit_code == 0, res.output
    rep = json.loads(out.with_suffix(".json").read_text())
    assert page.stat().st_size < 20e6
    open_view(browser, page)
    assert console_errors(browser) == []
    assert len(browser.find_elements("css selector", "#places li")) == len(rep["network"]["violation_places"])
