"""Open a page in headless Chromium (Debian's, driven by Playwright) and say what it showed."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest

FLAGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]


def chromium() -> str:
    """The browser's path; CI must have it (.ci/run installs it), elsewhere the test skips."""
    path = shutil.which("chromium") or "/usr/bin/chromium"
    if not Path(path).exists():
        if os.environ.get("CI"):
            pytest.fail("Chromium is missing: .ci/run should have installed Debian's chromium")
        pytest.skip("Chromium is not installed (apt-get install chromium)")
    return path


def render(page_path: Path) -> dict:
    """Load `page_path`; return console errors, page errors, failed requests, every image's
    size and section, and the number of table rows."""
    from playwright.sync_api import sync_playwright

    errors, page_errors, failed = [], [], []
    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=chromium(), args=FLAGS)
        try:
            page = browser.new_page()
            page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
            page.on("pageerror", lambda e: page_errors.append(str(e)))
            page.on("requestfailed", lambda r: failed.append(r.url))
            page.goto(Path(page_path).resolve().as_uri(), wait_until="load")
            images = page.evaluate(
                """() => Array.from(document.images).map(i => ({
                    src: i.getAttribute('src').slice(0, 40), complete: i.complete,
                    width: i.naturalWidth, height: i.naturalHeight,
                    section: (i.closest('section') || {}).id || null}))"""
            )
            rows = page.evaluate("() => document.querySelectorAll('tbody tr').length")
            sections = page.evaluate(
                "() => Array.from(document.querySelectorAll('section')).map(s => s.id)"
            )
        finally:
            browser.close()
    return {
        "console_errors": errors,
        "page_errors": page_errors,
        "failed_requests": failed,
        "images": images,
        "rows": rows,
        "sections": sections,
    }


def screenshot(page_path: Path, png: Path, width: int = 1300) -> tuple[int, int]:
    """A full-page screenshot of `page_path` into `png`, `width` px wide (the size of a
    reader's window); its width and height in px."""
    from playwright.sync_api import sync_playwright

    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=chromium(), args=FLAGS)
        try:
            page = browser.new_page(viewport={"width": width, "height": 900})
            page.goto(Path(page_path).resolve().as_uri(), wait_until="load")
            page.screenshot(path=str(png), full_page=True)
            size = page.evaluate(
                "() => [document.documentElement.scrollWidth, document.body.scrollHeight]"
            )
        finally:
            browser.close()
    return int(size[0]), int(size[1])


def inked(png: Path, rows: int = 900) -> float:
    """The share of the first `rows` pixel rows of a screenshot that is ink (darker than
    light grey): a page that drew nothing, or only its background, is near 0."""
    from PIL import Image

    image = Image.open(png).convert("L")
    top = image.crop((0, 0, image.width, min(rows, image.height)))
    dark = sum(count for level, count in enumerate(top.histogram()) if level < 200)
    return dark / (top.width * top.height)
