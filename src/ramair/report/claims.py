"""Every quantitative statement of §3–9 that ramair's models address, beside ramair's value.

Only the reference's values (and the band each is judged in) are typed in here; every
ramair value is computed when the table is built. A band is the reference's rounding, or
the band of the issue that asked for the model, written next to it.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ramair.aero.parachute import ParachuteAero
from ramair.aero.section import named_section
from ramair.atmosphere import density
from ramair.dynamics.history import key_figures
from ramair.dynamics.modes import modes
from ramair.dynamics.protocol import build_model
from ramair.inflation import Deployment, inflate
from ramair.report.figures import Models
from ramair.steady.design import drag_breakdown, maximum_lift_to_drag, sweep_aspect_length
from ramair.steady.glide import glide, wing_loading_chart
from ramair.steady.trim import rig_for_cl, trim
from ramair.steady.turn import SPIRAL_BOUNDARY, steady_turn

LBF = 4.4482216152605  # N
FULL = math.radians(90.0)


@dataclass(frozen=True)
class Claim:
    """One statement: where, what, the reference's value, the band it is judged in."""

    section: str
    quantity: str
    reference: float
    low: float
    high: float
    unit: str
    value: Callable[[Models], float]

    def judge(self, m: Models) -> dict:
        v = float(self.value(m))
        return {
            "section": self.section,
            "quantity": self.quantity,
            "reference": self.reference,
            "band": [self.low, self.high],
            "unit": self.unit,
            "ramair": v,
            "difference": v - self.reference,
            "within": bool(self.low <= v <= self.high),
        }


def near(section, quantity, ref, tol, unit, fn, rel=False) -> Claim:
    d = abs(ref) * tol if rel else tol
    return Claim(section, quantity, ref, ref - d, ref + d, unit, fn)


def band(section, quantity, ref, low, high, unit, fn) -> Claim:
    return Claim(section, quantity, ref, low, high, unit, fn)


# ---- shared computations (each cached on the Models context by name) ----


def _cached(m: Models, key: str, make):
    store = m._runs
    if key not in store:
        store[key] = make()
    return store[key]


def _kf(m: Models, stem: str):
    return _cached(m, f"kf:{stem}", lambda: key_figures(m.run(stem)))


def _ratio(m, stem, what):
    k = _kf(m, stem)
    if what == "w":
        return k.min_w / k.start["w"]
    return k.u_at_min_w / k.start["u"]


def _trim(m: Models, name: str, brake=0.0, **changes):
    key = f"trim:{name}:{brake}:{sorted(changes.items())}"

    def make():
        s = m.system(name)
        if changes:
            s = s.with_changes(**changes)
        return trim(s, brake, altitude=400.0)

    return _cached(m, key, make)


def _modes(m: Models, name: str, brake: float):
    return _cached(
        m,
        f"modes:{name}:{brake}",
        lambda: modes(build_model(m.system(name), m.model, 400.0), brake),
    )


def _phugoid(m: Models, name: str, brake: float):
    return _modes(m, name, brake).named("phugoid").period_s


def _breakdown(m: Models, name: str, **changes):
    s = m.system(name)
    return drag_breakdown(s.with_changes(**changes) if changes else s, CL=0.5)


def _glide(m: Models, name: str):
    return _cached(m, f"glide:{name}", lambda: glide(m.system(name), CL=0.5, altitude=400.0))


def _long_rig(m: Models):
    def make():
        s = m.system("standard-300m2").with_changes(lines={"length_ratio": 1.0})
        return rig_for_cl(s, 0.5, altitude=400.0)

    return _cached(m, "rig:long", make)


def _turn(m: Models):
    return _cached(m, "eq19:turn", lambda: steady_turn(m.system("turn-300m2"), math.radians(21.0)))


def _stagnation(m: Models) -> float:
    return m.clarky.to_dict()["stagnation_travel_0_10_deg"]["along_surface_percent_chord"]


def _best_rb_36(m: Models) -> float:
    rb = np.linspace(0.4, 1.4, 101)
    grid = sweep_aspect_length(m.system("basic-36m2"), np.array([2.5]), rb)
    return float(rb[int(np.argmax(grid.L_D[0]))])


def _min_speed_at_15_20(m: Models) -> float:
    chart = wing_loading_chart(np.linspace(15.0, 20.0, 11), np.array([2.5, 3.0, 3.5, 4.0]))
    return float(chart.V.min())


def _pull_tau(m: Models) -> float:
    return _glide(m, "small-36m2").V * 1.0 / math.sqrt(36.0)


def _scaled_pull(m: Models) -> float:
    return _pull_tau(m) * math.sqrt(300.0) / _glide(m, "standard-300m2").V


def _after(m: Models, stem: str, t0: float, key: str, fn):
    return _window(m, stem, t0, np.inf, key, fn)


def _peak(m: Models, k: int) -> float:
    return m.ars_opening.peaks[k].force_N / LBF


def _infinite_mass(m: Models) -> float:
    s = m.system("mc4-370ft2")
    o = inflate(s, Deployment(72.0, 1000.0), "cf", constant_speed=True)
    return o.peak.force_N / (0.5 * density(1000.0) * 72.0**2 * s.canopy.area)


def _wing_max(A):
    return lambda m: maximum_lift_to_drag(m.wing(A)).L_D


def _drag_item(name, item, **changes):
    return lambda m: _breakdown(m, name, **changes).contributions[item]


def _drag_share(name, item):
    return lambda m: 100.0 * _breakdown(m, name).fractions[item]


def _eq20_factor(m: Models) -> float:
    """k in r = k·(V/b)·δ (eq 20), from ramair's eq (19) turn."""
    t = _turn(m)
    return t.turn_rate * m.system("turn-300m2").canopy.span / (t.V * t.asymmetric)


def _long_mu6(m: Models, brake: float):
    return _trim(
        m,
        "standard-300m2",
        brake,
        lines={"length_ratio": 1.0},
        rigging={"angle": math.radians(6.0)},
    )


def _at_max_theta(m: Models, stem: str, key: str) -> float:
    """A column's value when the payload is furthest forward after the pull."""
    h, c = m.run(stem), m.run_columns(stem)
    ok = h.valid[0]
    i = int(np.argmin(np.abs(h.t[ok] - _kf(m, stem).max_theta_time)))
    return float(c[key][ok][i])


def _w_rises_to(m: Models, stem: str, within: float = 8.0) -> float:
    """The largest w in the `within` seconds after the flare's minimum w."""
    k = _kf(m, stem)
    return _window(m, stem, k.min_w_time, k.min_w_time + within, "w", np.max)


def _w_at_min_u(m: Models, stem: str, within: float = 10.0) -> float:
    """w when u reaches its minimum (the bottom of the backswing) after the pull."""
    h, c = m.run(stem), m.run_columns(stem)
    t0 = _kf(m, stem).first_input_time
    sel = h.valid[0] & (h.t > t0) & (h.t < t0 + within)
    i = int(np.argmin(np.where(sel, c["u"], np.inf)))
    return float(c["w"][i])


def _window(m: Models, stem: str, t0: float, t1: float, key: str, fn) -> float:
    h = m.run(stem)
    sel = h.valid[0] & (h.t >= t0) & (h.t < t1)
    return float(fn(m.run_columns(stem)[key][sel]))


def _start_LD(m: Models, stem: str) -> float:
    k = _kf(m, stem)
    return k.start["u"] / k.start["w"]


def _time_to_max_theta(m: Models, stem: str) -> float:
    k = _kf(m, stem)
    return k.max_theta_time - k.first_input_time


def _least_damped_pitch_period(m: Models, name: str, brake: float) -> float:
    """Period of the least-damped longitudinal oscillation (phugoid or pendulum)."""
    pitch = [
        md
        for md in _modes(m, name, brake).modes
        if md.name in ("phugoid", "pendulum") and md.period_s
    ]
    return min(pitch, key=lambda md: md.damping_ratio).period_s


def _event_speed(section, quantity, ref, steady_ref, fn) -> Claim:
    """A speed at an event, judged within 10 % of the reference's steady value (as the ratios)."""
    return near(section, quantity, ref, 0.1 * steady_ref, "m/s", fn)


deg = math.degrees

CLAIMS: tuple[Claim, ...] = (
    # §3.2 section
    near(
        "3.2", "open 18 % Clark Y: section lift slope a0", 6.89, 0.3, "1/rad", lambda m: m.clarky.a0
    ),
    near(
        "3.2",
        "open 18 % Clark Y: zero-lift angle αZL",
        -7.0,
        1.0,
        "deg",
        lambda m: deg(m.clarky.alpha_zero_lift),
    ),
    near(
        "3.2",
        "closed 18 % airfoil: a0",
        7.18,
        0.2,
        "1/rad",
        lambda m: named_section("clarky", 0.18, None, 0.0).a0,
    ),
    near("3.2", "stagnation-point travel α 0→10° (Ross's 4 % inlet)", 4.0, 1.0, "% c", _stagnation),
    # §3.5 wing alone
    near("3.5", "wing alone, maximum L/D, A = 2", 4.15, 0.05, "", _wing_max(2.0)),
    band(
        "3.5",
        'wing alone, maximum L/D, A = 3 ("a little over 5.0")',
        5.0,
        5.0,
        5.2,
        "",
        _wing_max(3.0),
    ),
    near("3.5", "wing alone, maximum L/D, A = 4", 5.86, 0.05, "", _wing_max(4.0)),
    # §4.4–4.5 drag
    *(
        near("4.5", f"300 m², CL 0.5: C_D {item}", ref, 0.001, "", _drag_item("basic-300m2", item))
        for item, ref in (
            ("airfoil", 0.015),
            ("roughness", 0.004),
            ("inlet", 0.070),
            ("induced", 0.033),
            ("lines", 0.054),
            ("store", 0.006),
        )
    ),
    near(
        "4.5",
        "300 m², CL 0.5: total C_D",
        0.182,
        0.002,
        "",
        lambda m: _breakdown(m, "basic-300m2").CD,
    ),
    near("4.5", "300 m², CL 0.5: L/D", 2.75, 0.02, "", lambda m: _breakdown(m, "basic-300m2").L_D),
    near("4.5", "36 m², CL 0.5: C_D lines", 0.019, 0.001, "", _drag_item("basic-36m2", "lines")),
    near(
        "4.5",
        "36 m², CL 0.5: total C_D",
        0.147,
        0.002,
        "",
        lambda m: _breakdown(m, "basic-36m2").CD,
    ),
    near("4.5", "36 m², CL 0.5: L/D", 3.40, 0.03, "", lambda m: _breakdown(m, "basic-36m2").L_D),
    near(
        "4.5",
        "300 m², cascaded lines: L/D",
        2.90,
        0.03,
        "",
        lambda m: _breakdown(m, "basic-300m2", lines={"cascade_factor": 0.8}).L_D,
    ),
    near(
        "4.5",
        "300 m², inlet 0.125c: L/D",
        2.86,
        0.02,
        "",
        lambda m: _breakdown(m, "basic-300m2", canopy={"inlet_height": 0.125}).L_D,
    ),
    *(
        # The table's C_D are rounded to 0.001: ±0.0005 of a 0.147 total is ±0.35 points.
        near(
            "4.5",
            f"{size} m², CL 0.5: {item} share of the drag",
            ref,
            0.35,
            "%",
            _drag_share(f"basic-{size}m2", item),
        )
        for size, item, ref in (
            (300, "inlet", 38.5),
            (300, "induced", 18.1),
            (300, "lines", 29.7),
            (36, "lines", 12.9),
            (36, "airfoil", 10.2),
            (36, "inlet", 47.6),
        )
    ),
    near("4.4", "36 m², A 2.5: best R/b", 0.8, 0.1, "", _best_rb_36),
    # §5 glide
    near(
        "5",
        "standard system, 400 m: L/D",
        3.03,
        0.03,
        "",
        lambda m: _glide(m, "standard-300m2").L_D,
        rel=True,
    ),
    near(
        "5",
        "standard system, 400 m: V",
        23.4,
        0.02,
        "m/s",
        lambda m: _glide(m, "standard-300m2").V,
        rel=True,
    ),
    near(
        "5",
        "small system, 400 m: L/D",
        3.6,
        0.03,
        "",
        lambda m: _glide(m, "small-36m2").L_D,
        rel=True,
    ),
    near(
        "5",
        "small system, 400 m: V",
        13.9,
        0.02,
        "m/s",
        lambda m: _glide(m, "small-36m2").V,
        rel=True,
    ),
    band(
        "5",
        '15–20 kg/m², L/D 2.5–4, sea level: slowest V ("> 20 m/s")',
        20.0,
        20.0,
        30.0,
        "m/s",
        _min_speed_at_15_20,
    ),
    # §6 trim and brakes
    near(
        "6.1",
        "standard system trim: α",
        2.8,
        1.0,
        "deg",
        lambda m: deg(_trim(m, "standard-300m2").alpha),
    ),
    near(
        "6.1", "standard system trim: CL", 0.50, 0.04, "", lambda m: _trim(m, "standard-300m2").CL
    ),
    near(
        "6.1", "standard system trim: L/D", 3.03, 0.15, "", lambda m: _trim(m, "standard-300m2").L_D
    ),
    near(
        "6.1",
        "standard system trim: θ",
        -10.3,
        2.0,
        "deg",
        lambda m: deg(_trim(m, "standard-300m2").theta),
    ),
    near(
        "6.1", "R/b 1.0: rigging for CL 0.5", 9.1, 2.0, "deg", lambda m: deg(_long_rig(m).rigging)
    ),
    near(
        "6.1", "standard system trim: C_D", 0.165, 0.01, "", lambda m: _trim(m, "standard-300m2").CD
    ),
    near("6.1", "R/b 1.0 rigged for CL 0.5: L/D", 2.67, 0.15, "", lambda m: _long_rig(m).L_D),
    near(
        "6.1",
        "R/b 1.0 rigged for CL 0.5: trim α",
        2.9,
        1.0,
        "deg",
        lambda m: deg(_long_rig(m).alpha),
    ),
    near("6.1", "R/b 1.0 rigged for CL 0.5: C_D", 0.187, 0.01, "", lambda m: _long_rig(m).CD),
    near(
        "7.2", "small system: trim α", 2.9, 1.0, "deg", lambda m: deg(_trim(m, "small-36m2").alpha)
    ),
    near("7.2", "small system: θ", -9.3, 2.0, "deg", lambda m: deg(_trim(m, "small-36m2").theta)),
    near("7.2", "small system: γ", 15.7, 1.0, "deg", lambda m: deg(_trim(m, "small-36m2").gamma)),
    near("7.2", "small system: u", 13.3, 0.5, "m/s", lambda m: _trim(m, "small-36m2").u),
    near("7.2", "small system: w", 3.7, 0.3, "m/s", lambda m: _trim(m, "small-36m2").w),
    near(
        "6.2",
        "standard system, full brakes: L/D",
        2.52,
        0.15,
        "",
        lambda m: _trim(m, "standard-300m2", FULL).L_D,
    ),
    near(
        "6.2",
        "standard system, no brakes: γ",
        18.3,
        1.5,
        "deg",
        lambda m: deg(_trim(m, "standard-300m2").gamma),
    ),
    near(
        "6.2",
        "standard system, full brakes: γ",
        21.6,
        1.5,
        "deg",
        lambda m: deg(_trim(m, "standard-300m2", FULL).gamma),
    ),
    near(
        "6.2",
        "full brakes: resultant force coefficient C_T",
        1.0,
        0.15,
        "",
        lambda m: _trim(m, "standard-300m2", FULL).CT,
    ),
    near(
        "6.2",
        "R/b 1.0, μ 6°, no brakes: trim α",
        3.8,
        1.0,
        "deg",
        lambda m: deg(_long_mu6(m, 0.0).alpha),
    ),
    near(
        "6.2",
        "R/b 1.0, μ 6°, full brakes: trim α",
        36.3,
        5.0,
        "deg",
        lambda m: deg(_long_mu6(m, FULL).alpha),
    ),
    near(
        "6.2",
        "10 m/s head wind, no brakes: glide angle over the ground",
        31.0,
        4.0,
        "deg",
        lambda m: deg(trim(m.system("standard-300m2"), 0.0, 400.0, headwind=10.0).ground_gamma),
    ),
    near(
        "6.2",
        "10 m/s head wind, full brakes: glide angle over the ground",
        48.0,
        4.0,
        "deg",
        lambda m: deg(trim(m.system("standard-300m2"), FULL, 400.0, headwind=10.0).ground_gamma),
    ),
    near(
        "8.2",
        "dC_D/dδ at the design angle",
        0.11,
        0.01,
        "1/rad",
        lambda m: float(
            (
                ParachuteAero.from_system(m.system("standard-300m2"))
                .coefficients(_trim(m, "standard-300m2").alpha, FULL)
                .CD
                - ParachuteAero.from_system(m.system("standard-300m2"))
                .coefficients(_trim(m, "standard-300m2").alpha, 0.0)
                .CD
            )
            / FULL
        ),
    ),
    # §7.2 small flare
    near("7.2", "flare: minimum w", 1.35, 0.3, "m/s", lambda m: _kf(m, "flare-small").min_w),
    band(
        "7.2",
        "flare: minimum w / steady",
        0.36,
        0.30,
        0.50,
        "",
        lambda m: _ratio(m, "flare-small", "w"),
    ),
    band(
        "7.2",
        "flare: time from pull to minimum w",
        1.8,
        1.0,
        3.0,
        "s",
        lambda m: _kf(m, "flare-small").min_w_time - 3.0,
    ),
    band(
        "7.2",
        "flare: u at minimum w / steady",
        0.79,
        0.65,
        0.90,
        "",
        lambda m: _ratio(m, "flare-small", "u"),
    ),
    near(
        "7.2", "flare: u at minimum w", 10.7, 1.0, "m/s", lambda m: _kf(m, "flare-small").u_at_min_w
    ),
    band(
        "7.2",
        "flare: largest θ (forward of the vertical)",
        5.6,
        0.0,
        10.0,
        "deg",
        lambda m: _kf(m, "flare-small").max_theta_deg,
    ),
    near(
        "7.2", "flare: largest α", 10.0, 2.0, "deg", lambda m: _kf(m, "flare-small").max_alpha_deg
    ),
    band(
        "7.2",
        "flare: height loss to minimum w",
        4.6,
        2.0,
        10.0,
        "m",
        lambda m: _kf(m, "flare-small").height_loss_to_min_w,
    ),
    near(
        "7.2",
        "flare: glide angle at the largest θ",
        7.2,
        3.0,
        "deg",
        lambda m: _at_max_theta(m, "flare-small", "gamma_deg"),
    ),
    # "rising again to > 4.0 m/s": judged up to 5.0, as the steady w is 3.6–3.7 m/s.
    band(
        "7.2",
        "flare: w rises again to (> 4.0)",
        4.0,
        4.0,
        5.0,
        "m/s",
        lambda m: _w_rises_to(m, "flare-small"),
    ),
    near(
        "7.2",
        "flare: w when u is at its minimum",
        3.0,
        0.5,
        "m/s",
        lambda m: _w_at_min_u(m, "flare-small"),
    ),
    near(
        "7.2",
        "flare in a 7.5 m/s head wind: ground speed at minimum w",
        3.2,
        1.0,
        "m/s",
        lambda m: _kf(m, "flare-small").u_at_min_w - 7.5,
    ),
    near(
        "7.2",
        "full-brake glide after the flare: u",
        9.3,
        1.0,
        "m/s",
        lambda m: _kf(m, "flare-small").end["u"],
    ),
    near(
        "7.2",
        "full-brake glide after the flare: w",
        3.6,
        0.5,
        "m/s",
        lambda m: _kf(m, "flare-small").end["w"],
    ),
    near(
        "7.2",
        "full-brake glide: trim α",
        4.7,
        1.0,
        "deg",
        lambda m: deg(_trim(m, "small-36m2", FULL).alpha),
    ),
    near("7.2", "full-brake glide: L/D", 2.6, 0.15, "", lambda m: _trim(m, "small-36m2", FULL).L_D),
    near(
        "7.2",
        "full-brake phugoid period, small system",
        6.5,
        0.15,
        "s",
        lambda m: _phugoid(m, "small-36m2", FULL),
        rel=True,
    ),
    # §7.3 scaling
    near(
        "7.3",
        "mass ratio m/(ρS^1.5), small system",
        0.82,
        0.01,
        "",
        lambda m: m.system("small-36m2").mass_ratio(1.225),
    ),
    near(
        "7.3",
        "mass ratio, 300 m² at 5229 kg",
        0.82,
        0.01,
        "",
        lambda m: m.system("standard-300m2").mass_ratio(1.225),
    ),
    near("7.3", "dimensionless time of the 1 s pull", 2.32, 0.05, "", _pull_tau),
    near("7.3", "scaled pull time, 300 m²", 1.7, 0.1, "s", _scaled_pull),
    near(
        "7.3",
        "5229 kg: start u",
        22.3,
        0.5,
        "m/s",
        lambda m: _kf(m, "flare-standard-mass-ratio").start["u"],
    ),
    near(
        "7.3",
        "5229 kg: start w",
        7.3,
        0.3,
        "m/s",
        lambda m: _kf(m, "flare-standard-mass-ratio").start["w"],
    ),
    near(
        "7.3",
        "5229 kg: start θ",
        -10.3,
        2.0,
        "deg",
        lambda m: _kf(m, "flare-standard-mass-ratio").start["theta_deg"],
    ),
    near(
        "7.3",
        "5229 kg: start L/D",
        3.0,
        0.1,
        "",
        lambda m: _start_LD(m, "flare-standard-mass-ratio"),
    ),
    near(
        "7.3",
        "5229 kg: start α",
        2.9,
        1.0,
        "deg",
        lambda m: _kf(m, "flare-standard-mass-ratio").start["alpha_deg"],
    ),
    near(
        "7.3",
        "5229 kg: start γ",
        18.2,
        1.0,
        "deg",
        lambda m: _kf(m, "flare-standard-mass-ratio").start["gamma_deg"],
    ),
    _event_speed(
        "7.3",
        "5229 kg flare: minimum w",
        2.8,
        7.3,
        lambda m: _kf(m, "flare-standard-mass-ratio").min_w,
    ),
    _event_speed(
        "7.3",
        "5229 kg flare: u at minimum w",
        16.0,
        22.3,
        lambda m: _kf(m, "flare-standard-mass-ratio").u_at_min_w,
    ),
    near(
        "7.3",
        "time to the largest θ, 5229 kg / small system",
        1.77,
        0.2,
        "",
        lambda m: (
            _time_to_max_theta(m, "flare-standard-mass-ratio")
            / _time_to_max_theta(m, "flare-small")
        ),
    ),
    near(
        "7.3",
        "5229 kg flare: minimum w / steady",
        0.38,
        0.1,
        "",
        lambda m: _ratio(m, "flare-standard-mass-ratio", "w"),
    ),
    near(
        "7.3",
        "5229 kg flare: u at minimum w / steady",
        0.72,
        0.1,
        "",
        lambda m: _ratio(m, "flare-standard-mass-ratio", "u"),
    ),
    near(
        "7.3",
        "5229 kg flare: time to minimum w",
        3.8,
        0.5,
        "s",
        lambda m: _kf(m, "flare-standard-mass-ratio").min_w_time - 3.0,
    ),
    near(
        "7.3",
        "5229 kg flare: largest θ",
        3.2,
        3.0,
        "deg",
        lambda m: _kf(m, "flare-standard-mass-ratio").max_theta_deg,
    ),
    near(
        "7.3",
        "5229 kg flare: height loss",
        18.0,
        5.0,
        "m",
        lambda m: _kf(m, "flare-standard-mass-ratio").height_loss_to_min_w,
    ),
    near(
        "7.3",
        "full-brake phugoid period, 5229 kg",
        10.8,
        0.15,
        "s",
        lambda m: _phugoid(m, "standard-300m2", FULL),
        rel=True,
    ),
    near(
        "7.3",
        "phugoid period ratio, large / small",
        1.7,
        0.2,
        "",
        lambda m: _phugoid(m, "standard-300m2", FULL) / _phugoid(m, "small-36m2", FULL),
    ),
    near(
        "7.3",
        "1808 kg: start u",
        13.3,
        0.5,
        "m/s",
        lambda m: _kf(m, "flare-standard-wing-loading").start["u"],
    ),
    near(
        "7.3",
        "1808 kg: start w",
        4.4,
        0.3,
        "m/s",
        lambda m: _kf(m, "flare-standard-wing-loading").start["w"],
    ),
    near(
        "7.3",
        "1808 kg: start L/D",
        3.0,
        0.1,
        "",
        lambda m: _start_LD(m, "flare-standard-wing-loading"),
    ),
    near(
        "7.3",
        "1808 kg: start α",
        2.7,
        1.0,
        "deg",
        lambda m: _kf(m, "flare-standard-wing-loading").start["alpha_deg"],
    ),
    near(
        "7.3",
        "1808 kg: start θ",
        -10.8,
        2.0,
        "deg",
        lambda m: _kf(m, "flare-standard-wing-loading").start["theta_deg"],
    ),
    near(
        "7.3",
        "1808 kg: start γ",
        18.2,
        1.0,
        "deg",
        lambda m: _kf(m, "flare-standard-wing-loading").start["gamma_deg"],
    ),
    _event_speed(
        "7.3",
        "1808 kg flare: minimum w",
        2.2,
        4.4,
        lambda m: _kf(m, "flare-standard-wing-loading").min_w,
    ),
    _event_speed(
        "7.3",
        "1808 kg flare: u at minimum w",
        10.0,
        13.3,
        lambda m: _kf(m, "flare-standard-wing-loading").u_at_min_w,
    ),
    near(
        "7.3",
        "1808 kg flare: height loss",
        10.0,
        3.0,
        "m",
        lambda m: _kf(m, "flare-standard-wing-loading").height_loss_to_min_w,
    ),
    near(
        "7.3",
        "1808 kg: lightly damped pitch oscillation after the flare, period",
        6.3,
        0.15,
        "s",
        lambda m: _least_damped_pitch_period(m, "standard-300m2-1808kg", FULL),
        rel=True,
    ),
    near(
        "7.3",
        "1808 kg flare: minimum w / steady",
        0.50,
        0.1,
        "",
        lambda m: _ratio(m, "flare-standard-wing-loading", "w"),
    ),
    near(
        "7.3",
        "1808 kg flare: u at minimum w / steady",
        0.75,
        0.1,
        "",
        lambda m: _ratio(m, "flare-standard-wing-loading", "u"),
    ),
    near(
        "7.3",
        "1808 kg flare: largest θ",
        -2.0,
        3.0,
        "deg",
        lambda m: _kf(m, "flare-standard-wing-loading").max_theta_deg,
    ),
    near(
        "7.3",
        "1808 kg flare: time to minimum w",
        3.6,
        0.5,
        "s",
        lambda m: _kf(m, "flare-standard-wing-loading").min_w_time - 3.0,
    ),
    near(
        "7.3",
        "1808 kg at 10,000 m against 5229 kg at 400 m: minimum w / steady, difference",
        0.0,
        0.1,
        "",
        lambda m: (
            _ratio(m, "flare-standard-wing-loading-10km", "w")
            - _ratio(m, "flare-standard-mass-ratio", "w")
        ),
    ),
    # §7.4–7.7
    band(
        "7.4",
        "brake release: smallest θ",
        -25.0,
        -90.0,
        -15.0,
        "deg",
        lambda m: _after(m, "brake-release", 20.0, "theta_deg", np.min),
    ),
    near(
        "7.5",
        'tail gust ends: w falls to "almost zero" (w / steady)',
        0.0,
        0.2,
        "",
        lambda m: _after(m, "tail-gust", 25.0, "w", np.min) / _kf(m, "tail-gust").start["w"],
    ),
    near(
        "7.6",
        "R/b 1.0: steady u",
        21.8,
        1.0,
        "m/s",
        lambda m: _kf(m, "flare-long-lines").start["u"],
    ),
    near(
        "7.6", "R/b 1.0: steady w", 8.1, 0.6, "m/s", lambda m: _kf(m, "flare-long-lines").start["w"]
    ),
    near("7.6", "R/b 1.0: steady L/D", 2.7, 0.15, "", lambda m: _start_LD(m, "flare-long-lines")),
    near(
        "7.6",
        "R/b 1.0 flare: minimum w / steady",
        0.58,
        0.1,
        "",
        lambda m: _ratio(m, "flare-long-lines", "w"),
    ),
    near(
        "7.6",
        "R/b 1.0 flare: u at minimum w / steady",
        0.90,
        0.1,
        "",
        lambda m: _ratio(m, "flare-long-lines", "u"),
    ),
    near(
        "7.6",
        "R/b 1.0 flare: minimum w comes before the largest θ by",
        1.8,
        1.0,
        "s",
        lambda m: _kf(m, "flare-long-lines").max_theta_time - _kf(m, "flare-long-lines").min_w_time,
    ),
    _event_speed(
        "7.6",
        "R/b 1.0 flare: u at the largest θ",
        15.0,
        21.8,
        lambda m: _at_max_theta(m, "flare-long-lines", "u"),
    ),
    near(
        "7.6",
        "R/b 1.0 flare: w at the largest θ / steady",
        0.77,
        0.1,
        "",
        lambda m: _at_max_theta(m, "flare-long-lines", "w") / _kf(m, "flare-long-lines").start["w"],
    ),
    near(
        "7.6",
        "R/b 1.0 flare: largest α",
        25.0,
        5.0,
        "deg",
        lambda m: _kf(m, "flare-long-lines").max_alpha_deg,
    ),
    band(
        "7.7",
        "5 s pull: minimum w / steady",
        0.45,
        0.35,
        0.55,
        "",
        lambda m: _ratio(m, "slow-flare", "w"),
    ),
    near(
        "7.7",
        "5 s pull: u at minimum w / steady",
        0.77,
        0.1,
        "",
        lambda m: _ratio(m, "slow-flare", "u"),
    ),
    _event_speed("7.7", "5 s pull: minimum w", 3.3, 7.3, lambda m: _kf(m, "slow-flare").min_w),
    _event_speed(
        "7.7", "5 s pull: u at minimum w", 17.2, 22.3, lambda m: _kf(m, "slow-flare").u_at_min_w
    ),
    near(
        "7.7",
        "5 s pull: u at minimum w, more than with the 1.7 s pull by",
        1.2,
        1.0,
        "m/s",
        lambda m: _kf(m, "slow-flare").u_at_min_w - _kf(m, "flare-standard-mass-ratio").u_at_min_w,
    ),
    near(
        "7.7", "5 s pull: largest θ", -1.7, 3.0, "deg", lambda m: _kf(m, "slow-flare").max_theta_deg
    ),
    near(
        "7.7",
        "5 s pull: time of largest θ",
        5.6,
        1.0,
        "s",
        lambda m: _kf(m, "slow-flare").max_theta_time - 3.0,
    ),
    # §8.2 turn
    near(
        "8.2",
        "turn, 21° on the outer half: rate (eq 19)",
        10.0,
        0.25,
        "deg/s",
        lambda m: deg(_turn(m).turn_rate),
        rel=True,
    ),
    near("8.2", "turn: radius", 108.0, 0.25, "m", lambda m: _turn(m).radius, rel=True),
    near("8.2", "turn: u = V cos γ", 19.0, 0.5, "m/s", lambda m: _turn(m).u),
    near("8.2", "C_nδ = (3/32) dC_D/dδ", 0.01, 0.002, "1/rad", lambda m: _turn(m).cn_delta),
    near("8.2", "|C_nr| = C_D/6", 0.028, 0.003, "", lambda m: abs(_turn(m).cn_r)),
    near("8.2", "eq (20) factor k in r = k·(V/b)·δ", 0.71, 0.07, "", _eq20_factor),
    near("8.2", "turn: bank", 19.8, 3.0, "deg", lambda m: deg(_turn(m).bank)),
    near(
        "8.2",
        "turn flown in the dynamics: rate",
        10.0,
        0.25,
        "deg/s",
        lambda m: _after(m, "turn", 0.0, "r_deg_s", lambda r: r[-1]),
        rel=True,
    ),
    # §8.3 spiral boundary
    near(
        "8.3",
        "largest sustained turn rate, u·r = 4 m/s²",
        0.2,
        0.02,
        "rad/s",
        lambda m: SPIRAL_BOUNDARY / _turn(m).u,
    ),
    # §9.3
    near("9.3", "force-coefficient peak at constant speed / q·S0", 1.5, 0.0015, "", _infinite_mass),
    near(
        "9.3",
        "ARS drop test 10, peak 1 (25.9 %)",
        47_000.0,
        0.15,
        "lbf",
        lambda m: _peak(m, 0),
        rel=True,
    ),
    near(
        "9.3",
        "ARS drop test 10, peak 2 (48.1 %)",
        38_000.0,
        0.15,
        "lbf",
        lambda m: _peak(m, 1),
        rel=True,
    ),
    near(
        "9.3",
        "ARS drop test 10, peak 3 (full)",
        27_000.0,
        0.15,
        "lbf",
        lambda m: _peak(m, 2),
        rel=True,
    ),
)


def dynamic(claim: Claim) -> bool:
    """Whether a claim may be flown in the dynamics (§7, and the turn flown in §8.2): the
    claims `ramair reproduce` also judges with the other model."""
    return claim.section.startswith("7") or "flown" in claim.quantity


def judge_all(m: Models, beside: Models | None = None) -> list[dict]:
    """Every claim with ramair's value and whether it falls in its band; with `beside` (the
    same examples flown in the other dynamics model) the claims that depend on the model
    carry its value too, as `ramair_<model>` and `within_<model>` (None for the others: a
    §7 claim read off the §6 trim, or off the scenario's set-up, comes out the same to the
    last bit in both, and is not counted as flown)."""
    out = []
    for c in CLAIMS:
        row = c.judge(m)
        if beside is not None:
            other = c.judge(beside) if dynamic(c) else None
            if other is not None and other["ramair"] == row["ramair"]:
                other = None
            row[f"ramair_{beside.model}"] = None if other is None else other["ramair"]
            row[f"within_{beside.model}"] = None if other is None else other["within"]
        out.append(row)
    return out
