#!/usr/bin/env python3
"""Open a `simulate --report` HTML file in a real headless browser (Debian's Chromium, driven by
chromedriver through Selenium) and check it as a reader would get it:

* it loads with no console message of level WARNING or SEVERE (errors, failed resources);
* it fetches nothing: the page's resources are only the document and data: URLs;
* every expected figure (`--figures runup,campbell,...`) is present, decoded (naturalWidth > 0)
  and visible (displayed, laid out with a non-zero size inside the page's width);
* every number or text taken from `/summary` (elements with `data-key`) equals the attribute of
  the trace's `/summary` (read with h5py): `data-value` exactly (the shortest repr of the f64, or
  the string), and the displayed text is that value rounded to `data-digits` decimals (× the
  `data-scale`); every `/summary` attribute appears in the page, and the verdict is shown.

usage: report_check.py REPORT.html TRACE.h5 [--figures runup,campbell,waterfall]
Exit 0 when every check holds, 1 with the list of failures otherwise.
"""

import argparse
import math
import sys
import tempfile

import h5py
import numpy as np
from selenium import webdriver
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.by import By


def attr_text(v):
    if isinstance(v, bytes):
        return v.decode()
    if isinstance(v, (np.bool_, bool)):
        return "true" if bool(v) else "false"
    return v


def same(expected, data_value):
    """The page's data-value against the HDF5 attribute."""
    if isinstance(expected, (float, np.floating)):
        if math.isnan(expected):
            return data_value == "NaN"
        try:
            return float(data_value) == float(expected)
        except ValueError:
            return False
    if isinstance(expected, (int, np.integer)):
        return data_value == str(int(expected))
    return data_value == str(expected)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("report")
    ap.add_argument("trace")
    ap.add_argument("--figures", default="runup")
    ap.add_argument("--screenshot", help="save a full-page PNG here")
    args = ap.parse_args()
    failures = []

    with h5py.File(args.trace, "r") as f:
        summary = {k: attr_text(v) for k, v in f["summary"].attrs.items()}
    if not summary:
        failures.append(f"{args.trace}: /summary has no attributes")

    opts = webdriver.ChromeOptions()
    opts.binary_location = "/usr/bin/chromium"
    for flag in [
        "--headless=new",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--window-size=1280,900",
    ]:
        opts.add_argument(flag)
    profile = tempfile.mkdtemp(prefix="rheodyn-chromium-")
    opts.add_argument(f"--user-data-dir={profile}")
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=opts)
    try:
        import pathlib

        driver.get(pathlib.Path(args.report).resolve().as_uri())
        state = driver.execute_script("return document.readyState")
        if state != "complete":
            failures.append(f"document not loaded: readyState {state}")

        # console messages
        for entry in driver.get_log("browser"):
            if entry.get("level") in ("WARNING", "SEVERE"):
                failures.append(f"console {entry['level']}: {entry['message']}")

        # no network: every resource is the file itself or a data: URL
        resources = driver.execute_script(
            "return performance.getEntriesByType('resource').map(e => e.name)"
        )
        for r in resources:
            if not r.startswith("data:"):
                failures.append(f"resource fetched from outside the file: {r[:120]}")
        links = driver.execute_script(
            """return Array.from(document.querySelectorAll('[src],[href],link,script[src]'))
                .map(e => e.getAttribute('src') || e.getAttribute('href') || '')"""
        )
        for r in links:
            if not (r.startswith("data:") or r.startswith("#")):
                failures.append(f"a link out of the file: {r[:120]}")

        # figures present, decoded and visible
        width = driver.execute_script("return document.documentElement.clientWidth")
        for fig in [f for f in args.figures.split(",") if f]:
            els = driver.find_elements(By.CSS_SELECTOR, f"figure#fig-{fig} img")
            if not els:
                failures.append(f"figure {fig}: missing")
                continue
            img = els[0]
            natural = driver.execute_script(
                "return [arguments[0].complete, arguments[0].naturalWidth, arguments[0].naturalHeight]",
                img,
            )
            rect = driver.execute_script(
                "const r = arguments[0].getBoundingClientRect(); return [r.left, r.width, r.height]",
                img,
            )
            if not natural[0] or natural[1] <= 0 or natural[2] <= 0:
                failures.append(f"figure {fig}: the image did not decode ({natural})")
            if not img.is_displayed() or rect[1] < 100 or rect[2] < 100:
                failures.append(f"figure {fig}: not visible (displayed {img.is_displayed()}, box {rect})")
            if rect[0] < 0 or rect[0] + rect[1] > width + 1:
                failures.append(f"figure {fig}: outside the page width ({rect}, page {width})")

        # the numbers against /summary
        cells = driver.execute_script(
            """return Array.from(document.querySelectorAll('[data-key]')).map(e => [
                e.dataset.key, e.dataset.value, e.textContent,
                e.dataset.digits === undefined ? null : e.dataset.digits,
                e.dataset.scale === undefined ? null : e.dataset.scale])"""
        )
        seen = set()
        for key, value, text, digits, scale in cells:
            seen.add(key)
            if key not in summary:
                failures.append(f"{key}: in the page, not in /summary")
                continue
            expected = summary[key]
            if not same(expected, value):
                failures.append(f"{key}: page data-value {value!r}, /summary {expected!r}")
                continue
            if digits is not None:
                shown = float(expected) * (float(scale) if scale else 1.0)
                want = f"{shown:.{int(digits)}f}"
                if text.strip() != want and float(text) != float(want):
                    failures.append(f"{key}: shown {text!r}, /summary gives {want!r}")
        for key in summary:
            if key not in seen:
                failures.append(f"{key}: in /summary, not in the page")
        verdict = driver.find_elements(By.CSS_SELECTOR, "#verdict .verdict")
        if not verdict or not verdict[0].is_displayed() or not verdict[0].text.strip():
            failures.append("the verdict is not shown")
        print(
            f"report_check: {args.report}: {len(cells)} numbers and texts against "
            f"{len(summary)} /summary attributes, figures {args.figures}, "
            f"{len(resources)} resources"
        )
        if args.screenshot:
            height = driver.execute_script("return document.documentElement.scrollHeight")
            driver.set_window_size(1280, min(height + 100, 16000))
            driver.save_screenshot(args.screenshot)
    finally:
        driver.quit()

    if failures:
        for f in failures:
            print("FAIL:", f)
        sys.exit(1)
    print("report_check: ok")


if __name__ == "__main__":
    main()
