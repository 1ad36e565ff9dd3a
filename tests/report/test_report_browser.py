"""The whole reproduction, opened in a real headless Chromium.

Needs Debian's ``chromium`` and ``chromium-driver`` (``make test`` installs them as root via
tools/install-report-deps.sh). Missing, the test fails and says what to install: it never skips.
"""

import functools
import http.server
import json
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
        assert driver.save_screenshot(str(out / "screenshot.png"))
    finally:
        driver.quit()
    assert (out / "screenshot.png").stat().st_size > 10_000
