"""The reproduction's figures as drawn: one title each, no text under the title, legends
naming every line, the stall marked where the model flags it, the area sweeps smooth and
the opening loads drawn without vertical drops (issue 18)."""

from __future__ import annotations

import numpy as np
import pytest
from matplotlib.text import Text

from ramair.aero.parachute import ParachuteAero
from ramair.report import plots
from ramair.report.figures import FIGURES, RUNS, Models
from ramair.steady.design import LINES_PER_AREA, sweep_area
from ramair.steady.trim import brake_sweep
from tests.conftest import EXAMPLES

DRAW = {n: (caption, draw) for n, caption, draw in FIGURES}
OPENINGS = (56, 57)
AREA_SWEEPS = (18, 19, 20)


def _titled(number: int, models: Models):
    """The figure as `reproduce` makes it: drawn, given its one title, rendered."""
    caption, draw = DRAW[number]
    fig = draw(models)
    fig.suptitle(f"Fig {number}: {caption}", fontsize=10)
    fig.canvas.draw()
    return fig


@pytest.fixture(scope="module")
def models():
    return Models(EXAMPLES, "6dof")


@pytest.fixture(scope="module")
def figures(models):
    with plots.plt.rc_context({"figure.max_open_warning": 0}):  # all held for the module
        drawn = {n: _titled(n, models) for n in DRAW}
    yield drawn
    for fig in drawn.values():
        plots.plt.close(fig)


def _texts(fig):
    """Every visible, non-empty text of the figure but its title."""
    return [
        t
        for t in fig.findobj(Text)
        if t is not fig._suptitle and t.get_visible() and t.get_text().strip()
    ]


def _panels(fig) -> dict[tuple, list]:
    """The figure's axes grouped by place: a panel and its twins."""
    groups: dict[tuple, list] = {}
    for ax in fig.axes:
        groups.setdefault(tuple(np.round(ax.get_position().bounds, 6)), []).append(ax)
    return groups


@pytest.mark.parametrize("number", sorted(DRAW))
def test_every_figure_is_titled_once(figures, number):
    fig, caption = figures[number], DRAW[number][0]
    assert [t for t in fig.texts if t.get_text()] == [fig._suptitle]
    single = len(_panels(fig)) == 1
    for ax in fig.axes:
        for loc in ("left", "center", "right"):
            title = ax.get_title(loc)
            assert caption not in title and not title.startswith("Fig"), (number, title)
            # one panel: its title would be a second title; panels may be named
            assert not (single and title), (number, title)


@pytest.mark.parametrize("number", sorted(DRAW))
def test_no_text_under_the_title(figures, number):
    fig = figures[number]
    renderer = fig.canvas.get_renderer()
    title = fig._suptitle.get_window_extent(renderer)
    assert fig.bbox.contains(title.x0, title.y0) and fig.bbox.contains(title.x1, title.y1)
    for text in _texts(fig):
        box = text.get_window_extent(renderer)
        assert not title.overlaps(box), (number, text.get_text())


@pytest.mark.parametrize("number", OPENINGS)
def test_peak_labels_sit_inside_the_force_panel(figures, number):
    fig = figures[number]
    renderer = fig.canvas.get_renderer()
    force_panel = fig.axes[0]
    labels = [t for t in force_panel.texts if t.get_text().startswith("stage")]
    assert labels, number
    inside = force_panel.get_window_extent(renderer)
    for label in labels:
        box = label.get_window_extent(renderer)
        assert inside.y0 <= box.y0 and box.y1 <= inside.y1, (number, label.get_text())


@pytest.mark.parametrize("number", sorted(DRAW))
def test_legends_name_every_line_of_their_panel_and_its_twins(figures, number):
    for axes in _panels(figures[number]).values():
        named = {
            line.get_label()
            for ax in axes
            for line in ax.get_lines()
            if not line.get_label().startswith("_")
        }
        legends = [ax.get_legend() for ax in axes if ax.get_legend() is not None]
        listed = {t.get_text() for legend in legends for t in legend.get_texts()}
        assert named <= listed, (number, named - listed)
        assert len(legends) <= 1, number  # twins share one legend, not one each


@pytest.mark.parametrize("number", [n + 1 for n, _ in RUNS])
def test_response_legend_names_the_brakes_on_the_right_axis(figures, number):
    (legend,) = [ax.get_legend() for ax in figures[number].axes if ax.get_legend()]
    assert "brakes (right axis)" in {t.get_text() for t in legend.get_texts()}


@pytest.mark.parametrize("number", AREA_SWEEPS)
def test_area_sweeps_are_smooth(figures, number):
    (ax,) = figures[number].axes
    (line,) = ax.get_lines()
    ld = np.asarray(line.get_ydata(), dtype=float)
    # Rounding to whole lines made L/D rise where a line is dropped (one line in 9 at
    # 10 m² is 11 % of the line drag): unrounded, it falls steadily with area.
    assert np.all(np.diff(ld) < 0), number
    # On the figure's 60 areas (ln-spacing h = ln 100 / 59 ≈ 0.078), the smooth curve's
    # second difference is its curvature in ln S times h², 7.5e-4 at most here; a step of
    # one whole line gave up to 0.044. 5e-3 is 6× the first and 1/9 of the second.
    assert np.max(np.abs(np.diff(ld, 2))) < 5e-3, number


def test_unrounded_lines_agree_with_whole_lines_where_the_count_is_whole(models):
    basic = models.system("basic-300m2")
    S = np.array([9.0, 36.0, 270.0]) / LINES_PER_AREA  # 9, 36 and 270 lines exactly
    whole = sweep_area(basic, S, CL=0.5, inlet_height=0.08)
    unrounded = sweep_area(basic, S, CL=0.5, inlet_height=0.08, continuous_lines=True)
    np.testing.assert_allclose(unrounded.L_D, whole.L_D, rtol=1e-12)
    np.testing.assert_array_equal(unrounded.line_count, [9, 36, 270])


def _pieces(ax):
    """(x, is dashed) of the axes' curve pieces, grouped by colour."""
    by_colour: dict[str, list] = {}
    for line in ax.get_lines():
        if line.get_linestyle() in ("-", "--") and np.size(line.get_xdata()) > 1:
            by_colour.setdefault(line.get_color(), []).append(
                (np.asarray(line.get_xdata(), dtype=float), line.get_linestyle() == "--")
            )
    return by_colour


def test_lift_curves_are_dashed_beyond_the_models_stall(figures, models):
    (ax,) = figures[15].axes
    base = models.system("basic-300m2")
    stall = np.degrees(ParachuteAero.from_system(base, aspect_ratio=3.0).stall_angle())
    dashed_curves = 0
    for pieces in _pieces(ax).values():
        dashed = [x for x, d in pieces if d]
        solid = [x for x, d in pieces if not d]
        if not dashed:  # the wing alone, which has no stall in its model
            continue
        dashed_curves += 1
        assert all(x.min() >= stall - 1e-9 for x in dashed)
        assert all(x.max() <= stall + 1e-9 for x in solid)
        assert np.isclose(max(x.max() for x in solid), stall)  # the pieces meet at the stall
    assert dashed_curves == 5  # every R/b


class StallingBrakes(Models):
    """The examples with brakes that lower the stall by their whole flap incidence, so the
    standard system's trim passes the stall near 47° of brakes."""

    def system(self, name):
        return super().system(name).with_changes(brakes={"stall_shift": 1.0})


def test_brake_sweep_is_dashed_exactly_where_the_trim_is_stalled():
    stalling = StallingBrakes(EXAMPLES, "6dof")
    fig = _titled(31, stalling)
    (ax,) = fig.axes
    sweep = brake_sweep(
        stalling.system("standard-300m2"), np.radians(np.linspace(0, 90, 31)), 400.0
    )
    d = np.degrees(sweep.brakes)
    stalled = np.array([t.stalled for t in sweep.trims])
    assert stalled.any() and not stalled.all()  # the case this test is about
    curves = _pieces(ax)
    assert len(curves) == 3  # C_L, C_D, L/D
    for pieces in curves.values():
        dashed = np.concatenate([x for x, is_dashed in pieces if is_dashed])
        solid = np.concatenate([x for x, is_dashed in pieces if not is_dashed])
        # every sampled trim is drawn dashed if and only if the model flags it stalled
        assert set(d[stalled]) <= set(dashed) and not set(d[stalled]) & set(solid)
        assert set(d[~stalled]) <= set(solid) and not set(d[~stalled]) & set(dashed)
        # and the two meet once, between the last unstalled and the first stalled trim
        assert d[~stalled].max() < solid.max() == dashed.min() < d[stalled].min()
    legend = ax.get_legend()
    assert legend.get_title().get_text() == plots.BEYOND_STALL
    plots.plt.close(fig)


@pytest.mark.parametrize("number", OPENINGS)
def test_open_fraction_axis_ends_at_one(figures, number):
    (axis,) = [ax for ax in figures[number].axes if ax.get_ylabel() == "open fraction of S0"]
    assert axis.get_ylim() == (0.0, 1.0)


@pytest.mark.parametrize(("number", "which"), [(56, "mc4"), (57, "ars")])
def test_opening_force_has_no_vertical_drop(figures, models, number, which):
    opening = models.mc4_opening if which == "mc4" else models.ars_opening
    (force,) = [line for line in figures[number].axes[0].get_lines() if line.get_label()[0] != "_"]
    t = np.asarray(force.get_xdata(), dtype=float)
    f = np.asarray(force.get_ydata(), dtype=float)
    drawn = np.isfinite(t) & np.isfinite(f)
    # every recorded force is drawn (the steps of the force law are the model's, not hidden)
    np.testing.assert_allclose(f[drawn] * 1000.0, opening.history.force, rtol=1e-12)
    # no segment joins two rows at one time: a step is a break, not a vertical line
    joined = drawn[:-1] & drawn[1:]
    assert not np.any(joined & (np.diff(t) == 0.0)), number
    assert np.all(np.diff(t[drawn]) >= 0.0)
    # the model does step (so the breaks are there for a reason): the largest at full open
    same_time = np.flatnonzero(np.diff(opening.history.t) == 0.0)
    steps = np.abs(np.diff(opening.history.force)[same_time])
    assert steps.max() > 0.3 * opening.history.force[same_time].max()
