"""`ramair report`: a design report for any system — one self-contained HTML page."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from ramair.aero.model import polar
from ramair.aero.summary import SystemSummary, system_summary
from ramair.aero.table import system_aero
from ramair.dynamics.model import DynamicsModel
from ramair.dynamics.modes import Mode, modes
from ramair.errors import InputError, RamairError
from ramair.inflation import Deployment, Reefing, StagePeak, inflate
from ramair.quantities import Quantity, quantity, whole
from ramair.report import html as H
from ramair.report import plots
from ramair.steady.design import DragBreakdown, drag_breakdown
from ramair.steady.glide import DESIGN_CL, GlideResult, glide, wing_loading_chart
from ramair.steady.trim import (
    BrakeSweep,
    TrimResult,
    brake_sweep,
    check_headwind,
    moment_curves,
    trim,
)
from ramair.steady.turn import TurnResult, steady_turn
from ramair.system import G0, System

plt = plots.plt
SECTIONS = (
    "geometry",
    "polars",
    "drag",
    "glide",
    "trim",
    "brakes",
    "modes",
    "turns",
    "opening",
    "mission",
)
#: The drag items of eqs (5)–(7) (and a measured canopy's parts) in words.
DRAG_ITEMS = {
    "airfoil": "section profile (airfoil)",
    "roughness": "surface roughness",
    "inlet": "inlet (0.5·h/c)",
    "stabiliser": "stabilisers",
    "induced": "induced",
    "normal_force": "normal force (low aspect ratio, eq 2)",
    "brakes": "brakes",
    "lines": "suspension lines (eq 6)",
    "store": "store (payload)",
    "canopy": "canopy (measured table)",
    "total": "total",
}
#: Short column headings for the report's tables, by result key (the results' own labels
#: are written for one-value tables and would make columns too wide).
HEADINGS = {
    "altitude": "altitude",
    "gamma_deg": "γ",
    "V": "V",
    "u": "u",
    "w": "w",
    "density": "ρ",
    "stalled": "stalled",
    "turn_rate_deg_s": "rate r",
    "bank_deg": "bank φ",
    "centripetal_m_s2": "u·r",
    "spiral_boundary_exceeded": "past the spiral boundary",
}
ALTITUDE = quantity("altitude", "altitude", "m", 0)
STALLED = quantity("stalled", "stalled")
ASYMMETRIC = quantity("asym_deg", "one side's deflection δ", "deg", 0, "δ")
#: The smallest drag item the breakdown's table shows: half its last digit (CD to 4 places).
SMALLEST_CD = 0.5e-4
#: The brake sweep's table shows every third of its 19 deflections, 0 to full brakes.
BRAKE_STEPS, BRAKE_ROWS_EVERY = 19, 3


@dataclass(frozen=True)
class Opening:
    """Deployment conditions for the report's opening-load section."""

    deployment: Deployment
    method: str = "added-mass"
    reefing: Reefing | None = None


def _fig(xlabel, ylabel, size=(7.5, 4.6)):
    fig, ax = plt.subplots(figsize=size)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    return fig, ax


def _section(key: str, title: str, parts: list[str]) -> str:
    return f'<section id="{key}"><h2>{H.esc(title)}</h2>{"".join(parts)}</section>'


def _note(text: str) -> str:
    return f'<p class="note">{H.esc(text)}</p>'


def _value_table(data: dict, quantities) -> str:
    """One quantity a row: its label, its value as the quantity formats it, its unit."""
    rows = [(q.label, q.format(whole(q.value(data))), q.unit) for q in quantities]
    return H.table(("quantity", "value", "unit"), rows, (0, 2))


def _column(q: Quantity) -> Quantity:
    return replace(q, heading=HEADINGS.get(q.key, q.heading))


def _rows_table(records: list[dict], columns, text_keys=()) -> str:
    """One record a row, one quantity a column headed by its short name and unit; each
    column in its quantity's one format, so that its numbers line up."""
    columns = [_column(q) for q in columns]
    rows = [[q.format(q.value(r)) for q in columns] for r in records]
    text = tuple(i for i, q in enumerate(columns) if q.key in text_keys)
    return H.table([q.column for q in columns], rows, text)


def _reason(exc: RamairError) -> str:
    """Why an analysis failed, as a clause for a sentence that names what was asked: an
    InputError's reason without its "field = value:" (the sentence gives the value), and
    without a closing "no (steady) turn" that the sentence already says."""
    text = exc.allowed if isinstance(exc, InputError) else str(exc)
    parts = [p for p in text.split(": ") if p.strip().lower() not in ("no turn", "no steady turn")]
    return ": ".join(parts).rstrip(". ") or text


def _distinct_curves(fig) -> None:
    """Draw each curve once: a line that retraces an earlier one of its axes (in still air
    the glide over the ground is the glide through the air) is removed and its label joined
    to the earlier one's, so the legend says the two are the same curve."""
    for ax in fig.axes:
        kept, merged = [], False
        for line in list(ax.get_lines()):
            x, y = np.asarray(line.get_xdata(), float), np.asarray(line.get_ydata(), float)
            twin = next(
                (
                    k
                    for k in kept
                    if np.shape(k.get_xdata()) == x.shape
                    and np.allclose(k.get_xdata(), x)
                    and np.allclose(k.get_ydata(), y)
                ),
                None,
            )
            if twin is None:
                kept.append(line)
                continue
            if not line.get_label().startswith("_"):
                twin.set_label(f"{twin.get_label()} = {line.get_label()}")
            line.remove()
            merged = True
        if merged and ax.get_legend() is not None:
            ax.legend(fontsize=8)


def _geometry(system: System, source: str | None) -> str:
    summary = system_summary(system)
    return _section(
        "geometry",
        "Geometry, section data and the wing model",
        [
            _value_table(summary.derived, SystemSummary.QUANTITIES),
            _note(_capital(source or summary.source_note) + "."),
            H.embedded_figure(front_view(system), "Front view: span, arc, lines"),
        ],
    )


def front_view(system: System):
    """The canopy's arc, the lines and the payload seen from ahead: the depth below the
    crown measured positive and drawn downward (no negative heights)."""
    fig, ax = _fig("span position (m)", "depth below the canopy's crown (m)", (7.5, 3.8))
    b, R = system.canopy.span, system.line_length
    beta = system.anhedral
    y = np.linspace(-b / 2, b / 2, 41)
    rad = b / (2 * beta) if beta > 0 else np.inf
    z = rad - np.sqrt(np.maximum(rad**2 - y**2, 0.0)) if np.isfinite(rad) else 0 * y
    ax.plot(y, z, lw=3, label="canopy arc (anhedral)")
    for yy, zz in ((y[0], z[0]), (y[-1], z[-1]), (0.0, 0.0)):
        ax.plot([yy, 0.0], [zz, R], color="0.5", lw=0.8)
    ax.plot(0.0, R, "s", ms=9, label="payload")
    ax.set_aspect("equal")
    ax.invert_yaxis()
    ax.legend(fontsize=8)
    return fig


def _capital(text: str) -> str:
    return text[:1].upper() + text[1:]


def _polars(system: System) -> str:
    fig = polar_figure(system)
    return _section(
        "polars", "Polars (§3–4)", [H.embedded_figure(fig, "System lift, drag and L/D")]
    )


def polar_figure(system: System):
    """C_L, C_D and L/D against α, dashed beyond the canopy's stall (eqs (1)–(7) hold
    before it only); the largest L/D marked within the unstalled range, and the larger
    one a stalled polar would promise named as beyond the stall."""
    aero = system_aero(system)
    a = np.radians(np.linspace(-6.0, 16.0, 89))
    p = polar(aero, a)
    stall = float(aero.stall_angle(0.0))
    margin = a - stall
    deg = np.degrees(a)
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.4))
    plots.plot_stall(ax1, deg, p.CL, margin, label="$C_L$")
    plots.plot_stall(ax1, deg, p.CD, margin, label="$C_D$")
    plots.plot_stall(ax2, deg, p.L_D, margin, label="L/D", color="C2")
    best_x, best = plots.largest_unstalled(deg, p.L_D, margin)
    ax2.plot(best_x, best, "o", color="C2", label=f"largest L/D {best:.2f}, unstalled")
    beyond = int(np.argmax(p.L_D))
    if margin[beyond] > 0 and p.L_D[beyond] > best:
        ax2.plot(
            deg[beyond], p.L_D[beyond], "o", mfc="none", color="C2",
            label=f"{p.L_D[beyond]:.2f} beyond the stall (the model does not hold)",
        )  # fmt: skip
    for ax in (ax1, ax2):
        ax.axvline(np.degrees(stall), color="0.4", ls=":", lw=1)
        ax.set_xlabel("angle of attack α (deg)")
        ax.grid(True, alpha=0.3)
    ax1.set_ylabel("coefficient")
    ax2.set_ylabel("L/D")
    ax1.legend(fontsize=8, title=f"stall at α {np.degrees(stall):.1f}° (dotted); dashed beyond")
    ax2.legend(fontsize=8)
    return fig


def _drag(system: System) -> str:
    b = drag_breakdown(system, DESIGN_CL)
    named = [
        {**r, "item": DRAG_ITEMS.get(r["item"], r["item"].replace("_", " "))} for r in b.records()
    ]
    # Items that add nothing (no stabilisers, brakes off) would only lengthen the table, and
    # one below its last digit would read as 0.0000: that one is named under the table.
    records = [r for r in named if r["CD"] >= SMALLEST_CD]
    small = [r for r in named if 0 < r["CD"] < SMALLEST_CD]
    items = records[:-1]
    fig, ax = _fig("drag coefficient CD", "", (7.5, 0.5 + 0.45 * len(items)))
    ax.barh([r["item"] for r in items], [r["CD"] for r in items], color="C0")
    ax.invert_yaxis()
    return _section(
        "drag",
        f"Drag breakdown at CL {DESIGN_CL:g} (§4.5)",
        [
            _rows_table(records, DragBreakdown.COLUMNS, text_keys=("item",)),
            f"<p>{H.esc(f'L/D {b.L_D:.3f} at α {math.degrees(b.alpha):.2f}°.')}</p>",
            *(
                _note(f"Not in the table: {r['item']}, CD {r['CD']:.6f} (below 0.0001).")
                for r in small
            ),
            H.embedded_figure(fig, "Where the drag comes from"),
        ],
    )


def _glide(system: System, altitude: float) -> str:
    hs = np.array([0.0, altitude, 3000.0, 6000.0])
    data = glide(system, CL=DESIGN_CL, altitude=hs).to_dict()
    records = [{k: v[i] for k, v in data.items() if isinstance(v, list)} for i in range(hs.size)]
    shown = {q.key: q for q in GlideResult.QUANTITIES}
    columns = [ALTITUDE, *(shown[k] for k in ("V", "u", "w", "gamma_deg", "density"))]
    loading = np.linspace(1.0, 25.0, 49)
    lds = np.array([2.5, 3.0, 3.5, 4.0])
    chart = wing_loading_chart(loading, lds, CL=DESIGN_CL)
    fig, ax = _fig("wing loading (kg/m²)", "speed (m/s)")
    for j, ld in enumerate(lds):
        (line,) = ax.plot(loading, chart.u[:, j], label=f"u, L/D {ld:g}")
        ax.plot(loading, chart.w[:, j], "--", color=line.get_color(), lw=1)
    ax.axvline(system.wing_loading, color="k", lw=1, ls=":", label="this system")
    ax.legend(fontsize=8)
    return _section(
        "glide",
        f"Steady glide at CL {DESIGN_CL:g} (§5)",
        [
            _rows_table(records, columns),
            H.embedded_figure(
                fig, "Fig 22 for this system: speeds against wing loading (dashed: w)"
            ),
        ],
    )


def _trim(system: System, altitude: float, headwind: float) -> str:
    mu = system.rigging.angle
    rig = np.radians(np.round(np.degrees(mu)) + np.array([-3.0, 0.0, 3.0, 6.0]))
    wind = f", {headwind:g} m/s head wind" if headwind else ""
    title = f"Pitching moment and trim at {altitude:g} m{wind} (§6)"
    try:
        curves = moment_curves(system, rig)
    except RamairError as e:  # no pitching moment (no canopy.cm0): the rest still reads
        return _section("trim", title, [_note(f"No pitching moment curves: {_reason(e)}.")])
    parts = [
        H.embedded_figure(
            plots.moment_curves_figure(curves),
            "the system's pitching moment about c/4 against α (eq 16)",
        )
    ]
    try:
        t = trim(system, 0.0, altitude, headwind)
    except RamairError as e:
        parts.insert(0, _note(f"No trim at {altitude:g} m with the brakes off: {_reason(e)}."))
    else:
        shown = [*TrimResult.QUANTITIES, *(TrimResult.HEADWIND_QUANTITIES if headwind else ())]
        parts[:0] = [
            _value_table(t.to_dict(), shown),
            *(_note(_capital(w) + ".") for w in t.warnings),
        ]
    return _section("trim", title, parts)


def _brakes(system: System, altitude: float, headwind: float) -> str:
    wind = f", {headwind:g} m/s head wind" if headwind else ""
    title = f"Brakes at {altitude:g} m{wind} (§6.2)"
    brakes = np.linspace(0.0, system.brakes.max, BRAKE_STEPS)
    try:
        sweep = brake_sweep(system, brakes, altitude, headwind)
    except RamairError as e:  # no pitching moment, so no trim at any deflection
        return _section("brakes", title, [_note(f"No brake sweep: {_reason(e)}.")])
    records = [r for r in sweep.records() if r.get("trimmed", True)][::BRAKE_ROWS_EVERY]
    shown = {q.key: q for q in BrakeSweep.COLUMNS}
    columns = [shown[k] for k in ("brakes_deg", "alpha_deg", "L_D", "u", "w")]
    if headwind:
        columns += TrimResult.HEADWIND_QUANTITIES
    columns.append(STALLED)
    figure = plots.brake_sweep_figure(sweep)
    _distinct_curves(figure)
    caption = "Trim against brake deflection"
    if not headwind:
        caption += (
            "; in still air the glide over the ground is the glide through the air "
            "(a head wind, ramair report --headwind, separates them)"
        )
    parts = [_rows_table(records, columns, text_keys=("stalled",))]
    failed = [f"{r['brakes_deg']:.0f}°" for r in sweep.records() if not r.get("trimmed", True)]
    if failed:
        parts.append(_note(f"No trim at brakes {', '.join(failed)}."))
    # beyond the stall, no penetration (— in the γ ground column): said in words
    parts += [_note(_capital(w) + ".") for w in sweep.warnings()]
    parts.append(H.embedded_figure(figure, caption))
    return _section("brakes", title, parts)


def _modes(system: System, altitude: float) -> str:
    title = f"Linear modes at {altitude:g} m (§7–8)"
    try:
        model = DynamicsModel.from_system(system, altitude)
    except RamairError as e:
        return _section("modes", title, [_note(f"No linear modes: {_reason(e)}.")])
    states = (("no brakes", 0.0), ("full brakes", system.brakes.max))
    records, points, notes = [], [], []
    for label, brake in states:
        try:
            result = modes(model, brake, altitude)
        except RamairError as e:
            notes.append(_note(f"No linear modes with {label}: {_reason(e)}."))
            continue
        for m in result.modes:
            records.append({"state": label, **m.to_row()})
            points.append((label, m.eigenvalue))
    fig, ax = _fig("real part σ (1/s)", "imaginary part ω (rad/s)")
    for label, marker in (("no brakes", "o"), ("full brakes", "x")):
        ev = [complex(p) for lab, p in points if lab == label]
        ax.plot([e.real for e in ev], [e.imag for e in ev], marker, ls="none", label=label)
    ax.axvline(0.0, color="0.4", lw=0.8)
    ax.legend(fontsize=8)
    columns = (quantity("state", "state"), *Mode.COLUMNS)
    return _section(
        "modes",
        title,
        [
            _rows_table(records, columns, text_keys=("state", "name", "eigenvalue_text")),
            *notes,
            H.embedded_figure(fig, "Eigenvalues of the linearised 6-DOF"),
        ],
    )


def _turns(system: System, altitude: float) -> str:
    title = f"Steady turns at {altitude:g} m, eqs (19)–(20)"
    deltas = np.radians(np.linspace(2.0, 40.0, 20))
    turns, notes = [], []
    for d in deltas:
        try:
            turns.append(steady_turn(system, d, altitude))
        except RamairError as e:  # past the deflection where a steady turn exists
            if not turns:  # not even the smallest deflection: nothing to tabulate or draw
                return _section("turns", title, [_note(f"No steady turn: {_reason(e)}.")])
            notes.append(
                f"The sweep stops at δ = {math.degrees(d):.0f}°: no steady turn there — "
                f"{_reason(e)}."
            )
            break
    deltas = deltas[: len(turns)]
    fig, ax = _fig("one side's deflection δ (deg)", "turn rate (deg/s), bank (deg)")
    ax.plot(np.degrees(deltas), [math.degrees(t.turn_rate) for t in turns], label="turn rate")
    ax.plot(np.degrees(deltas), [math.degrees(t.bank) for t in turns], label="bank")
    spiral = [t.spiral_boundary_exceeded for t in turns]
    if any(spiral):
        first = np.degrees(deltas[int(np.argmax(spiral))])
        ax.axvspan(
            first, np.degrees(deltas[-1]), color="0.88", zorder=0, label="u·r > 4 m/s² (§8.3)"
        )
        notes.insert(
            0,
            f"From δ = {first:.0f}° the turn is past the spiral boundary of §8.3 (u·r > 4 m/s²): "
            "sustained, it risks spiral divergence.",
        )
    ax.legend(fontsize=8)
    shown = {q.key: q for q in TurnResult.QUANTITIES}
    keys = (
        "turn_rate_deg_s",
        "radius_m",
        "bank_deg",
        "centripetal_m_s2",
        "spiral_boundary_exceeded",
    )
    columns = [ASYMMETRIC, *(shown[k] for k in keys)]
    records = [t.to_dict() for t in turns[::4]]
    return _section(
        "turns",
        title,
        [
            _rows_table(records, columns, text_keys=("spiral_boundary_exceeded",)),
            *(_note(n) for n in notes),
            H.embedded_figure(fig, "Turn rate and bank against one side's deflection"),
        ],
    )


def _opening(system: System, opening: Opening | None) -> str:
    title = "Opening loads (§9)"
    if opening is None:
        return _section(
            "opening",
            title,
            [
                '<p class="note">No deployment conditions given (ramair report FILE '
                "--deploy-speed V --deploy-altitude H).</p>"
            ],
        )
    o = inflate(system, opening.deployment, opening.method, opening.reefing)
    cols = o.history.columns(o.mass)
    d = opening.deployment
    summary = (
        f"{opening.method} method, {d.speed:g} m/s at {d.altitude:g} m: inflation factor "
        f"{o.inflation_factor:.3f}; fully open at {o.full_open_time:.2f} s at "
        f"{o.final_speed:.1f} m/s, {math.degrees(o.final_angle):.0f}° below the horizontal; "
        f"height lost {o.height_lost:.0f} m."
    )
    return _section(
        "opening",
        title,
        [
            f"<p>{H.esc(summary)}</p>",
            _rows_table([p.to_dict() for p in o.peaks], StagePeak.COLUMNS),
            H.embedded_figure(
                plots.opening_figure(cols, o.peaks, o.mass * G0), "Force and speed while opening"
            ),
        ],
    )


def _mission(plan) -> str:
    title = "PADS: release planning (§1)"
    if plan is None:
        return _section(
            "mission",
            title,
            [
                '<p class="note">No mission given (ramair report FILE --mission MISSION): '
                "with one, this section shows the footprint, the LAR, the CARP and the drift "
                "in that mission's wind.</p>"
            ],
        )
    data = plan.to_dict()
    rows = [(q.label, q.format(q.value(data)), q.unit) for q in plan.shown_quantities()]
    m = plan.mission
    verdict = (
        f"Mission {m.name}: released at {m.release_altitude:.0f} m MSL, the target at "
        f"{m.target.lat:.5f}, {m.target.lon:.5f} ({m.target.altitude:.0f} m) is "
        + (
            f"in reach with {plan.margin:.0f} m to spare."
            if plan.reachable
            else f"out of reach: {-plan.margin:.0f} m short."
        )
    )
    bands = ", ".join(f"{b:.0f}–{t:.0f} m MSL" for b, t in plan.no_penetration) or "none"
    notes = [
        f"<p>{H.esc(verdict)}</p>",
        H.table(("quantity", "value", "unit"), rows, (0, 2)),
        "<ul>"
        + "".join(
            f"<li>{H.esc(line)}</li>"
            for line in (f"no-penetration bands: {bands}", *plan.brake_summary())
        )
        + "</ul>",
    ]
    if plan.warnings:
        notes.append('<p class="note">Warnings: ' + H.esc("; ".join(plan.warnings)) + "</p>")
    notes.append(
        H.embedded_figure(
            plots.plan_figure(plan),
            "Left: the map, metres north and east of the target — the footprint of the "
            "release point, the cone's rings, the LAR, the CARP and the drift path. Right: "
            "the wind and the canopy's horizontal airspeed against altitude.",
        )
    )
    return _section("mission", title, notes)


def design_report(
    system: System,
    altitude: float = 400.0,
    opening: Opening | None = None,
    plan=None,
    *,
    headwind: float = 0.0,
    section_source: str | None = None,
) -> str:
    """The report's HTML: every section of a design review, figures embedded.

    altitude: m (ISA) of the glide, trim, brakes, modes and turns; `plan` (a
    `ramair.mission.Plan`) fills the PADS section; headwind: m/s (±100), the trim's and the
    brake sweep's glide over the ground; section_source: where the section data came from, in
    words (default: what the system alone tells)."""
    check_headwind(headwind)  # before any of the report is worked out
    parts = [
        f'<p class="note">System: {H.esc(system.name or "unnamed")}. Computed by ramair from '
        "Lingard's methods (1995); see the README for how each model compares with the "
        "reference.</p>",
        _geometry(system, section_source),
        _polars(system),
        _drag(system),
        _glide(system, altitude),
        _trim(system, altitude, headwind),
        _brakes(system, altitude, headwind),
        _modes(system, altitude),
        _turns(system, altitude),
        _opening(system, opening),
        _mission(plan),
    ]
    return H.page(f"Design report — {system.name or 'ram-air system'}", parts)
