"""`ramair report`: a self-contained design report that renders in a real browser."""

from __future__ import annotations

import re
from html.parser import HTMLParser

import numpy as np
import pytest

from ramair.errors import AnalysisError, InputError
from ramair.mission import load_mission, plan
from ramair.report import plots
from ramair.report.design import SECTIONS, _distinct_curves, _reason
from ramair.steady.trim import brake_sweep
from ramair.system import load_system
from tests.conftest import EXAMPLES, example
from tests.report.browser import chromium, inked, render, screenshot
from tests.test_cli import ramair

FLOWN = EXAMPLES / "missions" / "standard-25000ft-flown.toml"
#: A result's key as code spells it, as a whole cell (L_D, alpha_deg) or inside one
#: (normal_force, dCm_dalpha); not a symbol's subscript in a label ("manoeuvring height h_m").
RAW_KEY = re.compile(r"[A-Za-z0-9]+(?:_[A-Za-z0-9]+)+")
RAW_WORD = re.compile(r"\b[A-Za-z]{2,}(?:_[A-Za-z0-9]{2,})+\b")


def raw(cell: str) -> bool:
    return bool(RAW_KEY.fullmatch(cell.strip()) or RAW_WORD.search(cell))


#: The "field = value:" an InputError's text starts with.
ERROR_PREFIX = re.compile(r"\b\w+ = [-\w.']+:")


@pytest.fixture(scope="module")
def report_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("report") / "report.html"
    result = ramair(
        "report", example("standard-300m2"), "-o", path,
        "--deploy-speed", "60", "--deploy-altitude", "1000", "--mission", FLOWN,
    )  # fmt: skip
    assert result.returncode == 0, result.stderr
    return path


@pytest.fixture(scope="module")
def report(report_file):
    chromium()
    return report_file, render(report_file)


class Tables(HTMLParser):
    """Every table of a page as (section id, headers, rows of cell texts)."""

    def __init__(self, text: str):
        super().__init__()
        self.tables, self._section, self._cell = [], None, None
        self.feed(text)

    def handle_starttag(self, tag, attrs):
        if tag == "section":
            self._section = dict(attrs).get("id")
        elif tag == "table":
            self.tables.append((self._section, [], []))
        elif tag == "tr" and self.tables:
            self.tables[-1][2].append([])
        elif tag in ("th", "td"):
            self._cell = (tag, [])

    def handle_data(self, data):
        if self._cell is not None:
            self._cell[1].append(data)

    def handle_endtag(self, tag):
        if tag in ("th", "td") and self._cell is not None:
            kind, parts = self._cell
            _, headers, rows = self.tables[-1]
            (headers if kind == "th" else rows[-1]).append("".join(parts))
            self._cell = None


def tables(path) -> list[tuple[str, list[str], list[list[str]]]]:
    return [(s, h, [r for r in rows if r]) for s, h, rows in Tables(path.read_text()).tables]


def section_text(path, key: str) -> str:
    text = path.read_text()
    start = text.index(f'<section id="{key}">')
    return text[start : text.index("</section>", start)]


def decimals(cell: str) -> int | None:
    """The decimal places of a number as a table shows it; None for text."""
    m = re.fullmatch(r"-?\d+(?:\.(\d+))?", cell.strip())
    return None if m is None else len(m.group(1) or "")


def test_report_renders_without_errors(report):
    _, shown = report
    assert shown["console_errors"] == [] and shown["page_errors"] == []
    assert shown["failed_requests"] == []


def test_every_section_has_its_figure_and_it_is_not_empty(report):
    _, shown = report
    assert shown["sections"] == list(SECTIONS)
    with_figures = {i["section"] for i in shown["images"]}
    assert with_figures == set(SECTIONS)  # the PADS page too, given a mission
    for image in shown["images"]:
        assert image["complete"] and image["width"] > 200 and image["height"] > 100, image


def test_report_is_self_contained(report):
    path, shown = report
    text = path.read_text()
    assert all(i["src"].startswith("data:image/png;base64,") for i in shown["images"])
    assert "<script" not in text and "http://" not in text and "https://" not in text


def test_report_without_deployment_says_how_to_ask(tmp_path):
    path = tmp_path / "r.html"
    assert ramair("report", example("small-36m2"), "-o", path).returncode == 0
    assert "--deploy-speed" in path.read_text() and "--mission MISSION" in path.read_text()


def test_the_pads_page_shows_the_plan_in_numbers_with_units(report):
    path, _ = report
    text = path.read_text()
    pads = text[text.index('<section id="mission">') :]
    p = plan(load_mission(FLOWN))
    data = p.to_dict()
    for q in p.shown_quantities():
        row = f'<td class="text">{q.label}</td><td class="">{q.format(q.value(data))}</td>'
        assert row.replace("−", "−") in pads.replace("&#x27;", "'"), q.label
    assert f"in reach with {p.margin:.0f} m to spare" in pads
    assert "braking extends the reach" in pads and "no-penetration bands" in pads
    assert "not built yet" not in text


@pytest.mark.parametrize(
    ("args", "expected"),
    [
        (["--deploy-speed", "60"], "together"),
        (["--deploy-speed", "-5", "--deploy-altitude", "1000"], "speed = -5.0"),
        (["-o", "/nonexistent/folder/r.html"], "its folder does not exist"),
        (["--mission", "/nonexistent/m.toml"], "--mission = '/nonexistent/m.toml': cannot be read"),
        (["--headwind", "150"], "--headwind = 150.0: must be between -100 and 100 m/s"),
        (["--headwind", "nan"], "--headwind = nan: must be between -100 and 100 m/s"),
    ],
)
def test_report_bad_input_exits_2(tmp_path, args, expected):
    if "-o" not in args:
        args = [*args, "-o", tmp_path / "r.html"]
    result = ramair("report", example("standard-300m2"), *args)
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and expected in lines[0]
    assert not (tmp_path / "r.html").exists()


def test_the_tables_speak_in_labels_and_units_not_keys(report_file):
    every = tables(report_file)
    assert {s for s, _, _ in every} >= {"geometry", "drag", "glide", "trim", "brakes", "turns"}
    for section, headers, rows in every:
        cells = [*headers, *(row[0] for row in rows)]  # headings and the quantities named
        assert not [c for c in cells if raw(c)], (section, cells)
    trim = next((h, rows) for s, h, rows in every if s == "trim")
    assert trim[0] == ["quantity", "value", "unit"]
    named = {row[0]: row[2] for row in trim[1]}
    assert named["angle of attack α"] == "deg" and named["static stability dCM/dα"] == "1/rad"
    assert named["lift-to-drag ratio L/D"] == ""


def test_whole_numbers_are_shown_whole(report_file):
    geometry = next(rows for s, _, rows in tables(report_file) if s == "geometry")
    value = {row[0]: row[1] for row in geometry}
    assert value["lines n"] == "270" and value["mass (payload + canopy)"] == "5229"
    for section, headers, rows in tables(report_file):
        if headers[:2] == ["quantity", "value"]:  # one value a row: no column to line up with
            assert not [r for r in rows if re.fullmatch(r"-?\d+\.0+", r[1])], section


def test_each_column_keeps_one_number_format(report_file):
    for section, headers, rows in tables(report_file):
        if headers[:2] == ["quantity", "value"]:
            continue
        for j, heading in enumerate(headers):
            places = {decimals(row[j]) for row in rows} - {None}
            assert len(places) <= 1, (section, heading, [row[j] for row in rows])


def test_the_turn_section_says_in_a_sentence_why_the_sweep_stops(report_file):
    turns = section_text(report_file, "turns")
    for raw in ("Traceback", "Error(", "Error:", "asym_deg"):
        assert raw not in turns
    assert not ERROR_PREFIX.search(turns)
    assert "The sweep stops at δ = 36°: no steady turn there — the turn needs more " in turns
    assert "From δ = 14° the turn is past the spiral boundary of §8.3" in turns


def test_raw_keys_are_told_from_labels():
    for key in ("alpha_deg", "L_D", "dCm_dalpha", "normal_force", "anhedral_deg"):
        assert raw(key)
    for label in ("angle of attack α", "L/D", "dCM/dα (1/rad)", "manoeuvring height h_m"):
        assert not raw(label)


def test_a_failure_reads_as_its_reason():
    stop = InputError(
        "asym_deg", 36.0, "the turn needs more centripetal acceleration than g: no steady turn"
    )
    assert _reason(stop) == "the turn needs more centripetal acceleration than g"
    no_yaw = AnalysisError(
        "no turn: deflecting one side by 5° adds no drag, so eq (19) gives no yaw"
    )
    assert _reason(no_yaw) == "deflecting one side by 5° adds no drag, so eq (19) gives no yaw"


def _fig36_lines(figure):
    (ax,) = [a for a in figure.axes if a.get_title().startswith("Fig 36")]
    return [line.get_label() for line in ax.get_lines()]


@pytest.mark.parametrize(("headwind", "curves"), [
    (0.0, ["over the ground = through the air"]),
    (10.0, ["over the ground", "through the air"]),
])  # fmt: skip
def test_the_brake_figure_draws_each_glide_curve_once(headwind, curves):
    sweep = brake_sweep(load_system(example("small-36m2")), np.radians([0, 45, 90]), 400, headwind)
    figure = plots.brake_sweep_figure(sweep)
    try:
        _distinct_curves(figure)
        assert _fig36_lines(figure) == curves
    finally:
        plots.plt.close(figure)


def test_a_head_wind_gives_the_glide_over_the_ground(tmp_path):
    path = tmp_path / "r.html"
    result = ramair("report", example("small-36m2-clarky-section"), "--headwind", "5", "-o", path)
    assert result.returncode == 0, result.stderr
    brakes = next((h, rows) for s, h, rows in tables(path) if s == "brakes")
    assert "γ ground (deg)" in brakes[0] and "u ground (m/s)" in brakes[0]
    col = {h: j for j, h in enumerate(brakes[0])}
    for row in brakes[1]:
        value = {h: float(row[j]) for h, j in col.items() if h != "stalled"}
        # the ground speed is the airspeed less the wind, both shown to 0.01 m/s
        assert value["u ground (m/s)"] == pytest.approx(value["u (m/s)"] - 5.0, abs=0.011)
        # and the glide over the ground is steeper than through the air, γ = atan(1/(L/D))
        assert value["γ ground (deg)"] > np.degrees(np.arctan(1 / value["L/D"]))
    assert "5 m/s head wind" in section_text(path, "brakes")
    assert "computed by the panel method (§3.2): Clark Y 18 %, open nose 0.14c" in path.read_text()


def test_the_front_view_measures_depth_down_without_a_double_negative():
    """The front view's vertical axis is the depth below the canopy's crown: positive
    values, drawn downward (the axis inverted), the payload at the line length."""
    from ramair.report.design import front_view
    from ramair.report.plots import plt
    from ramair.system import load_system

    system = load_system(example("standard-300m2"))
    fig = front_view(system)
    ax = fig.axes[0]
    assert "depth below" in ax.get_ylabel() and ax.yaxis_inverted()
    payload = next(line for line in ax.get_lines() if line.get_label() == "payload")
    assert payload.get_ydata()[0] == pytest.approx(system.line_length)
    arc = next(line for line in ax.get_lines() if line.get_label().startswith("canopy arc"))
    assert min(arc.get_ydata()) == pytest.approx(0.0) and max(arc.get_ydata()) > 0.0
    plt.close(fig)


def test_the_report_is_screenshotted(report_file, tmp_path):
    """The report as a reader sees it, full page in headless Chromium at a 1,300 px window:
    it does not spill sideways, and every section is on it. (The PNG was looked at.)"""
    chromium()
    png = tmp_path / "report.png"
    width, height = screenshot(report_file, png)
    assert width <= 1300 and height > 5_000
    assert png.stat().st_size > 100_000
    # the first screen holds text and tables, not a blank page (measured 2.9 % ink on the
    # report, 5.7 % on the reproduction; a blank page has none)
    assert 0.01 < inked(png) < 0.5
    text = report_file.read_text(encoding="utf-8")
    for key in SECTIONS:
        assert f'<section id="{key}">' in text


def test_the_polars_mark_the_stall_and_the_largest_unstalled_lift_to_drag():
    """Every polar curve is solid up to the canopy's stall and dashed beyond it; the
    largest L/D marked is the largest within the unstalled range, and the larger value of
    the stalled polar is named as beyond the stall."""
    from ramair.aero.table import system_aero
    from ramair.report.design import polar_figure
    from ramair.report.plots import plt
    from ramair.system import load_system

    system = load_system(example("standard-300m2"))
    stall = np.degrees(float(system_aero(system).stall_angle(0.0)))
    fig = polar_figure(system)
    for ax in fig.axes:
        for line in ax.get_lines():
            x = np.asarray(line.get_xdata(), dtype=float)
            if line.get_linestyle() == "-" and x.size > 2:
                assert x.max() <= stall + 1e-9
            if line.get_linestyle() == "--":
                assert x.min() >= stall - 1e-9
    ax2 = fig.axes[1]
    best = next(line for line in ax2.get_lines() if "unstalled" in line.get_label())
    assert best.get_xdata()[0] <= stall
    curve = [ln for ln in ax2.get_lines() if ln.get_linestyle() in ("-", "--")]
    # the marker is the largest of exactly the points the solid curve draws (the point
    # interpolated onto the stall included), whatever the last bit of a grid point at it
    unstalled = max(max(ln.get_ydata()) for ln in curve if ln.get_linestyle() == "-")
    assert best.get_ydata()[0] == pytest.approx(unstalled, rel=1e-12)
    assert any("beyond the stall" in ln.get_label() for ln in ax2.get_lines())
    plt.close(fig)


@pytest.mark.parametrize("nudge", [-1e-15, 0.0, 1e-15])
def test_the_largest_unstalled_point_does_not_hang_on_the_last_bit_at_the_stall(nudge):
    """A grid point at the stall to rounding: whichever side its margin's last bit puts it,
    the largest unstalled value is the same (the stall point itself, interpolated or not)."""
    from ramair.report.plots import largest_unstalled

    x = np.linspace(0.0, 10.0, 11)
    y = x.copy()  # rising through the stall at x = 5: the largest unstalled is y(5) = 5
    margin = x - 5.0
    margin[5] = nudge
    bx, by = largest_unstalled(x, y, margin)
    assert (bx, by) == pytest.approx((5.0, 5.0), abs=1e-12)
