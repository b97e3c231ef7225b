"""The quantities the claims are judged on: each a function of the shared `Models` context
and the arguments a claim's row gives (`claims/*.toml`, `compute` and `args`).

A quantity returns ramair's value, or a `Value` when it has something to say about it — a
trim beyond the stall is computed, but marked so, never shown bare.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ramair.aero.parachute import ParachuteAero
from ramair.aero.section import named_section
from ramair.dynamics.history import key_figures
from ramair.dynamics.modes import modes
from ramair.dynamics.protocol import build_model
from ramair.environment.atmosphere import density
from ramair.inflation import Deployment, inflate
from ramair.steady.design import drag_breakdown, maximum_lift_to_drag, sweep_aspect_length
from ramair.steady.glide import glide, wing_loading_chart
from ramair.steady.trim import rig_for_cl, trim
from ramair.steady.turn import SPIRAL_BOUNDARY, steady_turn

LBF = 4.4482216152605  # N
#: The altitude (m) of the reference's steady-state figures (§5–6).
ALTITUDE = 400.0


@dataclass(frozen=True)
class Value:
    """ramair's value with a mark: "stalled" (computed past the stall, where eqs (1)–(7)
    no longer hold) or "" (none)."""

    value: float
    mark: str = ""


#: name → function(models, **args) → float or Value.
QUANTITIES: dict[str, Callable] = {}


def quantity(fn: Callable) -> Callable:
    QUANTITIES[fn.__name__] = fn
    return fn


def _cached(m, key: str, make):
    store = m._runs
    if key not in store:
        store[key] = make()
    return store[key]


def _kf(m, run: str):
    return _cached(m, f"kf:{run}", lambda: key_figures(m.run(run)))


def _field(obj, name: str) -> float:
    """obj.name, or obj.<name less _deg> in degrees, or a dict's entry ("start.u")."""
    for part in name.split("."):
        if isinstance(obj, dict):
            obj = obj[part]
        elif part.endswith("_deg") and not hasattr(obj, part):
            obj = math.degrees(getattr(obj, part[:-4]))
        else:
            obj = getattr(obj, part)
    return float(obj)


# ---- §3 section and wing ---------------------------------------------------------------


@quantity
def clarky(m, field: str):
    """The open 18 % Clark Y of Fig 4 (0.14c nose cut): a0, alpha_zero_lift_deg."""
    return _field(m.clarky, field)


@quantity
def closed_section_a0(m):
    return named_section("clarky", 0.18, None, 0.0).a0


@quantity
def stagnation_travel(m):
    """The stagnation point's travel along the surface over α 0–10° (% chord)."""
    return m.clarky.to_dict()["stagnation_travel_0_10_deg"]["along_surface_percent_chord"]


@quantity
def wing_max_lift_to_drag(m, aspect: float):
    return maximum_lift_to_drag(m.wing(aspect)).L_D


# ---- §4 drag ---------------------------------------------------------------------------


def _changed(m, system: str, changes: dict | None):
    """The example `system` with some fields changed ({"lines": {"length_ratio": 1.0}});
    a field named `…_deg` is given in degrees."""
    s = m.system(system)
    if not changes:
        return s
    sections = {
        part: {
            (k[:-4] if k.endswith("_deg") else k): (math.radians(v) if k.endswith("_deg") else v)
            for k, v in fields.items()
        }
        for part, fields in changes.items()
    }
    return s.with_changes(**sections)


def _breakdown(m, system: str, changes: dict | None = None):
    return drag_breakdown(_changed(m, system, changes), CL=0.5)


@quantity
def drag(m, system: str, field: str, changes: dict | None = None):
    """The §4.5 drag breakdown at CL 0.5: CD, L_D."""
    return _field(_breakdown(m, system, changes), field)


@quantity
def drag_part(m, system: str, item: str):
    """One part of the §4.5 C_D at CL 0.5."""
    return _breakdown(m, system).contributions[item]


@quantity
def drag_share(m, system: str, item: str):
    """One part's share of the §4.5 C_D (%)."""
    return 100.0 * _breakdown(m, system).fractions[item]


@quantity
def best_line_length(m, system: str, aspect: float):
    """The R/b of the largest L/D at one aspect ratio, over R/b 0.4–1.4."""
    rb = np.linspace(0.4, 1.4, 101)
    grid = sweep_aspect_length(m.system(system), np.array([aspect]), rb)
    return float(rb[int(np.argmax(grid.L_D[0]))])


# ---- §5 glide ----------------------------------------------------------------------------


def glide_of(m, system: str):
    """§5's glide of an example system at CL 0.5, 400 m (computed once)."""
    return _cached(m, f"glide:{system}", lambda: glide(m.system(system), CL=0.5, altitude=ALTITUDE))


@quantity
def glide_at_cl_half(m, system: str, field: str):
    """§5's glide at CL 0.5, 400 m: L_D, V."""
    return _field(glide_of(m, system), field)


@quantity
def slowest_speed(m, low: float, high: float):
    """The slowest V of the sea-level chart over wing loadings low–high (kg/m²) and L/D
    2.5–4."""
    chart = wing_loading_chart(np.linspace(low, high, 11), np.array([2.5, 3.0, 3.5, 4.0]))
    return float(chart.V.min())


# ---- §6 trim and brakes ------------------------------------------------------------------


def trim_of(m, system: str, brake_deg: float = 0.0, changes: dict | None = None):
    """§6's static trim of an example system at 400 m (computed once)."""
    key = f"trim:{system}:{brake_deg}:{sorted((changes or {}).items())}"

    def make():
        return trim(_changed(m, system, changes), math.radians(brake_deg), altitude=ALTITUDE)

    return _cached(m, key, make)


def _marked(result, value: float):
    return Value(value, "stalled") if result.stalled else value


@quantity
def trimmed(m, system: str, field: str, brake_deg: float = 0.0, changes: dict | None = None):
    """§6's static trim at 400 m: alpha_deg, theta_deg, gamma_deg, CL, CD, CT, L_D, u, w."""
    t = trim_of(m, system, brake_deg, changes)
    return _marked(t, _field(t, field))


@quantity
def ground_glide_angle(m, system: str, brake_deg: float, headwind: float):
    """The trimmed glide's angle over the ground in a head wind (m/s), deg."""
    t = trim(m.system(system), math.radians(brake_deg), ALTITUDE, headwind=headwind)
    return _marked(t, math.degrees(t.ground_gamma))


@quantity
def rigged_for_cl(m, system: str, cl: float, field: str, changes: dict | None = None):
    """The rigging for a trim at CL (§6.1), and that trim: rigging_deg, L_D, alpha_deg, CD."""

    def make():
        return rig_for_cl(_changed(m, system, changes), cl, altitude=ALTITUDE)

    r = _cached(m, f"rig:{system}:{cl}:{sorted((changes or {}).items())}", make)
    return _field(r, field)


@quantity
def brake_drag_slope(m, system: str, brake_deg: float):
    """dC_D/dδ at the trim's α: the C_D at `brake_deg` less the unbraked, per radian."""
    aero = ParachuteAero.from_system(m.system(system))
    alpha, brake = trim_of(m, system).alpha, math.radians(brake_deg)
    return float((aero.coefficients(alpha, brake).CD - aero.coefficients(alpha, 0.0).CD) / brake)


# ---- §7 the flown responses and modes ----------------------------------------------------


@quantity
def key_figure(m, run: str, field: str, since_pull: bool = False, minus: float = 0.0):
    """A key figure of a §7 run (min_w, u_at_min_w, max_theta_deg, max_alpha_deg,
    height_loss_to_min_w, start.u, end.w, min_w_time …); a time since the first input
    (`since_pull`); less `minus` (a head wind, m/s)."""
    k = _kf(m, run)
    value = _field(k, field)
    if since_pull:
        value -= k.first_input_time
    return value - minus


@quantity
def key_figure_difference(m, run: str, field: str, other: str):
    """A key figure of one run less the same of another."""
    return _field(_kf(m, run), field) - _field(_kf(m, other), field)


@quantity
def response_ratio(m, run: str, what: str):
    """The flare's minimum w over the steady w ("w"), or u at that minimum over the steady
    u ("u")."""
    k = _kf(m, run)
    if what == "w":
        return k.min_w / k.start["w"]
    return k.u_at_min_w / k.start["u"]


@quantity
def response_ratio_difference(m, run: str, what: str, other: str):
    return response_ratio(m, run, what) - response_ratio(m, other, what)


@quantity
def start_lift_to_drag(m, run: str):
    k = _kf(m, run)
    return k.start["u"] / k.start["w"]


def _window(m, run: str, t0: float, t1: float, column: str, reduce) -> float:
    h = m.run(run)
    sel = h.valid[0] & (h.t >= t0) & (h.t < t1)
    return float(reduce(m.run_columns(run)[column][sel]))


_REDUCE = {"min": np.min, "max": np.max, "last": lambda v: v[-1]}


@quantity
def after(m, run: str, t0: float, column: str, reduce: str, over_start: bool = False):
    """min, max or last of a run's column from t0 (s) on; over its start value."""
    v = _window(m, run, t0, np.inf, column, _REDUCE[reduce])
    return v / _kf(m, run).start[column] if over_start else v


@quantity
def at_largest_theta(m, run: str, column: str, over_start: bool = False):
    """A column's value when the payload is furthest forward after the pull."""
    h, c = m.run(run), m.run_columns(run)
    ok = h.valid[0]
    i = int(np.argmin(np.abs(h.t[ok] - _kf(m, run).max_theta_time)))
    v = float(c[column][ok][i])
    return v / _kf(m, run).start[column] if over_start else v


@quantity
def w_rises_to(m, run: str, within: float):
    """The largest w in the `within` seconds after the flare's minimum w."""
    k = _kf(m, run)
    return _window(m, run, k.min_w_time, k.min_w_time + within, "w", np.max)


@quantity
def w_at_smallest_u(m, run: str, within: float):
    """w when u reaches its minimum (the bottom of the backswing) after the pull."""
    h, c = m.run(run), m.run_columns(run)
    t0 = _kf(m, run).first_input_time
    sel = h.valid[0] & (h.t > t0) & (h.t < t0 + within)
    i = int(np.argmin(np.where(sel, c["u"], np.inf)))
    return float(c["w"][i])


@quantity
def largest_theta_after_smallest_w(m, run: str):
    k = _kf(m, run)
    return k.max_theta_time - k.min_w_time


@quantity
def time_to_largest_theta_ratio(m, run: str, other: str):
    def time(stem):
        k = _kf(m, stem)
        return k.max_theta_time - k.first_input_time

    return time(run) / time(other)


def modes_of(m, system: str, brake_deg: float):
    """The modes of an example system's trim at 400 m in the context's model."""
    return _cached(
        m,
        f"modes:{system}:{brake_deg}",
        lambda: modes(build_model(m.system(system), m.model, ALTITUDE), math.radians(brake_deg)),
    )


@quantity
def phugoid_period(m, system: str, brake_deg: float, over: str | None = None):
    """The phugoid's period (s); over another system's at the same brakes."""
    period = modes_of(m, system, brake_deg).named("phugoid").period_s
    if over is not None:
        period /= modes_of(m, over, brake_deg).named("phugoid").period_s
    return period


@quantity
def least_damped_pitch_period(m, system: str, brake_deg: float):
    """Period of the least-damped longitudinal oscillation (phugoid or pendulum)."""
    pitch = [
        md
        for md in modes_of(m, system, brake_deg).modes
        if md.name in ("phugoid", "pendulum") and md.period_s
    ]
    return min(pitch, key=lambda md: md.damping_ratio).period_s


@quantity
def mass_ratio(m, system: str):
    """m/(ρ S^1.5) at sea level."""
    return m.system(system).mass_ratio(1.225)


@quantity
def pull_time_dimensionless(m, system: str, pull: float):
    """The pull's time (s) made dimensionless, t·V/√S (§7.3)."""
    return glide_of(m, system).V * pull / math.sqrt(m.system(system).canopy.area)


@quantity
def pull_time_scaled(m, system: str, pull: float, to: str):
    """The pull time on `to` with the same dimensionless time (§7.3), s."""
    tau = pull_time_dimensionless(m, system, pull)
    return tau * math.sqrt(m.system(to).canopy.area) / glide_of(m, to).V


# ---- §8 turns ----------------------------------------------------------------------------


def _turn(m, system: str, deflection_deg: float):
    return _cached(
        m,
        f"turn:{system}:{deflection_deg}",
        lambda: steady_turn(m.system(system), math.radians(deflection_deg)),
    )


@quantity
def turn(m, system: str, deflection_deg: float, field: str, absolute: bool = False):
    """eq (19)'s steady turn: turn_rate_deg, radius, u, cn_delta, cn_r, bank_deg."""
    v = _field(_turn(m, system, deflection_deg), field)
    return abs(v) if absolute else v


@quantity
def turn_factor(m, system: str, deflection_deg: float):
    """k in r = k·(V/b)·δ (eq 20), from ramair's eq (19) turn."""
    t = _turn(m, system, deflection_deg)
    return t.turn_rate * m.system(system).canopy.span / (t.V * t.asymmetric)


@quantity
def spiral_rate(m, system: str, deflection_deg: float):
    """§8.3's largest sustained rate, u·r = 4 m/s², at the turn's u (deg/s)."""
    return math.degrees(SPIRAL_BOUNDARY / _turn(m, system, deflection_deg).u)


# ---- §9 opening --------------------------------------------------------------------------


@quantity
def constant_speed_peak(m, system: str, speed: float, altitude: float):
    """The force coefficient's peak at constant speed (the infinite-mass case) over q·S0."""
    s = m.system(system)
    o = inflate(s, Deployment(speed, altitude), "cf", constant_speed=True)
    return o.peak.force_N / (0.5 * density(altitude) * speed**2 * s.canopy.area)


@quantity
def ars_peak(m, stage: int):
    """ARS drop test 10 re-flown: the peak force of a reefing stage (lbf)."""
    return m.ars_opening.peaks[stage].force_N / LBF


def lanchester_period(speed: float) -> float:
    """The phugoid's period by Lanchester, T = π√2·V/g (s), at the glide speed V (m/s)."""
    return math.pi * math.sqrt(2.0) * speed / 9.80665
