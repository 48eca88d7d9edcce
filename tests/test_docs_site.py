"""The built documentation site, opened as a reader opens it: Debian's chromium driven by selenium.

The site is served from ``SLINGSTAB_DOCS_SITE`` (default ``docs/_build/html``) by a local HTTP
server bound to 127.0.0.1 and stopped at the end.  The test skips when selenium (the ``docs``
extra), chromium or chromedriver, or the built site is missing — unless ``SLINGSTAB_DOCS_SITE`` is
set, as ``.ci/run`` sets it after building the site: then a missing piece is a failure.
"""
import functools
import html
import http.server
import json
import os
import re
import shutil
import subprocess
import threading
from pathlib import Path

import pytest

from conftest import ROOT, SCRIPT

SITE = Path(os.environ.get("SLINGSTAB_DOCS_SITE", ROOT / "docs" / "_build" / "html"))
REQUIRED = "SLINGSTAB_DOCS_SITE" in os.environ
PAGE_TIMEOUT = 60  # [s] a page (and the search) to load on a busy machine


def _missing(what):
    if REQUIRED:
        pytest.fail(f"{what} (SLINGSTAB_DOCS_SITE is set, so the browser check must run)")
    pytest.skip(what)


@pytest.fixture(scope="module")
def site():
    if not (SITE / "index.html").is_file():
        _missing(f"no built site at {SITE}")
    return SITE


@pytest.fixture(scope="module")
def site_url(site):
    handler = functools.partial(QuietHandler, directory=str(SITE))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        yield f"http://127.0.0.1:{server.server_address[1]}/"
    finally:
        server.shutdown()
        server.server_close()
        thread.join()


class QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):  # the test reports what matters; the access log is noise
        pass


@pytest.fixture(scope="module")
def browser():
    try:
        from selenium import webdriver
    except ImportError:
        _missing("selenium is not installed (pip install -e '.[docs]')")
    chromium = shutil.which("chromium")
    driver_path = shutil.which("chromedriver")
    if not (chromium and driver_path):
        _missing("chromium and chromedriver are not installed (apt-get install chromium chromium-driver)")
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    options.binary_location = chromium
    for arg in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                "--window-size=1280,1000"):
        options.add_argument(arg)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service(driver_path), options=options)
    driver.set_page_load_timeout(PAGE_TIMEOUT)
    try:
        yield driver
    finally:
        driver.quit()


def open_page(browser, url):
    """Load ``url``; return the console messages of level SEVERE it logged."""
    browser.get_log("browser")  # drop what earlier pages logged
    browser.get(url)
    from selenium.webdriver.support.ui import WebDriverWait

    WebDriverWait(browser, PAGE_TIMEOUT).until(lambda d: d.execute_script("return document.readyState") == "complete")
    return [e for e in browser.get_log("browser") if e["level"] == "SEVERE"]


def images_not_loaded(browser):
    """The page's <img> elements that have no pixels once loaded (broken or missing files)."""
    from selenium.webdriver.support.ui import WebDriverWait

    WebDriverWait(browser, PAGE_TIMEOUT).until(
        lambda d: d.execute_script("return Array.from(document.images).every(i => i.complete)"))
    return browser.execute_script(
        "return Array.from(document.images).filter(i => !(i.naturalWidth > 0)).map(i => i.src)")


def main_text(browser):
    from selenium.webdriver.common.by import By

    return browser.find_element(By.TAG_NAME, "main").text


def gallery_pages():
    return sorted(p.name for p in (SITE / "auto_examples").glob("plot_*.html"))


def test_index_has_content_and_no_console_errors(browser, site_url):
    errors = open_page(browser, site_url + "index.html")
    assert errors == []
    text = main_text(browser)
    assert "Cliff & Bailey" in text and "Getting started" in text
    assert images_not_loaded(browser) == []


@pytest.mark.parametrize("page", ["auto_examples/index.html", "auto_examples/plot_01_fig2_longitudinal.html",
                                  "validation.html", "theory.html", "reference/cli.html",
                                  "reference/config.html", "guide/charts.html", "guide/thrust-lag.html"])
def test_pages_load_with_every_image_and_no_console_errors(browser, site_url, page):
    errors = open_page(browser, site_url + page)
    assert errors == [], errors
    assert main_text(browser).strip()
    assert images_not_loaded(browser) == []


def test_a_gallery_page_shows_its_figure(browser, site_url):
    assert len(gallery_pages()) >= 10, gallery_pages()
    open_page(browser, site_url + "auto_examples/plot_01_fig2_longitudinal.html")
    from selenium.webdriver.common.by import By

    figures = [i for i in browser.find_elements(By.CSS_SELECTOR, "main img") if "sphx_glr_plot_01_fig2" in
               (i.get_attribute("src") or "")]
    assert figures and all(browser.execute_script("return arguments[0].naturalWidth", i) > 100 for i in figures)
    assert "Eq. (12)" in main_text(browser)


def test_search_for_critical_length_returns_pages(browser, site_url):
    errors = open_page(browser, site_url + "search.html?q=critical+length")
    from selenium.webdriver.common.by import By
    from selenium.webdriver.support.ui import WebDriverWait

    summary = WebDriverWait(browser, PAGE_TIMEOUT).until(  # the results come in one by one, then this
        lambda d: "Search finished" in d.find_element(By.CSS_SELECTOR, "#search-results").text)
    assert summary
    results = browser.find_elements(By.CSS_SELECTOR, "#search-results ul.search li")
    titles = [r.find_element(By.TAG_NAME, "a").text for r in results]
    assert len(results) >= 3 and {"Theory", "Validation"} <= set(titles), titles
    assert errors == [] and [e for e in browser.get_log("browser") if e["level"] == "SEVERE"] == []


def test_every_gallery_page_loads_its_images(browser, site_url):
    for page in gallery_pages():
        errors = open_page(browser, site_url + "auto_examples/" + page)
        assert errors == [], (page, errors)
        assert images_not_loaded(browser) == [], page


def _page_text(path: Path) -> str:
    return html.unescape(re.sub(r"<[^>]+>", " ", path.read_text(encoding="utf-8")))


def test_cli_reference_lists_every_command_and_option_of_the_help(site):
    text = _page_text(site / "reference" / "cli.html")
    top = subprocess.run([SCRIPT, "--help"], capture_output=True, text=True, check=True).stdout
    commands = re.findall(r"^  (\w[\w-]*)\s{2,}", top.split("Commands:")[1], re.M)
    assert len(commands) >= 8, top
    for command in commands:
        assert f"slingstab {command}" in text, command
        helptext = subprocess.run([SCRIPT, command, "--help"], capture_output=True, text=True, check=True).stdout
        options = set(re.findall(r"(?<![\w-])(--[a-z][a-z-]*|-[a-z])\b", helptext.split("Options:")[1]))
        missing = {o for o in options if not re.search(rf"(?<![\w-]){o}(?![\w-])", text)}
        assert not missing, (command, missing)


def test_config_reference_lists_every_key_of_the_schema(site):
    page = site / "reference" / "config.html"
    markup, text = page.read_text(encoding="utf-8"), " ".join(_page_text(page).split())
    schema = json.loads(subprocess.run([SCRIPT, "schema", "config"], capture_output=True, text=True,
                                       check=True).stdout)
    objects = [schema, *schema["$defs"].values()]
    keys = {key for obj in objects for key in obj.get("properties", {})}
    assert {"mass_ratio", "thrust_lag", "helicopter_drag_area", "spacing", "overlay_analytic"} <= keys
    for obj in objects:
        for key, prop in obj.get("properties", {}).items():
            assert f'<span class="pre">{key}</span>' in markup, key
            assert " ".join(prop["description"].split()) in text, (key, prop["description"])
