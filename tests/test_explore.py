"""`slingstab explore`: the view (links, config export, numbers) and the served page in a real browser.

The view tests need no Bokeh.  The server and browser tests run when the ``explore`` extra is
installed (Bokeh) and then need selenium (the test extra) and Debian's chromium and chromium-driver:
with the extra present a missing browser fails the test instead of skipping it (the pinned CI run
installs them).
"""
import base64
import csv
import importlib.util
import io
import os
import shutil
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path
from urllib.parse import parse_qsl, urlsplit

import numpy as np
import pytest

from conftest import SCRIPT, assert_one_line, assert_refused
from slingstab import analytic, explore, stability
from slingstab.charts import REGION_COLORS, REGION_NAMES
from slingstab.errors import InputError

HAVE_EXTRA = importlib.util.find_spec("bokeh") is not None
needs_extra = pytest.mark.skipif(not HAVE_EXTRA, reason="the explore extra (bokeh) is not installed")
ISSUE_QUERY = ("x=length&y=mass_ratio&length=0.3:20&mass_ratio=0.05:3&drag_weight=1&ballistic_ratio=1"
               "&thrust_lag=0.3&subsystem=longitudinal")


def query(text):
    return dict(parse_qsl(text, keep_blank_values=True))


# ---------------------------------------------------------------------------------------- the view
def test_issue_link_reads_and_writes_back():
    view = explore.parse_query(query(ISSUE_QUERY))
    assert (view.x.name, view.y.name, view.subsystem) == ("length", "mass_ratio", "longitudinal")
    assert (view.x.start, view.x.stop, view.x.num) == (0.3, 20.0, 400)
    assert view.fixed == {"drag_weight": 1.0, "ballistic_ratio": 1.0, "thrust_lag": 0.3}
    assert explore.to_query(view) == ISSUE_QUERY
    assert explore.parse_query(query(explore.to_query(view))) == view


@pytest.mark.parametrize("text, fragment", [
    ("drag_weight=abc", "drag_weight='abc': not a number"),
    ("length=5:1", "START must be below STOP"),
    ("mass_ratio=0.1:3:1", "NUM must be an integer from 2"),
    ("x=mass_ratio", "x and y are both 'mass_ratio'"),
    ("subsystem=vertical", "subsystem='vertical'"),
    ("drag_wieght=1", "unknown key 'drag_wieght'"),
    ("ballistic_ratio=-1", "ballistic_ratio must be > 0"),
    ("mode=dimensional&helicopter_mass=620slug", "missing"),
    # one number grammar: what `units.parse_number` (every CLI number option) refuses, a link refuses
    ("drag_weight=1_000", "drag_weight='1_000': not a number (digits 0-9"),
    ("drag_weight=٣", "drag_weight='٣': not a number (digits 0-9"),
    ("drag_weight=inf", "drag_weight='inf': not a number"),  # inf is τ̂'s word only, as on the command line
    ("drag_weight=Infinity", "drag_weight='Infinity': not a number"),
    ("drag_weight=nan", "drag_weight='nan': not a number"),
    ("drag_weight=1e999", "too large for a double"),
    ("thrust_lag=Infinity", "thrust_lag='Infinity': not a number (digits 0-9, e.g. 0.5 or 1e-3, or inf)"),
    ("thrust_lag=1_0", "thrust_lag='1_0': not a number"),
    ("thrust_lag=-inf", "thrust_lag='-inf': not a number"),
    ("length=0.3:1_000", "length='1_000': not a number"),
    ("length=٣:20", "length='٣': not a number"),
    ("mass_ratio=0.1:3:٣٠", "NUM must be an integer from 2"),
    ("mass_ratio=0.1:3:²", "NUM must be an integer from 2"),
    ("mode=dimensional&speed=50:1_000", "speed='1_000': not a number"),
])
def test_bad_links_are_one_line(text, fragment):
    with pytest.raises(InputError) as exc:
        explore.parse_query(query(text))
    assert fragment in str(exc.value) and "\n" not in str(exc.value)


@pytest.mark.parametrize("key, text", [("drag_weight", "0.5"), ("drag_weight", "1e-3"), ("drag_weight", " 2 "),
                                       ("ballistic_ratio", "+1.5E0"), ("thrust_lag", "0.3"), ("thrust_lag", "inf"),
                                       ("thrust_lag", "+INF")])
def test_numbers_the_command_line_reads_are_read_alike(key, text):
    """A number reads as the CLI reads it: `units.parse_number`, and τ̂ as `--thrust-lag` (inf included)."""
    from slingstab import cli, units

    cli_value = cli.thrust_lag_value(text, None, None) if key == "thrust_lag" else units.parse_number(text)
    assert explore.parse_query({key: text}).fixed[key] == cli_value


def test_map_is_the_sweep_verdicts():
    """The page's fill is the sweep's verdicts (here against the flat eig engine, another code path)."""
    view = explore.parse_query(query(ISSUE_QUERY.replace("0.3:20", "0.3:20:60").replace("0.05:3", "0.05:3:50")))
    data = explore.region_map(view)
    L, M = np.meshgrid(data.x, data.y)
    lon, _, _ = stability.verdicts(M, L, 1.0, 1.0, engine="eig", thrust_lag=0.3)
    assert data.codes.shape == (50, 60)
    assert np.array_equal(data.codes, np.where(lon & 4, 4, lon & 3))
    assert {"static", "dynamic"} <= {k for k, (xs, _) in data.lines.items() if xs}


def test_critical_curve_is_eq13_at_zero_lag():
    """Along ℓ̂ the curve is ℓ̂c; at τ̂ = 0 and b = 1 the lateral one is Eq. (13) below m̂ = 1 and 0 above,
    where every length is dynamically unstable (Eq. (16))."""
    view = explore.parse_query(query("x=length&y=mass_ratio&length=0.3:50&mass_ratio=0.1:2.9&drag_weight=1"
                                     "&subsystem=lateral"))
    m, lc = explore.critical_curve(view, num=8)
    below = m < 1
    np.testing.assert_allclose(lc[below], analytic.critical_length(m[below], 1.0), rtol=1e-9)
    assert below.sum() == 3 and np.all(lc[~below] == 0)


def test_dimensional_point_is_the_papers_ch54():
    view = explore.parse_query({"mode": "dimensional"})
    m, ell, dw, b, tau = explore.point_parameters(view, 100.0, 1000.0)
    assert m == pytest.approx(46.6 / 620) and dw == pytest.approx(1.54) and (b, tau) == (1.0, 0.0)
    assert ell == pytest.approx(1000 * 0.3048 * 9.80665 / (100 * 1852 / 3600) ** 2)  # ℓ̂ = ℓ g / v²


def test_dimensional_map_boundary_is_the_critical_length_at_speed():
    """Column 100 kt turns unstable at ℓc = 9806 ft (outputs/ch54-speed.csv, Eq. (18)), within a grid step."""
    view = explore.parse_query({"mode": "dimensional", "speed": "50:150", "tether_length": "100:15000"})
    view = explore.View(view.x, view.y, {}, "combined", explore.Vehicle(view.vehicle.spec, (50.0, 150.0),
                                                                        (100.0, 15000.0), "ft", 201))
    data = explore.region_map(view)
    col = int(np.argmin(abs(data.x - 100.0)))
    assert data.x[col] == pytest.approx(100.0)
    first = data.y[np.argmax(data.codes[:, col] != 0)]
    assert abs(first - 9806.1) <= data.y[1] - data.y[0]
    speeds, lc = explore.critical_curve(view, num=11)  # the curve drawn over it: Eq. (18)
    assert speeds[5] == 100.0 and lc[5] == pytest.approx(9806.122144, rel=1e-9)


def test_exported_config_charts_the_same_verdicts(tmp_path):
    """The YAML export, charted by `slingstab chart`, gives the page's verdict grid."""
    view = explore.parse_query(query(ISSUE_QUERY.replace("0.3:20", "0.3:20:30").replace("0.05:3", "0.05:3:20")))
    (tmp_path / "view.yaml").write_text(explore.to_config(view))
    r = subprocess.run([SCRIPT, "chart", "view.yaml", "-o", "out", "-q"], cwd=tmp_path, capture_output=True,
                       text=True)
    assert r.returncode == 0, r.stderr
    rows = sorted(csv.DictReader(open(tmp_path / "out" / "explore.csv")),
                  key=lambda r: (float(r["mass_ratio"]), float(r["length"])))
    charted = np.array([r["longitudinal"] for r in rows], dtype=object).reshape(20, 30)  # [m̂, ℓ̂] = [y, x]
    page = np.array(REGION_NAMES, dtype=object)[explore.region_map(view).codes]
    assert {"stable", "static", "dynamic"} <= set(charted.ravel())
    assert np.array_equal(charted, page)


def test_png_export_is_the_chart_png():
    png = explore.render_png(explore.parse_query(query("length=0.3:20:40&mass_ratio=0.05:3:40")))
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 10_000


def test_refused_without_the_extra(tmp_path):
    """With Bokeh unimportable (a shadowing package that raises ImportError), one line naming the extra."""
    shadow = tmp_path / "bokeh"
    shadow.mkdir()
    (shadow / "__init__.py").write_text("raise ImportError('bokeh is not installed here')\n")
    env = {**os.environ, "PYTHONPATH": str(tmp_path)}
    r = subprocess.run([SCRIPT, "explore", "--no-browser"], capture_output=True, text=True, env=env, timeout=60)
    assert_refused(r, "pip install 'slingstab[explore]'")


# ---------------------------------------------------------------------------------------- the page, in process
def page(args=None):
    """An :class:`Explorer` on a fresh document whose deferred work runs at once."""
    from bokeh.document import Document

    from slingstab.explore_app import Explorer

    return Explorer(Document(), dict(args or {}), schedule=lambda job: job())


@needs_extra
def test_latest_request_wins():
    from slingstab.explore_app import Latest

    queued, runs = [], []
    latest = Latest(queued.append, lambda: runs.append(len(runs)))
    for _ in range(5):
        latest.request()  # a drag's five moves before the server gets to them
    assert len(queued) == 1
    queued.pop()()
    assert runs == [0]
    latest.request()
    assert len(queued) == 1


@needs_extra
def test_click_shows_the_modes_table_of_slingstab_modes_and_simulates():
    from bokeh.events import ButtonClick, MouseMove, Tap

    p = page()
    p.doc.callbacks.trigger_event(Tap(p.plot, x=5.0, y=0.8))
    r = subprocess.run([SCRIPT, "modes", "--mass-ratio", "0.8", "--length", "5", "--drag-weight", "1", "-b", "1"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    tables = p.modes.text.split("\n\n")[1:3]
    assert tables[0].startswith("Longitudinal (") and tables[1].startswith("Lateral (")
    assert all(t in r.stdout for t in tables)
    assert "vehicle: static" in p.modes.text and "UNSTABLE (static)" in r.stdout
    p.doc.callbacks.trigger_event(MouseMove(p.plot, x=5.0, y=0.8))
    assert "<b>static</b>" in p.readout.text and "dominant eigenvalue λ = +0.4485 + 0i" in p.readout.text
    assert not p.simulate.disabled
    p.doc.callbacks.trigger_event(ButtonClick(p.simulate))
    assert len(p.history.data["t"]) > 100 and len(p.history.data["theta"]) == len(p.history.data["t"])
    title = p.history_plot.title.text  # δθ excites the longitudinal divergence: measured at its linear rate
    lon, _ = stability.modes(0.8, 5.0, 1.0, 1.0)
    linear = max(md.eigenvalue.real for md in lon.modes if not md.structural)
    measured = float(title.split("measured rate ")[1].split(",")[0])
    assert f"linear {linear:+.4g} [g/v] (longitudinal)" in title and measured == pytest.approx(linear, rel=0.02)


@needs_extra
def test_page_switches_axes_scales_and_mode_and_reports_typing_errors():
    p = page({"x": "length", "y": "mass_ratio"})
    p.x_scale.value = "log"
    assert p.x_range.value == "0.3:20:log"
    assert type(p.plot.x_scale).__name__ == "LogScale" and "spacing: log" in p.yaml.text
    kept = p.yaml.text
    p.y_range.value = "3:0.05"
    assert p.message.text == "error: mass_ratio='3:0.05': START must be below STOP (both finite)"
    assert p.yaml.text == kept  # the last good view stays
    p.y_range.value = "0.05:3"
    assert p.message.text == ""
    bad = page({"drag_weight": "abc"})
    assert bad.message.text == "error in the link: drag_weight='abc': not a number (digits 0-9, e.g. 0.5 or 1e-3); showing the default view"
    bad.sliders["drag_weight"].value = 0.1  # the user moves on: the message goes
    assert bad.message.text == "" and "drag_weight: 1.2589" in bad.yaml.text
    p.x.value = "drag_weight"  # its default range comes with it, on the slider's log scale
    assert p.x_range.value == "0.01:10:log" and p.x_scale.value == "log"
    assert p.sliders["length"].visible and not p.sliders["drag_weight"].visible
    assert "x: drag_weight" in p.yaml.text and p.curve.data["x"] == []  # no ℓ̂ axis, no ℓ̂c curve
    p.mode.value = "dimensional"
    assert "kind: stability-region-speed" in p.yaml.text and p.plot.xaxis[0].axis_label == "airspeed [kt]"
    assert p.source.data["image"][0].shape == (400, 400)
    p.vehicle_inputs["preset"].value = ""
    p.vehicle_inputs["helicopter_mass"].value = "9000kg"
    assert p.message.text.startswith("error: load_mass: missing")
    p.vehicle_inputs["load_mass"].value = "2000kg"
    p.vehicle_inputs["load_drag_area"].value = "4m^2"
    assert p.message.text == "" and "helicopter_mass: 9000kg" in p.yaml.text and "speed: 20kt" in p.yaml.text


def test_typed_vehicle_exports_a_valid_config(tmp_path):
    view = explore.parse_query({"mode": "dimensional", "helicopter_mass": "9000kg", "load_mass": "2000kg",
                                "load_drag_area": "20m^2", "tether_unit": "m"})
    assert view.vehicle.tether == (30.0, 4500.0)
    (tmp_path / "v.yaml").write_text(explore.to_config(view))
    r = subprocess.run([SCRIPT, "validate", "v.yaml"], cwd=tmp_path, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    data = explore.region_map(view)
    speeds, lc = explore.critical_curve(view, num=len(data.x))
    assert np.array_equal(speeds, data.x)
    # the fill turns unstable where the Eq. (18) curve says, column by column (within a grid step)
    assert (data.codes != 0).any() and (data.codes == 0).any()
    for j in range(0, len(data.x), 57):
        unstable = data.codes[:, j] != 0
        first = data.y[np.argmax(unstable)] if unstable.any() else np.inf
        want = lc[j]
        assert abs(first - want) <= data.y[1] - data.y[0] or (want > data.y[-1] and not unstable.any())


@needs_extra
def test_benchmark_reports_its_keys():
    """The explorer guide's `python benchmarks/bench_explore.py --json` (a few moves here; speed is not asserted)."""
    import json

    bench = Path(__file__).resolve().parents[1] / "benchmarks" / "bench_explore.py"
    r = subprocess.run([sys.executable, str(bench), "--json", "--updates", "3"], capture_output=True, text=True,
                       timeout=300)
    assert r.returncode == 0, r.stderr
    doc = json.loads(r.stdout)
    assert doc["grid"] == [400, 400] and doc["updates"] == 3
    assert {"update_ms", "update_cpu_ms", "curve_ms", "rss_growth_mb", "load_average"} <= set(doc)


# ---------------------------------------------------------------------------------------- the server
class Server:
    """``slingstab explore --no-browser`` in a subprocess; ``url`` is the line it printed."""

    def __init__(self, *args, browser=False, env=None):
        flags = [] if browser else ["--no-browser"]
        self.proc = subprocess.Popen([SCRIPT, "explore", *flags, *args], stdout=subprocess.PIPE,
                                     stderr=subprocess.PIPE, text=True, env=env)
        self.url = self.proc.stdout.readline().strip()
        self.port = urlsplit(self.url).port if self.url else None

    def interrupt(self):
        self.proc.send_signal(signal.SIGINT)
        out, err = self.proc.communicate(timeout=30)
        return self.proc.returncode, err

    def stop(self):
        if self.proc.poll() is None:
            self.interrupt()


def listening(port):
    """Local addresses listening on ``port`` (from /proc/net/tcp and tcp6)."""
    found = []
    for name in ("tcp", "tcp6"):
        path = Path("/proc/net") / name
        if not path.exists():
            continue
        for line in path.read_text().splitlines()[1:]:
            local, state = line.split()[1], line.split()[3]
            addr, p = local.split(":")
            if int(p, 16) == port and state == "0A":
                found.append(addr)
    return found


@needs_extra
def test_serves_on_loopback_and_ctrl_c_stops_it():
    """The explorer guide's `slingstab explore --view QUERY --no-browser`: the link printed, loopback only."""
    srv = Server("--view", ISSUE_QUERY)
    try:
        assert srv.url == f"http://127.0.0.1:{srv.port}/?{ISSUE_QUERY}", srv.url
        assert listening(srv.port) == ["0100007F"]  # 127.0.0.1 only, no other address
    finally:
        code, err = srv.interrupt()
    assert code == 130
    assert_one_line(err, "slingstab: interrupted")
    with pytest.raises(OSError):
        socket.create_connection(("127.0.0.1", srv.port), timeout=2)


@needs_extra
def test_opens_the_browser_unless_told_not_to(tmp_path):
    """The README's plain `slingstab explore`: the browser ($BROWSER, here a script) gets the printed URL."""
    opened = tmp_path / "opened"
    browser = tmp_path / "browser"
    browser.write_text(f"#!/bin/sh\necho \"$1\" > {opened}\n")
    browser.chmod(0o755)
    srv = Server(browser=True, env={**os.environ, "BROWSER": str(browser)})
    try:
        wait_for(lambda: opened.exists() and opened.read_text().strip())
        assert opened.read_text().strip() == srv.url
    finally:
        srv.stop()


@needs_extra
def test_sigterm_stops_it_too():
    srv = Server()
    srv.proc.send_signal(signal.SIGTERM)
    out, err = srv.proc.communicate(timeout=30)
    assert srv.proc.returncode == 128 + signal.SIGTERM and err == "slingstab: interrupted by SIGTERM\n"


@needs_extra
def test_another_host_warns_and_a_busy_port_is_refused():
    srv = Server("--host", "localhost")
    try:
        assert "warning: serving on localhost" in srv.proc.stderr.readline()
        busy = subprocess.run([SCRIPT, "explore", "--no-browser", "--port", str(srv.port)], capture_output=True,
                              text=True, timeout=60)
        assert_refused(busy, f"cannot serve on 127.0.0.1:{srv.port}")
    finally:
        srv.stop()


# ---------------------------------------------------------------------------------------- the browser
CHROMIUM, DRIVER = shutil.which("chromium"), shutil.which("chromedriver")
RGB = {tuple(int(c[i:i + 2], 16) for i in (1, 3, 5)): name for c, name in zip(REGION_COLORS, REGION_NAMES)}
N = 40  # points per axis in the browser tests: 10 px cells on the 400 px frame
PAGE = ISSUE_QUERY.replace("0.3:20", f"0.3:20:{N}").replace("0.05:3", f"0.05:3:{N}")


@pytest.fixture(scope="module")
def server():
    if not HAVE_EXTRA:
        pytest.skip("the explore extra (bokeh) is not installed")
    srv = Server()
    yield srv
    code, err = srv.interrupt()  # after the browser's sessions
    assert code == 130 and err == "slingstab: interrupted\n"


@pytest.fixture(scope="module")
def browser():
    if not HAVE_EXTRA:
        pytest.skip("the explore extra (bokeh) is not installed")
    assert CHROMIUM and DRIVER, "chromium and chromium-driver are needed with the explore extra (apt-get install)"
    from selenium import webdriver
    from selenium.webdriver.chrome.options import Options
    from selenium.webdriver.chrome.service import Service

    opts = Options()
    for arg in ("--headless=new", "--no-sandbox", "--window-size=1700,1100", "--force-device-scale-factor=1"):
        opts.add_argument(arg)
    opts.binary_location = CHROMIUM
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service(DRIVER), options=opts)
    yield driver
    driver.quit()


def model(browser, name, attr):
    return browser.execute_script(
        f"const d = window.Bokeh && Bokeh.documents[0]; const m = d && d.get_model_by_name({name!r});"
        f" return m ? m.{attr} : null;")


FIND_HANDLE = """
const m = Bokeh.documents[0].get_model_by_name(arguments[0]);
function find(v) { if (v.model === m) return v; for (const c of (v.child_views ?? [])) { const f = find(c); if (f) return f; }
                   return null; }
for (const root of Object.values(Bokeh.index)) { const f = find(root); if (f) return f.shadow_el.querySelector('.noUi-handle'); }
return null;
"""


def click_button(browser, name):
    """Click button ``name`` through its view (what a mouse click on it runs)."""
    assert browser.execute_script(FIND_HANDLE.replace("f.shadow_el.querySelector('.noUi-handle')", "(f.click(), true)"),
                                  name)


def drag_slider(browser, name, dx):
    """Drag the handle of slider ``name`` by ``dx`` pixels, as a hand would; returns its new position."""
    from selenium.webdriver.common.action_chains import ActionChains

    before = model(browser, name, "value")
    handle = browser.execute_script(FIND_HANDLE, name)
    ActionChains(browser).drag_and_drop_by_offset(handle, dx, 0).perform()
    return wait_for(lambda: (v := model(browser, name, "value")) != before and v)


def wait_for(predicate, timeout=60.0):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        value = predicate()
        if value:
            return value
        time.sleep(0.2)
    raise AssertionError("the page did not get there in time")


def page_verdicts(browser):
    """Verdict names sampled at the centre of each of the N × N cells of the map ([y, x]; None on a line)."""
    from PIL import Image

    img = np.asarray(Image.open(io.BytesIO(browser.get_screenshot_as_png())).convert("RGB")).astype(int)
    region = np.zeros(img.shape[:2], bool)
    for rgb in RGB:
        region |= np.all(img == rgb, axis=-1)
    cols = np.nonzero(region.sum(axis=0) > 100)[0]
    left = cols[0]
    right = left + np.argmax(np.diff(np.append(cols, cols[-1] + 2)) > 1)  # the frame's first run of columns
    rows = np.nonzero(region[:, left:right + 1].sum(axis=1) > 100)[0]
    top, bottom = rows[0], rows[-1]
    w, h = (right - left + 1) / N, (bottom - top + 1) / N
    out = np.full((N, N), None, dtype=object)
    for i in range(N):
        for j in range(N):
            px = img[int(bottom - (i + 0.5) * h), int(left + (j + 0.5) * w)]
            out[i, j] = RGB.get(tuple(px))
    return out


def sweep_verdicts(tmp_path, drag_weight, subsystem="longitudinal"):
    r = subprocess.run([SCRIPT, "sweep", "--length", f"0.3:20:{N}", "--mass-ratio", f"0.05:3:{N}", "--drag-weight",
                        str(drag_weight), "-b", "1", "--thrust-lag", "0.3", "--output", "-"],
                       capture_output=True, text=True, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    rows = list(csv.DictReader(io.StringIO(r.stdout)))
    return np.array([row[subsystem] for row in rows], dtype=object).reshape(N, N)  # m̂ outer: [y, x]


def matches(page, want):
    known = page != None  # noqa: E711  (cells under a boundary line are not compared)
    return known.mean() > 0.9 and np.array_equal(page[known], want[known])


@needs_extra
def test_browser_map_slider_export_and_errors(server, browser, tmp_path):
    """One page session: the map is the sweep; a slider redraws it; the export charts the same; no errors."""
    browser.get(f"{server.url}?{PAGE}")
    wait_for(lambda: model(browser, "yaml", "text"))
    want = sweep_verdicts(tmp_path, 1)
    assert {"stable", "static", "dynamic"} <= set(want.ravel())
    wait_for(lambda: matches(page_verdicts(browser), want))

    # the slider: dragged left, to a smaller D/W (its position is log10 D/W)
    drag_weight = 10.0 ** drag_slider(browser, "drag_weight", -60)
    assert 0.05 < drag_weight < 0.9
    wait_for(lambda: f"drag_weight: {drag_weight!r}" in (model(browser, "yaml", "text") or ""))
    moved = sweep_verdicts(tmp_path, repr(drag_weight))
    assert not np.array_equal(moved, want)
    wait_for(lambda: matches(page_verdicts(browser), moved))
    shared = query(urlsplit(browser.current_url).query)  # the address bar is the shareable link
    assert float(shared["drag_weight"]) == drag_weight and shared["x"] == "length"

    # the export: the downloaded YAML, charted, is the page's verdict grid; the PNG is the chart's
    downloads = tmp_path / "downloads"
    downloads.mkdir()
    browser.execute_cdp_cmd("Browser.setDownloadBehavior", {"behavior": "allow", "downloadPath": str(downloads)})
    click_button(browser, "export_yaml")
    yaml_file = wait_for(lambda: next(downloads.glob("explore*.yaml"), None))
    r = subprocess.run([SCRIPT, "chart", str(yaml_file), "-o", "out", "-q"], cwd=tmp_path, capture_output=True,
                       text=True)
    assert r.returncode == 0, r.stderr
    rows = list(csv.DictReader(open(tmp_path / "out" / "explore.csv")))
    charted = np.array([row["longitudinal"] for row in rows], dtype=object).reshape(N, N)
    assert matches(page_verdicts(browser), charted)
    click_button(browser, "export_png")
    link = wait_for(lambda: model(browser, "png_link", "text"))  # what "save explore.png" saves
    png = base64.b64decode(link.split("base64,")[1].split('"')[0])
    assert png == (tmp_path / "out" / "explore.png").read_bytes()

    severe = [e for e in browser.get_log("browser") if e["level"] == "SEVERE"]
    assert severe == []


@needs_extra
def test_browser_bad_link_shows_a_message_and_the_server_keeps_serving(server, browser):
    browser.get(f"{server.url}?drag_weight=-3")
    text = wait_for(lambda: model(browser, "message", "text"))
    assert "drag_weight must be >= 0" in text and "Traceback" not in text
    browser.get(f"{server.url}?{PAGE}")
    wait_for(lambda: model(browser, "yaml", "text"))
    assert model(browser, "message", "text") == ""
    assert [e for e in browser.get_log("browser") if e["level"] == "SEVERE"] == []
