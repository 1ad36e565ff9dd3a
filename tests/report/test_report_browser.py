"""The whole reproduction, opened in a real headless Chromium.

Besides loading (every image, no console errors, every id), the page is checked for its
structure (summary first, a table with units per figure, no raw JSON, errata links that land,
nothing fetched from elsewhere, a print stylesheet that hides the navigation) and for
accessibility: every image has alt text, headings never skip a level, and every piece of text
has a contrast ratio of at least 4.5:1 against its background (WCAG 2 AA, computed here from
the colours the browser resolved).

Needs Debian's ``chromium`` and ``chromium-driver`` (``make test`` installs them as root via
tools/install-report-deps.sh). Missing, the test fails and says what to install: it never skips.
"""

import functools
import http.server
import itertools
import json
import re
import shutil
import threading

import pytest


@pytest.fixture(scope="module")
def full_report(tmp_path_factory):
    from diffdrive.report.build import reproduce

    out = tmp_path_factory.mktemp("report")
    result = reproduce(out, n_jobs=2)
    return out, result


@pytest.fixture(scope="module")
def server(full_report):
    out, _ = full_report
    handler = functools.partial(http.server.SimpleHTTPRequestHandler, directory=str(out))

    class Quiet(handler.func):  # type: ignore[misc, name-defined]
        def log_message(self, *args):
            pass

    httpd = http.server.ThreadingHTTPServer(
        ("127.0.0.1", 0), functools.partial(Quiet, directory=str(out))
    )
    thread = threading.Thread(target=httpd.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{httpd.server_address[1]}"
    httpd.shutdown()
    httpd.server_close()


def test_every_job_succeeds(full_report):
    _, result = full_report
    assert result.errors == []
    assert len(result.results) >= 20


def _driver():
    chromium = shutil.which("chromium")
    chromedriver = shutil.which("chromedriver")
    if not (chromium and chromedriver):
        pytest.fail(
            "the browser test needs Debian's chromium and chromium-driver: "
            "sudo apt-get install -y chromium chromium-driver (make test does this as root)"
        )
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    opts = webdriver.ChromeOptions()
    opts.binary_location = chromium
    for flag in (
        "--headless=new",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--window-size=1200,900",
    ):
        opts.add_argument(flag)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    return webdriver.Chrome(service=Service(chromedriver), options=opts)


def test_report_in_a_real_browser(full_report, server):
    out, _ = full_report
    results = json.loads((out / "results.json").read_text())
    driver = _driver()
    try:
        driver.get(f"{server}/index.html")
        driver.execute_script(
            "return Promise.all(Array.from(document.images).map(i => i.complete ? 1 :"
            " new Promise(r => { i.onload = i.onerror = r; })))"
        )
        images = driver.execute_script(
            "return Array.from(document.images).map(i => [i.getAttribute('src'), i.naturalWidth])"
        )
        assert len(images) >= len(results) - 1  # every figure has at least one image
        broken = [src for src, width in images if not width]
        assert broken == []
        ids = set(
            driver.execute_script(
                "return Array.from(document.querySelectorAll('section.figure')).map(s => s.id)"
            )
        )
        assert set(results) <= ids
        errors = [e for e in driver.get_log("browser") if e["level"] == "SEVERE"]
        assert errors == []
        _check_structure(driver, results)
        _check_offline(driver, server)
        _check_accessibility(driver)
        assert driver.save_screenshot(str(out / "screenshot.png"))
        _check_print(driver)
    finally:
        driver.quit()
    assert (out / "screenshot.png").stat().st_size > 10_000


def _check_structure(driver, results):
    text = driver.execute_script("return document.body.innerText")
    assert '{"' not in text  # no JSON objects
    assert not re.search(r'"\w+"\s*:', text)  # no "key": pairs
    # the summary opens the page, before any chapter
    order = driver.execute_script(
        "return Array.from(document.querySelectorAll('main > section')).map(s => s.id)"
    )
    assert order[0] == "summary"
    assert all(i.startswith("chapter") for i in order[1:])
    assert len(order) >= 3  # chapters 4 and 5
    # every chapter has its table of contents, linking each of its figures
    tocs = driver.execute_script(
        "return Array.from(document.querySelectorAll('section.chapter')).map(c => ["
        " Array.from(c.querySelectorAll('nav.toc a')).map(a => a.getAttribute('href')),"
        " Array.from(c.querySelectorAll('section.figure')).map(f => '#' + f.id)])"
    )
    for links, figures in tocs:
        assert links == figures
    # every figure that ran has a table with a unit column and a verdict per row
    tables = driver.execute_script(
        "return Array.from(document.querySelectorAll('section.figure')).map(f => {"
        " const t = f.querySelector('table.rows');"
        " if (!t) return [f.id, null, []];"
        " const head = Array.from(t.querySelectorAll('thead th')).map(h => h.innerText.trim());"
        " const rows = Array.from(t.querySelectorAll('tbody tr:not(.case)')).map("
        "   r => Array.from(r.cells).map(c => c.innerText.trim()));"
        " return [f.id, head, rows]; })"
    )
    assert {t[0] for t in tables} >= set(results)
    for fig_id, head, rows in tables:
        assert head is not None, f"{fig_id} has no table"
        assert head == ["quantity", "unit", "thesis", "ours", "difference", "verdict"]
        assert rows, fig_id
        for cells in rows:
            quantity, unit, _thesis, ours, _, verdict = cells
            assert verdict in ("agrees", "differs", "—"), (fig_id, cells)
            if re.fullmatch(r"-?[\d.]+( × 10\S+)?", ours) and ours not in ("0", "1"):
                assert unit != "—", f"{fig_id}: {quantity} = {ours} has no unit"
        # the figure's verdict follows from its rows by the stated rule
        judged = [c[5] for c in rows if c[5] != "—"]
        expected = (
            "new"
            if not judged
            else "agrees"
            if all(v == "agrees" for v in judged)
            else "differs"
            if "agrees" not in judged
            else "partly"
        )
        assert results[fig_id]["verdict"] == expected, fig_id
    # the errata: listed in the summary, each linking to a figure on the page
    links = driver.execute_script(
        "return Array.from(document.querySelectorAll('#summary ul.errata a'))"
        ".map(a => a.getAttribute('href'))"
    )
    assert len(links) >= 6
    for href in links:
        assert driver.execute_script("return !!document.getElementById(arguments[0])", href[1:])
    summary = driver.execute_script("return document.getElementById('summary').innerText")
    for fact in ("24570", "24750", "Table 4.1's overshoots", "roots", "wraps"):
        assert fact in summary, fact


def _check_offline(driver, server):
    entries = driver.execute_script(
        "return performance.getEntriesByType('resource').map(e => e.name)"
    )
    assert entries
    assert all(e.startswith(server) for e in entries), entries
    refs = driver.execute_script(
        "return Array.from(document.querySelectorAll('[src], [href]'))"
        ".map(e => e.getAttribute('src') || e.getAttribute('href'))"
    )
    assert not [r for r in refs if re.match(r"^[a-z]+://", r)]


def _luminance(rgb):
    # WCAG 2 relative luminance of an sRGB colour (0-255 channels)
    def lin(c):
        c = c / 255.0
        return c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4

    r, g, b = (lin(c) for c in rgb)
    return 0.2126 * r + 0.7152 * g + 0.0722 * b


def contrast_ratio(fg, bg):
    lighter, darker = sorted((_luminance(fg), _luminance(bg)), reverse=True)
    return (lighter + 0.05) / (darker + 0.05)


def test_contrast_ratio_reference_values():
    # WCAG's own end points and a published pair: #767676 on white is 4.54:1
    assert contrast_ratio((0, 0, 0), (255, 255, 255)) == pytest.approx(21.0)
    assert contrast_ratio((255, 255, 255), (255, 255, 255)) == pytest.approx(1.0)
    assert contrast_ratio((0x76, 0x76, 0x76), (255, 255, 255)) == pytest.approx(4.54, abs=0.01)


def _rgb(css):
    parts = [float(x) for x in re.findall(r"[\d.]+", css)]
    return parts[:3], (parts[3] if len(parts) > 3 else 1.0)


def _check_accessibility(driver):
    alts = driver.execute_script(
        "return Array.from(document.images).map(i => (i.getAttribute('alt') || '').trim())"
    )
    assert alts
    assert all(alts), "an image without alt text"
    levels = driver.execute_script(
        "return Array.from(document.querySelectorAll('h1,h2,h3,h4,h5,h6')).map(h => +h.tagName[1])"
    )
    assert levels[0] == 1
    assert levels.count(1) == 1
    for before, after in itertools.pairwise(levels):
        assert after <= before + 1, f"heading level jumps from h{before} to h{after}"
    # every element with its own text: its colour and the first opaque background behind it
    pairs = driver.execute_script(
        "const out = [];"
        "for (const el of document.body.querySelectorAll('*')) {"
        "  const own = Array.from(el.childNodes).some("
        "    n => n.nodeType === 3 && n.textContent.trim());"
        "  if (!own || !el.getClientRects().length) continue;"
        "  let bg = 'rgb(255, 255, 255)';"
        "  for (let e = el; e; e = e.parentElement) {"
        "    const c = getComputedStyle(e).backgroundColor;"
        "    if (c && c !== 'transparent' && !/rgba\\(.*, 0\\)$/.test(c)) { bg = c; break; }"
        "  }"
        "  out.push([el.tagName, el.className, getComputedStyle(el).color, bg]);"
        "}"
        "return out;"
    )
    assert len(pairs) > 100
    low = []
    for tag, cls, fg, bg in pairs:
        (fg_rgb, alpha), (bg_rgb, _) = _rgb(fg), _rgb(bg)
        assert alpha == 1.0, f"translucent text colour {fg} on {tag}.{cls}"
        ratio = contrast_ratio(fg_rgb, bg_rgb)
        if ratio < 4.5:
            low.append((tag, cls, fg, bg, round(ratio, 2)))
    assert low == []


def _check_print(driver):
    driver.execute_cdp_cmd("Emulation.setEmulatedMedia", {"media": "print"})
    hidden = driver.execute_script(
        "return Array.from(document.querySelectorAll('nav.toc'))"
        ".map(n => getComputedStyle(n).display)"
    )
    assert hidden
    assert set(hidden) == {"none"}
    from selenium.webdriver.common.print_page_options import PrintOptions

    assert len(driver.print_page(PrintOptions())) > 10_000  # base64 PDF of the whole report
    driver.execute_cdp_cmd("Emulation.setEmulatedMedia", {"media": ""})


@pytest.mark.parametrize(
    ("body", "fails"),
    [
        ('<h1>t</h1><p><img src="data:," alt=""></p>', "alt"),
        ("<h1>t</h1><h3>skipped h2</h3>", "heading"),
        ('<h1>t</h1><p style="color:#aaaaaa">faint</p>' + "<p>x</p>" * 120, "contrast"),
        ("<h1>t</h1>" + "<p>fine</p>" * 120, None),
    ],
)
def test_the_accessibility_check_catches_a_bad_page(tmp_path, body, fails):
    page = tmp_path / "bad.html"
    image = "" if "img" in body else '<img src="data:," alt="a picture">'
    page.write_text(
        '<!DOCTYPE html><html lang="en"><head><meta charset="utf-8"><title>t</title></head>'
        f"<body>{body}{image}</body></html>"
    )
    driver = _driver()
    try:
        driver.get(page.as_uri())
        if fails is None:
            _check_accessibility(driver)
        else:
            with pytest.raises(AssertionError):
                _check_accessibility(driver)
    finally:
        driver.quit()
