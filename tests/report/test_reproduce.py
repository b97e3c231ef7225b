"""`ramair reproduce`: every computed figure of the reference and every claim of §3–9."""

from __future__ import annotations

import json
import math

import pytest

from ramair.report.claims import CLAIMS, TOLERANCES
from ramair.report.figures import DIAGRAMS, FIGURES
from tests.report.browser import chromium, inked, render, screenshot
from tests.test_cli import ramair

#: The figures the issue names: 4–22, 27–52, 56–57, less the drawings among them.
NAMED = (set(range(4, 23)) | set(range(27, 53)) | {56, 57}) - set(DIAGRAMS)


@pytest.fixture(scope="module")
def reproduction(tmp_path_factory):
    out = tmp_path_factory.mktemp("reproduction")
    result = ramair("reproduce", "--out", out, "--json")
    assert result.returncode == 0, result.stderr
    return out, json.loads(result.stdout)


def test_every_named_figure_is_drawn(reproduction):
    out, _ = reproduction
    assert {n for n, _, _ in FIGURES} == NAMED
    for n in NAMED:
        png = out / f"fig-{n:02d}.png"
        assert png.stat().st_size > 10_000, png


def test_every_claim_has_a_computed_ramair_value(reproduction):
    out, data = reproduction
    claims = data["claims"]
    assert len(claims) == len(CLAIMS) >= 135
    for c in claims:
        assert math.isfinite(c["ramair"]), c
        low, high = c["band"]  # a one-sided band has no upper end (None)
        assert c["within"] == (low <= c["ramair"] <= (math.inf if high is None else high))
    sections = {c["section"].split(".")[0] for c in claims}
    assert sections == {"3", "4", "5", "6", "7", "8", "9"}
    assert (out / "claims.csv").read_text().count("\n") == len(claims) + 1
    assert data["claims_within"] == sum(c["within"] for c in claims)


def test_the_headline_counts_predictions_alone(reproduction):
    """The CSV has a kind and a reason for every row; the page's headline is
    "N of M predictions within", the other kinds counted apart."""
    import csv

    out, data = reproduction
    with (out / "claims.csv").open(encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    assert {"kind", "reason", "parameter", "mark"} <= set(rows[0])
    for row in rows:
        assert row["kind"] in ("input", "fitted", "derived", "predicted"), row
        assert row["reason"], row  # why its kind, and why its band
    predicted = [c for c in data["claims"] if c["kind"] == "predicted"]
    within = sum(c["within"] for c in predicted)
    assert (data["predictions_within"], data["predictions_total"]) == (within, len(predicted))
    page = (out / "index.html").read_text(encoding="utf-8")
    assert f"{within} of {len(predicted)} predictions within their band" in page
    assert len(data["inconsistencies"]) == 4


def test_the_table_reports_misses_honestly(reproduction):
    # Values the model is known to miss stay in the table as misses (see the issue notes).
    _, data = reproduction
    by_name = {c["quantity"]: c for c in data["claims"]}
    assert not by_name["open 18 % Clark Y: zero-lift angle αZL"]["within"]
    assert not by_name["5 s pull: minimum w / steady"]["within"]
    assert not by_name["R/b 1.0 rigged for CL 0.5: C_D"]["within"]  # Figs 24–26 lost (issue 4)
    assert by_name["300 m², CL 0.5: lines share of the drag"]["within"]
    assert by_name["300 m², CL 0.5: L/D"]["within"]


def test_reproduction_page_renders_with_every_figure(reproduction):
    chromium()
    out, _ = reproduction
    shown = render(out / "index.html")
    assert shown["console_errors"] == [] and shown["page_errors"] == []
    assert shown["failed_requests"] == []
    assert len(shown["images"]) == len(FIGURES)
    for image in shown["images"]:
        assert image["complete"] and image["width"] > 200 and image["height"] > 100, image
    # the claims, the figures not drawn, the model tolerances, the four inconsistencies
    assert shown["rows"] == len(CLAIMS) + len(DIAGRAMS) + len(TOLERANCES) + 4


def test_the_reproduction_page_is_screenshotted(reproduction, tmp_path):
    """The page as a reader sees it, in headless Chromium at a 1,300 px window: it does not
    spill sideways (the claims table fits the width), and it holds its four parts — the
    claims, the tolerances, the inconsistencies and the figures — down a long page. (The
    PNG was looked at: docs/reproduction.md.)"""
    chromium()
    out, _ = reproduction
    png = tmp_path / "reproduction.png"
    width, height = screenshot(out / "index.html", png)
    assert width <= 1300
    assert height > 10_000
    assert png.stat().st_size > 100_000
    # the first screen holds text and tables, not a blank page (measured 2.9 % ink on the
    # report, 5.7 % on the reproduction; a blank page has none)
    assert 0.01 < inked(png) < 0.5
    page = (out / "index.html").read_text(encoding="utf-8")
    for part in ("Model tolerances", "Where the reference disagrees with itself", "Figures"):
        assert f"<h2>{part}" in page
