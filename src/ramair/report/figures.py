"""The reference's figures, drawn from ramair's own models (`ramair reproduce`).

Each entry of `FIGURES` is (number, caption, function of a `Models` context → Figure). The
curves are computed; the only numbers typed in are the reference's own conditions (areas,
aspect ratios, rigging angles, masses, altitudes) that define each figure.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

import numpy as np

from ramair.aero.lifting_line import solve_lifting_line
from ramair.aero.parachute import ParachuteAero
from ramair.aero.section import named_section
from ramair.aero.wing import WingAero, hoerner_factor, wing_lift_slope
from ramair.dynamics.history import columns
from ramair.dynamics.scenario import load_scenario, run_scenario
from ramair.inflation import Deployment, inflate, load_reefing
from ramair.report import plots
from ramair.steady.design import sweep_area, sweep_aspect_length
from ramair.steady.glide import wing_loading_chart
from ramair.steady.trim import brake_sweep, ground_gamma_deg, moment_curves
from ramair.system import Canopy, System, load_system

plt = plots.plt

#: The §7 runs, as (first figure number, scenario file stem).
RUNS = (
    (37, "flare-small"),
    (39, "flare-standard-mass-ratio"),
    (41, "flare-standard-wing-loading"),
    (43, "flare-standard-wing-loading-10km"),
    (45, "brake-release"),
    (47, "tail-gust"),
    (49, "flare-long-lines"),
    (51, "slow-flare"),
)
#: What each run is, in the words of its figures' captions.
RUN_TITLES = {
    "flare-small": "the small system's flare",
    "flare-standard-mass-ratio": "the standard system's flare, scaled on the mass ratio",
    "flare-standard-wing-loading": "the flare at 1808 kg, 400 m",
    "flare-standard-wing-loading-10km": "the flare at 1808 kg, 10,000 m",
    "brake-release": "brakes applied and released",
    "tail-gust": "a step tail gust",
    "flare-long-lines": "the flare with R/b = 1.0",
    "slow-flare": "a 5 s flare",
}
A_RANGE = (2.0, 2.5, 3.0, 3.5, 4.0)


@dataclass
class Models:
    """The example systems and the runs the figures and claims share, each computed once."""

    examples: Path
    #: The dynamics model the scenarios and the modes are flown in ("6dof" or "9dof").
    model: str = "6dof"
    _runs: dict = field(default_factory=dict)

    def system(self, name: str) -> System:
        return load_system(self.examples / f"{name}.toml")

    @cached_property
    def clarky(self):
        """The 18 % Clark Y with a 0.14c open nose cut normal to the chord (§3.2, Fig 4)."""
        return named_section("clarky", 0.18, 0.14, 0.0)

    def wing(self, A: float) -> WingAero:
        """The wing alone of §3 (a0 6.89, αZL −7°, basic 14 % inlet profile drag)."""
        return WingAero.from_canopy(Canopy(area=300.0, aspect_ratio=A, inlet_height=0.14))

    def run(self, stem: str):
        if stem not in self._runs:
            scenario = load_scenario(self.examples / "scenarios" / f"{stem}.toml")
            if scenario.model != self.model:
                scenario = scenario.with_model(self.model)
            self._runs[stem] = run_scenario(scenario)
        return self._runs[stem]

    def run_columns(self, stem: str) -> dict:
        """The named output columns of the run `stem` (computed once)."""
        key = f"columns:{stem}"
        if key not in self._runs:
            self._runs[key] = columns(self.run(stem))
        return self._runs[key]

    @cached_property
    def ars_opening(self):
        return inflate(
            self.system("ars-334m2"),
            Deployment(78.0, 3000.0),
            "added-mass",
            load_reefing(self.examples / "inflation" / "ars-drop-test-10.toml"),
        )

    @cached_property
    def mc4_opening(self):
        return inflate(
            self.system("mc4-370ft2"),
            Deployment(72.0, 1000.0),
            "added-mass",
            load_reefing(self.examples / "inflation" / "mc4-slider.toml"),
        )


def _axes(xlabel: str, ylabel: str, size=(7.5, 5)):
    fig, ax = plt.subplots(figsize=size)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    return fig, ax


ALPHA = np.radians(np.linspace(-8.0, 16.0, 97))


def fig_4(m: Models):
    ch = m.clarky
    fig, ax = _axes("angle of incidence α (deg)", "section lift coefficient $C_l$")
    ax.plot(np.degrees(ch.alpha), ch.CL, label="panel solution, open nose 0.14c")
    a = np.radians(np.linspace(-10, 12, 23))
    ax.plot(
        np.degrees(a),
        ch.a0 * (a - ch.alpha_zero_lift),
        "--",
        lw=1,
        label=f"fit: a0 {ch.a0:.2f} /rad, αZL {np.degrees(ch.alpha_zero_lift):.1f}°",
    )
    ax.legend(fontsize=8)
    return fig


def _vs_aspect(attr: str, label: str):
    def draw(m: Models):
        A = np.linspace(1.0, 6.0, 51)
        a0 = 6.89 * hoerner_factor(A, 6.89)
        ll = solve_lifting_line(A, a0)
        fig, ax = _axes("aspect ratio A", label)
        ax.plot(A, getattr(ll, attr), label="Glauert lifting line, rectangular planform")
        ax.legend(fontsize=8)
        return fig

    return draw


def fig_6(m: Models):
    A = np.linspace(1.0, 6.0, 51)
    a, _ = wing_lift_slope(A, 6.89)
    fig, ax = _axes("aspect ratio A", "wing lift-curve slope a (1/rad)")
    ax.plot(A, a, label="eq (1), a0 = 6.89 /rad, Hoerner's a0′")
    ax.plot(A, 2 * np.pi * A / (A + 2), "--", lw=1, label="elliptic, thin section: 2πA/(A+2)")
    ax.legend(fontsize=8)
    return fig


def _wing_curves(what: str, A_values):
    def draw(m: Models):
        ylabel = {"CL": "lift coefficient $C_L$", "CD": "drag coefficient $C_D$", "LD": "L/D"}[what]
        fig, ax = _axes("angle of attack α (deg)", ylabel)
        for A in A_values:
            c = m.wing(A).coefficients(ALPHA)
            y = {"CL": c.CL, "CD": c.CD, "LD": c.CL / c.CD}[what]
            ax.plot(np.degrees(ALPHA), y, label=f"A = {A:g}, eqs (3)–(4)")
        # the figure's one title is the caption; the note goes with the curves it qualifies
        note = "theory: the figure's Notre Dame and NASA data are not kept"
        ax.legend(fontsize=8, title=note if len(A_values) == 1 else None, title_fontsize=8)
        return fig

    return draw


def fig_15(m: Models):
    base = m.system("basic-300m2")
    fig, ax = _axes("angle of attack α (deg)", "lift coefficient $C_L$")
    beyond = False
    for rb in (0.4, 0.6, 0.8, 1.0, 1.5):
        aero = ParachuteAero.from_system(base, aspect_ratio=3.0, length_ratio=rb)
        _, stalled = plots.plot_stall(
            ax,
            np.degrees(ALPHA),
            aero.coefficients(ALPHA).canopy.CL,
            ALPHA - aero.stall_angle(),
            f"R/b = {rb:g}",
        )
        beyond |= stalled
    # the wing alone of §3 (WingAero) states no stall angle: drawn whole, as it is modelled
    c = m.wing(3.0).coefficients(ALPHA)
    ax.plot(np.degrees(ALPHA), c.canopy.CL, label="wing alone (no anhedral; no stall modelled)")
    title = "A = 3.0, eq (5)" + (f"; {plots.BEYOND_STALL}" if beyond else "")
    ax.legend(fontsize=8, title=title, title_fontsize=8)
    return fig


def _design_grid(name: str):
    def draw(m: Models):
        A = np.linspace(2.0, 5.0, 31)
        grid = sweep_aspect_length(m.system(name), A, np.array([0.4, 0.5, 0.6, 0.8, 1.0, 1.2]))
        fig, ax = _axes("aspect ratio A", "L/D at $C_L$ = 0.5")
        for j, rb in enumerate(grid.columns):
            ax.plot(A, grid.L_D[:, j], label=f"R/b = {rb:g}")
        ax.legend(fontsize=8)
        return fig

    return draw


def _area(inlet: float, CL: float):
    def draw(m: Models):
        S = np.geomspace(10.0, 1000.0, 60)
        # lines per area unrounded: whole lines step the line drag by a line's share, which
        # below ~50 m² (under 45 lines) makes the curve jagged where the reference draws the
        # trend of the design rule
        sweep = sweep_area(
            m.system("basic-300m2"), S, CL=CL, inlet_height=inlet, continuous_lines=True
        )
        fig, ax = _axes("wing area S (m²)", f"L/D at $C_L$ = {CL:g}")
        ax.semilogx(
            S, sweep.L_D, label=f"basic design, inlet {inlet:g}c, one line per 1.11 m² (unrounded)"
        )
        ax.legend(fontsize=8)
        return fig

    return draw


def fig_22(m: Models):
    loading = np.linspace(1.0, 25.0, 49)
    chart = wing_loading_chart(loading, np.array([2.5, 3.0, 3.5, 4.0]))
    fig, ax = _axes("wing loading $m_s/S$ (kg/m²)", "speed (m/s)")
    for j, ld in enumerate(chart.L_D):
        (line,) = ax.plot(loading, chart.u[:, j], label=f"u, L/D {ld:g}")
        ax.plot(loading, chart.w[:, j], "--", color=line.get_color(), lw=1)
    ax.legend(fontsize=8, title="sea level, $C_L$ 0.5; dashed: rate of descent w", title_fontsize=8)
    return fig


def _moments(name: str, changes: dict, brake_deg: float, mus=(0.0, 3.0, 6.0, 9.0, 12.0)):
    def draw(m: Models):
        s = m.system(name).with_changes(**changes) if changes else m.system(name)
        curves = moment_curves(s, np.radians(mus), np.radians(brake_deg))
        return plots.moment_curves_figure(
            curves, None, f"A {s.canopy.aspect_ratio:g}, R/b {s.length_ratio:g}, δ = {brake_deg:g}°"
        )

    return draw


#: What each brake-sweep figure plots: (trim attribute or "L/D" or "ground", label, scale).
BRAKE_CURVES = {
    "coef": (("CL", "$C_L$", 1.0), ("CD", "$C_D$", 1.0), ("L/D", "L/D", 1.0)),
    "angles": (
        ("alpha", "α", 180 / np.pi),
        ("gamma", "γ", 180 / np.pi),
        ("theta", "θ", 180 / np.pi),
    ),
    "speeds": (("V", "V", 1.0), ("u", "u (horizontal)", 1.0), ("w", "w (rate of descent)", 1.0)),
    "ground": (("ground", "over the ground", 1.0), ("gamma", "through the air", 180 / np.pi)),
}
BRAKE_LABELS = {
    "coef": "coefficient, L/D",
    "angles": "angle (deg)",
    "speeds": "speed (m/s)",
    "ground": "glide angle (deg)",
}


def _brake_curve(trims, key: str, scale: float) -> np.ndarray:
    if key == "L/D":
        return np.array([t.L_D for t in trims])
    if key == "ground":
        return np.asarray(ground_gamma_deg(trims), dtype=float)
    return scale * np.array([getattr(t, key) for t in trims])


def _brakes(what: str):
    def draw(m: Models):
        s = m.system("standard-300m2")
        headwind = 10.0 if what == "ground" else 0.0
        sweep = brake_sweep(s, np.radians(np.linspace(0, 90, 31)), 400.0, headwind)
        trims = [t for t in sweep.trims if t]
        d = np.degrees([b for b, t in zip(sweep.brakes, sweep.trims, strict=True) if t])
        # the trim's own stall flag, alpha > stall_alpha, as a margin to cut the curves at
        margin = np.array([t.alpha - t.stall_alpha for t in trims])
        fig, ax = _axes("trailing-edge deflection δ (deg)", BRAKE_LABELS[what])
        beyond = False
        for key, label, scale in BRAKE_CURVES[what]:
            y = _brake_curve(trims, key, scale)
            beyond |= plots.plot_stall(ax, d, y, margin, label)[1]
        # Fig 36's head wind is in its caption, the figure's one title
        ax.legend(fontsize=8, title=plots.BEYOND_STALL if beyond else None, title_fontsize=8)
        return fig

    return draw


def _response(stem: str, part: str):
    def draw(m: Models):
        h, c = m.run(stem), m.run_columns(stem)
        ok = h.valid[0]
        t = c["t"][ok]
        if part == "speeds":
            fig, ax = _axes("time (s)", "speed (m/s)")
            ax.plot(t, c["u"][ok], label="u payload (horizontal)")
            ax.plot(t, c["w"][ok], label="w payload (descent)")
            ax.plot(t, c["canopy_u"][ok], "--", lw=1, label="u canopy")
            ax.plot(t, c["canopy_w"][ok], "--", lw=1, label="w canopy")
        else:
            fig, ax = _axes("time (s)", "angle (deg)")
            ax.plot(t, c["alpha_deg"][ok], label="α")
            ax.plot(t, c["theta_deg"][ok], label="θ (payload)")
            ax.plot(t, c["gamma_deg"][ok], label="γ")
            ax2 = ax.twinx()
            ax2.plot(t, c["brake_left_deg"][ok], ":", color="0.4", label="brakes (right axis)")
            ax2.set_ylabel("brake deflection (deg)")
            ax2.set_ylim(0, 180)
        _legend_of_twins(fig, ax)
        return fig

    return draw


def _legend_of_twins(fig, ax) -> None:
    """One legend naming the lines of `ax` and of every axes sharing its place (its twins):
    a legend per axes would name only its own lines, or overprint the other's. It goes on
    the twin drawn last, so no twin's line is drawn over it."""
    twins = [a for a in fig.axes if a.get_position().bounds == ax.get_position().bounds]
    handles, labels = [], []
    for a in twins:
        h, lab = a.get_legend_handles_labels()
        handles += h
        labels += lab
    twins[-1].legend(handles, labels, fontsize=8, loc="upper right")


def _opening(which: str):
    def draw(m: Models):
        o = m.ars_opening if which == "ars" else m.mc4_opening
        cols = o.history.columns(o.mass)
        return plots.opening_figure(cols, o.peaks, o.mass * 9.80665)

    return draw


FIGURES: tuple[tuple[int, str, Callable], ...] = (
    (4, "Section lift coefficient, 18 % Clark Y ram-air section", fig_4),
    (5, "τ for rectangular planform wings versus aspect ratio", _vs_aspect("tau", "τ")),
    (6, "Slope of the lift curve for a low aspect ratio wing versus aspect ratio", fig_6),
    (7, "Lift coefficient for a ram-air wing, A = 3.0", _wing_curves("CL", (3.0,))),
    (8, "Lift coefficient for ram-air wings, A = 2.0–4.0", _wing_curves("CL", A_RANGE)),
    (9, "δ for rectangular planform wings versus aspect ratio", _vs_aspect("delta", "δ")),
    (10, "Drag coefficient for a ram-air wing, A = 3.0", _wing_curves("CD", (3.0,))),
    (11, "Drag coefficient for ram-air wings, A = 2.0–4.0", _wing_curves("CD", A_RANGE)),
    (12, "L/D for a ram-air wing, A = 3.0", _wing_curves("LD", (3.0,))),
    (13, "L/D for ram-air wings, A = 2.0–4.0", _wing_curves("LD", A_RANGE)),
    (15, "Influence of line length on the lift coefficient, A = 3.0", fig_15),
    (16, "L/D of a 300 m² ram-air parachute, aspect ratio and R/b", _design_grid("basic-300m2")),
    (17, "L/D of a 36 m² ram-air parachute, aspect ratio and R/b", _design_grid("basic-36m2")),
    (18, "L/D versus wing area, basic design, inlet 0.14c, CL 0.5", _area(0.14, 0.5)),
    (19, "L/D versus wing area, basic design, inlet 0.08c, CL 0.5", _area(0.08, 0.5)),
    (20, "L/D versus wing area, basic design, inlet 0.08c, CL 0.65", _area(0.08, 0.65)),
    (22, "Flight velocities versus wing loading", fig_22),
    (27, "Pitching moment, S 300 m², R/b 0.6", _moments("standard-300m2", {}, 0.0)),
    (
        28,
        "Pitching moment, S 300 m², R/b 1.0",
        _moments("standard-300m2", {"lines": {"length_ratio": 1.0}}, 0.0),
    ),
    (29, "Pitching moment, S 300 m², R/b 0.6, δ 45°", _moments("standard-300m2", {}, 45.0)),
    (30, "Pitching moment, S 300 m², R/b 0.6, δ 90°", _moments("standard-300m2", {}, 90.0)),
    (31, "Trailing-edge deflection: CL, CD and L/D, standard system", _brakes("coef")),
    (32, "Trailing-edge deflection: trim α, γ and θ, standard system", _brakes("angles")),
    (33, "Trailing-edge deflection: flight velocities, standard system", _brakes("speeds")),
    (
        34,
        "Pitching moment, S 300 m², R/b 1.0, δ 45°",
        _moments("standard-300m2", {"lines": {"length_ratio": 1.0}}, 45.0),
    ),
    (
        35,
        "Pitching moment, S 300 m², R/b 1.0, δ 90°",
        _moments("standard-300m2", {"lines": {"length_ratio": 1.0}}, 90.0),
    ),
    (36, "Glide angle against deflection with a 10 m/s head wind", _brakes("ground")),
    *(
        (
            n + k,
            f"Response to {RUN_TITLES[stem]}: {'speeds' if k == 0 else 'angles and brakes'}",
            _response(stem, "speeds" if k == 0 else "angles"),
        )
        for n, stem in RUNS
        for k in (0, 1)
    ),
    (56, "Inflation load of a slider-reefed ram-air parachute (MC-4)", _opening("mc4")),
    (57, "Inflation load of a mid-span reefed parachute, ARS drop test 10", _opening("ars")),
)

#: Numbered figures of the reference that are drawings, not computations.
DIAGRAMS = {
    1: "PADS mission (schematic)",
    2: "Precision aerial delivery system (photograph)",
    3: "The ram-air parachute (drawing)",
    14: "Definition of anhedral angle (drawing)",
    21: "Ram-air parachute in steady gliding flight (drawing)",
    23: "Definitions for static stability analysis (drawing)",
    24: "Lift coefficient of the measured A = 2.5 wing (lost test data)",
    25: "Drag coefficient of the measured A = 2.5 wing (lost test data)",
    26: "Pitching moment of the measured A = 2.5 wing (lost test data)",
    53: "Definition of axes (drawing)",
    54: "Yawing moment on a ram-air wing (drawing)",
    55: "Schematic of an inflating parachute (drawing)",
}
