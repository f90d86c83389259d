#!/usr/bin/env python3
"""The report in a real browser: REPORT/index.html opened in headless Chromium through Selenium
(Debian's chromium, chromium-driver, python3-selenium). Every figure loads (naturalWidth > 0),
the console shows no error, and every link resolves (local files exist, anchors exist).

Run: /usr/bin/python3 tests/reports/test_browser.py REPORT_FOLDER   (ctest: the smoke campaign's
report the install test leaves). A missing browser is a failure, not a skip.
"""
import os
import sys
import unittest
from urllib.parse import unquote, urlparse

REPORT = None  # set from argv
CHROMEDRIVER = "/usr/bin/chromedriver"
CHROMIUM = "/usr/bin/chromium"


def browser():
    """A headless Chromium, or a one-line reason why there is none."""
    try:
        from selenium import webdriver
        from selenium.webdriver.chrome.service import Service
    except ImportError as e:
        raise RuntimeError("python3-selenium is missing (%s): bash scripts/setup" % e)
    for path, package in ((CHROMIUM, "chromium"), (CHROMEDRIVER, "chromium-driver")):
        if not os.access(path, os.X_OK):
            raise RuntimeError("%s is missing: install the Debian package %s (scripts/setup)"
                               % (path, package))
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for arg in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                "--allow-file-access-from-files"):
        options.add_argument(arg)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    return webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)


class Report(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.index = os.path.join(REPORT, "index.html")
        if not os.path.isfile(cls.index):
            raise RuntimeError("%s: no report page" % cls.index)
        cls.driver = browser()
        cls.driver.get("file://" + cls.index)
        cls.driver.execute_script(
            "return new Promise(done => { if (document.readyState === 'complete') done(); "
            "else window.addEventListener('load', () => done()); });")

    @classmethod
    def tearDownClass(cls):
        cls.driver.quit()

    def test_every_figure_loads(self):
        images = self.driver.execute_script(
            "return Array.from(document.images).map(i => [i.getAttribute('src'), i.complete, "
            "i.naturalWidth]);")
        self.assertGreater(len(images), 0, "the page shows no figure")
        broken = [src for src, complete, width in images if not complete or width == 0]
        self.assertEqual(broken, [], "figures that do not load")

    def test_the_console_shows_no_error(self):
        severe = [e["message"] for e in self.driver.get_log("browser") if e["level"] == "SEVERE"]
        self.assertEqual(severe, [])

    def test_every_link_resolves(self):
        links = self.driver.execute_script(
            "return Array.from(document.querySelectorAll('a[href]')).map(a => "
            "[a.getAttribute('href'), a.href]);")
        ids = set(self.driver.execute_script(
            "return Array.from(document.querySelectorAll('[id], a[name]')).map(e => "
            "e.id || e.getAttribute('name'));"))
        bad = []
        for raw, resolved in links:
            url = urlparse(resolved)
            if url.scheme in ("http", "https", "mailto"):
                continue  # outside the report; no network in the test
            if url.scheme != "file":
                bad.append("%s: unexpected scheme" % raw)
                continue
            path = unquote(url.path)
            if not os.path.exists(path):
                bad.append("%s: %s does not exist" % (raw, path))
            elif url.fragment and os.path.samefile(path, self.index) and url.fragment not in ids:
                bad.append("%s: no element with id '%s'" % (raw, url.fragment))
        self.assertEqual(bad, [])


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.stderr.write("usage: test_browser.py REPORT_FOLDER\n")
        sys.exit(2)
    REPORT = os.path.abspath(sys.argv.pop(1))
    sys.exit(0 if unittest.main(exit=False).result.wasSuccessful() else 1)
