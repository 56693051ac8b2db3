"""The HTML report in a real browser: Debian's Chromium, headless, driven by selenium through
Debian's chromium-driver, loading report.html from disk with the network off.

It checks what a reader would notice first: formulas that take no room (MathML the browser
did not lay out), figures that do not load, contents links that go nowhere, a folded ledger
that does not open, errors in the console.  A screenshot is saved beside the report.
"""
import shutil

import pytest

import build

CHROMIUM = shutil.which("chromium")
DRIVER = shutil.which("chromedriver")

pytestmark = [
    pytest.mark.browser, pytest.mark.slow,  # a report build and a browser
    pytest.mark.skipif(not (CHROMIUM and DRIVER),
                       reason="Debian's chromium and chromium-driver are not installed (tools/install.sh installs them)"),
]

#: Chromium with no way out: every host name fails to resolve and every request would go
#: through a proxy that does not exist, so a page that needs the network shows it as errors.
OFFLINE = ["--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
           "--host-resolver-rules=MAP * ~NOTFOUND", "--proxy-server=127.0.0.1:9", "--proxy-bypass-list=<-loopback>",
           "--disable-background-networking", "--disable-component-update", "--disable-sync",
           "--no-first-run", "--window-size=1280,900"]


@pytest.fixture(scope="module")
def page(tmp_path_factory):
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    out = tmp_path_factory.mktemp("browser") / "report"
    assert build.main(["--out", str(out), "--format", "html", "--quiet"]) == 0
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for flag in OFFLINE:
        options.add_argument(flag)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    # the driver named explicitly: selenium's own manager would try to download one
    driver = webdriver.Chrome(options=options, service=Service(executable_path=DRIVER))
    try:
        driver.get((out / "report.html").resolve().as_uri())
        yield driver, out
    finally:
        driver.quit()


def test_contents_links_resolve(page):
    driver, _ = page
    targets = driver.execute_script(
        "return Array.from(document.querySelectorAll('nav.toc a')).map(a => a.getAttribute('href'))")
    assert len(targets) >= 10
    missing = driver.execute_script(
        "return arguments[0].filter(h => !h.startsWith('#') || !document.getElementById(h.slice(1)))", targets)
    assert missing == []


def test_a_folded_ledger_opens(page):
    driver, _ = page
    details = driver.find_element("css selector", "details.ledgers")
    first_step = details.find_element("css selector", "ol.ledger > li")
    assert details.get_attribute("open") is None and not first_step.is_displayed()
    driver.execute_script("arguments[0].scrollIntoView()", details)
    details.find_element("tag name", "summary").click()
    assert details.get_attribute("open") is not None and first_step.is_displayed()


def test_a_check_row_opens_the_folded_step_that_computed_it(page):
    driver, _ = page
    link = driver.find_element("css selector", "#errata-table a.target[href^='#ledger-']")
    step = driver.find_element("id", link.get_attribute("href").split("#", 1)[1])
    assert not step.is_displayed()          # folded
    driver.execute_script("arguments[0].scrollIntoView()", link)
    link.click()
    # the browser opens the <details> that holds a fragment's target (no script in the page)
    assert step.is_displayed() and step.find_element("xpath", "./ancestor::details").get_attribute("open") is not None
    driver.execute_script("document.querySelectorAll('details').forEach(d => d.open = false); location.hash = ''")


def test_every_figure_loads(page):
    driver, _ = page
    images = driver.execute_script(
        "return Array.from(document.images).map(i => [i.getAttribute('src'), i.complete && i.naturalWidth > 0])")
    assert len(images) >= 10
    assert [src for src, ok in images if not ok] == []


def test_every_formula_takes_room_and_the_console_is_clean(page):
    driver, out = page
    # the folded ledgers hold most formulas: open them all, then measure every math element
    driver.execute_script("document.querySelectorAll('details').forEach(d => d.open = true)")
    count, empty = driver.execute_script(
        "const m = Array.from(document.querySelectorAll('math'));"
        "return [m.length, m.filter(e => { const r = e.getBoundingClientRect(); return !(r.width > 0 && r.height > 0); })"
        "         .slice(0, 5).map(e => e.outerHTML.slice(0, 200))];")
    assert count > 100 and empty == []
    errors = [entry for entry in driver.get_log("browser") if entry["level"] == "SEVERE"]
    assert errors == []
    driver.execute_script("window.scrollTo(0, 0)")
    assert driver.save_screenshot(str(out.parent / "report.png"))


def test_the_errata_fit_a_1400_px_window(page):
    # issue 21: the errata table was clipped at the right at 1400 px ("Sec. 2, Tabl")
    driver, _ = page
    driver.set_window_size(1400, 1000)
    table, box = driver.execute_script(
        "const t = document.getElementById('errata-table'); return [t.scrollWidth, t.parentElement.clientWidth];")
    assert table <= box
    # and a glyph no font has (U+1270) is the PDF's note, not an empty box
    notes = driver.execute_script("return Array.from(document.querySelectorAll('span.ocr')).map(s => s.textContent)")
    assert notes and set(notes) == {"(illegible in the transcription)"}
