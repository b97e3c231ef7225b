"""A reduced-order plant for quick studies: the canopy as a kinematic glider, flown by the
same compiled guidance and navigation (`ramair.mission.gnc`) as the 6-DOF.

Its state is its position (m north and east of the target; altitude of the canopy, m
MSL), its heading ψ (rad) and its turn rate r (rad/s, in two parts). Everything it knows
of the system is the system's own, worked out once from the 6-DOF (`ReducedPlant.of`):

- the glide: the trimmed glides the guidance times its final by (GLIDE_U, GLIDE_W: §6 at
  symmetric brakes from none to the glide control's largest, near the ground, in the
  drop's own air), at the smaller of the two brakes; speeds scaled with density as
  √(ρ_ref/ρ) (§5: V² ∝ 1/ρ at one α);
- energy: a change of the glide's airspeed — brakes pulled or let go, denser air, the
  wind's shear met on the way down (the canopy keeps its momentum, so its airspeed takes
  the shear at once) — is paid for in height, ½(V² − V'²)/g: let go from half brakes, the
  standard system dives 8 m deeper than its new glide, as its 6-DOF does (8.8 m);
- the turn: the 6-DOF's steady turns at symmetric brakes (none, half and all of the glide
  control's) with one side pulled further (`braked_turns`) — braked, a turn is slower:
  at the glide control's brakes the standard system turns at some 55 % of its unbraked
  rate — scaled with the airspeed (at one deflection the radius holds with height: 527 m
  at 5° both at 545 m and 5,000 m); reached as the 6-DOF reaches it after a step: a fast
  part (the canopy yaws) and a slow one (the payload rolls it into the turn), two
  first-order lags fitted to its response (`turn_response`); a turn sinks faster by the
  load factor, w/cos^{3/2}φ with tan φ = V r/g (§8.1, eq (19)'s balance), and by the drag
  of the brake pulled (the turns' sink beyond the load factor's);
- the flare: the 6-DOF's flare (§7) from its pull to its softest touchdown, as a glide at
  its mean speeds (`flare_glide`);
- a drop's dispersions: the trimmed glide's response to the payload mass, the rigging
  angle and the canopy's lift and drag factors (§6 trims of the varied models), factors
  on its airspeed and turn rate, and on its sink.

Its ground velocity is the airspeed along ψ plus the wind and the turbulence's gusts
(the same Dryden filters and seeds as the 6-DOF's). Stepped at the control period (or a
whole fraction of it), it does in one step what the 6-DOF does in ten of RK4. It has no
pendulum: a gust moves it with the air at once, and its touchdown speeds are the flare's
means.
"""

from __future__ import annotations

import math
from collections import namedtuple
from dataclasses import dataclass, field

import numpy as np
from numba import njit
from numba.extending import overload

from ramair.compiled import keep_cache_current
from ramair.dynamics.kinds import in_batch
from ramair.dynamics.stepping import GROUND, RUNNING, wind_at
from ramair.environment.turbulence import advance_turbulence, start_turbulence
from ramair.errors import InputError
from ramair.layout import Layout, Slot
from ramair.mission.closed_loop import Guidance, Steps, Turbulence, Winds
from ramair.mission.gnc.layout import (
    FLARE,
    G0,
    GLIDE_POINTS,
    GP,
    GS,
    GUIDANCE_PARAMS,
    GUIDANCE_STATE,
)
from ramair.mission.gnc.start import start_guidance_at
from ramair.mission.plant_step import advance, sense, start_drop, stop, touchdown

REDUCED_PARAMS = Layout(
    "reduced params",
    (
        Slot("speed_factor", "—", "factor on the airspeed and the turn rate (the dispersions)"),
        Slot("sink_factor", "—", "factor on the rate of descent (the dispersions)"),
        Slot("turn_fast", "—", "the fraction of the turn rate's response that is fast"),
        Slot("turn_lag_fast", "s", "its time constant"),
        Slot("turn_lag", "s", "the time constant of the rest"),
        Slot("flare_u", "m/s", "the flare's mean horizontal airspeed, to its softest touchdown"),
        Slot("flare_w", "m/s", "… and its mean rate of descent"),
        Slot("rho_ref", "kg/m³", "density the glide table holds at"),
    ),
)
RP = REDUCED_PARAMS.index
#: The plant's state: north, east (m), the canopy's altitude (m MSL), heading ψ (rad), and
#: the fast and the slow parts of its turn rate r (rad/s).
N_, E_, H_, PSI_, R_FAST, R_SLOW = 0, 1, 2, 3, 4, 5
STATE_SIZE = 6
#: landing's columns: north, east (m), rate of descent, ground speed (m/s), course and
#: heading ψ (rad).
LANDING_SIZE = 6


@njit(cache=True, inline="always")
def _glide(gp, brake):  # pragma: no cover - compiled
    """Airspeed and sink (m/s) of the trimmed glide at symmetric brake `brake` (rad),
    linear between the tabulated brakes, held beyond the glide control's largest."""
    top = gp[GP.GLIDE_BRAKE]
    if top <= 0.0 or brake <= 0.0:
        return gp[GP.GLIDE_U], gp[GP.GLIDE_W]
    s = (GLIDE_POINTS - 1) * min(brake, top) / top
    k = min(int(s), GLIDE_POINTS - 2)
    f = s - k
    u = gp[GP.GLIDE_U + k] * (1.0 - f) + gp[GP.GLIDE_U + k + 1] * f
    w = gp[GP.GLIDE_W + k] * (1.0 - f) + gp[GP.GLIDE_W + k + 1] * f
    return u, w


@njit(cache=True, inline="always")
def _linear(x, xs, ys):  # pragma: no cover - compiled
    """ys at x, linear in the rising xs, held beyond their ends."""
    n = xs.size
    if x <= xs[0]:
        return ys[0]
    if x >= xs[n - 1]:
        return ys[n - 1]
    k = np.searchsorted(xs, x) - 1
    f = (x - xs[k]) / (xs[k + 1] - xs[k])
    return ys[k] * (1.0 - f) + ys[k + 1] * f


@njit(cache=True, inline="always")
def _bilinear(x, y, xs, ys, table):  # pragma: no cover - compiled
    """table (xs × ys) at (x, y), bilinear in the rising xs and ys, held beyond their ends."""
    i = min(max(np.searchsorted(xs, x) - 1, 0), xs.size - 2)
    fx = min(max((x - xs[i]) / (xs[i + 1] - xs[i]), 0.0), 1.0)
    k = min(max(np.searchsorted(ys, y) - 1, 0), ys.size - 2)
    fy = min(max((y - ys[k]) / (ys[k + 1] - ys[k]), 0.0), 1.0)
    low = table[i, k] * (1.0 - fy) + table[i, k + 1] * fy
    high = table[i + 1, k] * (1.0 - fy) + table[i + 1, k + 1] * fy
    return low * (1.0 - fx) + high * fx


#: The reduced plant's kind (`plant_step`: it flies in `flight`'s one per-drop driver).
Reduced = namedtuple("Reduced", "code")
REDUCED = Reduced(2)
#: What the reduced plant flies by, beside each drop's REDUCED_PARAMS (its `ModelParams`):
#: the density (kg/m³) at rising altitudes (m MSL); the steady turn rate (rad/s) at
#: symmetric brakes × asymmetric deflections (rad) at the reference density, the turn's
#: sink over the load factor's and its horizontal airspeed over the straight glide's there.
ReducedTables = namedtuple(
    "ReducedTables", "rho_altitude rho turn_brake turn_deflection turn_rate turn_sink turn_speed"
)
# Its scratch (the driver's `air`): the last step's airspeed and wind, the step's ground
# velocity and steady turn rate (worked out before the control period), the turn lags'
# decays over a step.
_SPEED, _AIR_N, _AIR_E, _VN, _VE, _VD, _STEADY, _DECAY_FAST, _DECAY_SLOW = range(9)


def _reduced(kind) -> bool:
    return getattr(kind, "instance_class", None) is Reduced


@overload(in_batch, inline="always")
def _reduced_in_batch(kind):
    if not _reduced(kind):
        return None
    return lambda kind: kind  # one kind, serial or parallel


@overload(start_drop, inline="always")
def _reduced_start(kind, x, dt, gp, gs, prm, kd, air, tz, scale, seed, gusts, wind_h, wind_v):
    if not _reduced(kind):
        return None

    def start(kind, x, dt, gp, gs, prm, kd, air, tz, scale, seed, gusts, wind_h, wind_v):
        if scale > 0.0:
            start_turbulence(seed, tz)
        start_guidance_at(x[N_], x[E_], x[H_], gp, gs)  # the final leg from the line flown
        air[_SPEED] = -1.0  # no step yet
        air[_DECAY_FAST] = 1.0 - np.exp(-dt / prm[RP.TURN_LAG_FAST])
        air[_DECAY_SLOW] = 1.0 - np.exp(-dt / prm[RP.TURN_LAG])

    return start


def _reduced_rates(kind, control, x, t, dt, gusts, wind_h, wind_v, wv, wg, wr, prm, tables, gp,
                   gs, cv, air, tz, g, scale, turb_h, turb_p):  # fmt: skip  # pragma: no cover
    # its name is one of `compiled.BATCH_KERNELS`: the glider flies the batch kernel alone,
    # and what its step calls (the wind, the turbulence) is inlined into it
    turn_s, turn_d = tables.turn_brake, tables.turn_deflection
    wind_at(t, x[H_], gusts, wind_h, wind_v, wv, wg, wr)
    brake = min(cv[0, 0], cv[0, 1])
    asym = cv[0, 1] - cv[0, 0]  # + pulls the right side: turns right
    u, w = _glide(gp, brake)
    if gs[GS.PHASE] == FLARE:  # the flare's own glide, from its start to touchdown
        u, w = prm[RP.FLARE_U], prm[RP.FLARE_W]
    k = prm[RP.SPEED_FACTOR] * np.sqrt(prm[RP.RHO_REF] / _linear(x[H_], tables.rho_altitude,
                                                                 tables.rho))  # fmt: skip
    u *= k
    w *= k * prm[RP.SINK_FACTOR] / prm[RP.SPEED_FACTOR]
    r = x[R_FAST] + x[R_SLOW]
    # a turn flies slower over the ground (banked, slipping), and sinks faster: the load
    # factor's 1/cos^{3/2}φ and the drag of the brake pulled (the turns' beyond it)
    u *= _bilinear(brake, abs(asym), turn_s, turn_d, tables.turn_speed)
    w *= (1.0 + (u * r / G0) ** 2) ** 0.75 * _bilinear(
        brake, abs(asym), turn_s, turn_d, tables.turn_sink
    )
    c, sn = np.cos(x[PSI_]), np.sin(x[PSI_])
    if scale > 0.0:
        advance_turbulence(tz, dt, np.sqrt(u * u + w * w), x[H_], turb_h, turb_p, scale, g)
    # energy: the canopy keeps its momentum, so the wind's change along its heading
    # since the last step (its descent through the shear) changes its airspeed at once;
    # regaining the glide's airspeed — that one, or the new one after a change of brakes
    # or density — costs height, ½(V² − V'²)/g (the flare's glide has its own in it)
    speed = np.sqrt(u * u + w * w)
    if air[_SPEED] < 0.0:
        air[_SPEED], air[_AIR_N], air[_AIR_E] = speed, wv[0], wv[1]
    met = air[_SPEED] - ((wv[0] - air[_AIR_N]) * c + (wv[1] - air[_AIR_E]) * sn)
    climb = 0.0 if gs[GS.PHASE] == FLARE else (met * met - speed * speed) / (2.0 * G0 * dt)
    air[_SPEED], air[_AIR_N], air[_AIR_E] = speed, wv[0], wv[1]
    vn = u * c + wv[0] + g[0] * c - g[1] * sn
    ve = u * sn + wv[1] + g[0] * sn + g[1] * c
    vd = w + wv[2] + g[2] - climb
    air[_VN], air[_VE], air[_VD] = vn, ve, vd
    # the steady turn at these brakes (the step's turn, whatever the control period sets)
    air[_STEADY] = np.sign(asym) * _bilinear(
        brake, abs(asym), turn_s, turn_d, tables.turn_rate
    ) * k  # fmt: skip
    # §8.3's boundary on the turn in the air: u the airspeed
    return x[N_], x[E_], x[H_], vn, ve, vd, x[PSI_], r, u


@overload(sense, inline="always")
def _reduced_sense(kind, control, x, t, dt, gusts, wind_h, wind_v, wv, wg, wr, prm, tables, gp,
                   gs, cv, air, tz, g, scale, turb_h, turb_p):  # fmt: skip
    if not _reduced(kind):
        return None

    return _reduced_rates


@overload(advance, inline="always")
def _reduced_advance(kind, x, t, dt, ct, cv, gusts, wind_h, wind_v, prm, tables, kd, ksum, tmp,
                     air, work, tz, g, scale, turb_h, turb_p):  # fmt: skip
    if not _reduced(kind):
        return None

    def step(kind, x, t, dt, ct, cv, gusts, wind_h, wind_v, prm, tables, kd, ksum, tmp, air,
             work, tz, g, scale, turb_h, turb_p):  # fmt: skip
        x[N_] += air[_VN] * dt
        x[E_] += air[_VE] * dt
        x[H_] -= air[_VD] * dt
        # the turn rate's two parts, each a first-order lag toward its share of the steady
        # rate, and the heading they turn through over the step, exactly
        fast, steady = prm[RP.TURN_FAST], air[_STEADY]
        decay_fast, decay_slow = air[_DECAY_FAST], air[_DECAY_SLOW]
        a, b = fast * steady - x[R_FAST], (1.0 - fast) * steady - x[R_SLOW]
        x[PSI_] += (
            steady * dt - a * prm[RP.TURN_LAG_FAST] * decay_fast
            - b * prm[RP.TURN_LAG] * decay_slow
        )  # fmt: skip
        x[R_FAST] += a * decay_fast
        x[R_SLOW] += b * decay_slow

    return step


@overload(stop, inline="always")
def _reduced_stop(kind, x, prm, gp):
    if not _reduced(kind):
        return None

    def landed(kind, x, prm, gp):  # the canopy's altitude at touchdown
        return GROUND if x[H_] <= gp[GP.GROUND] + gp[GP.REACH] else RUNNING

    return landed


@overload(touchdown, inline="always")
def _reduced_touchdown(kind, code, prev, x, dt, prm, gp, air, landing):
    if not _reduced(kind):
        return None

    def land(kind, code, prev, x, dt, prm, gp, air, landing):
        ground = gp[GP.GROUND] + gp[GP.REACH]
        h0 = prev[H_]
        f = (h0 - ground) / (h0 - x[H_]) if h0 > x[H_] else 1.0
        vn, ve = air[_VN], air[_VE]
        landing[0] = x[N_] - (1.0 - f) * vn * dt
        landing[1] = x[E_] - (1.0 - f) * ve * dt
        landing[2] = air[_VD]
        landing[3] = np.hypot(vn, ve)
        landing[4] = np.arctan2(ve, vn)
        landing[5] = x[PSI_]
        return f

    return land


keep_cache_current(globals())


# --- the Python side ---------------------------------------------------------------------


def turn_response(
    model, deflection: float = math.radians(20.0), altitude: float = 1000.0
) -> tuple[float, float, float]:
    """The system's turn rate after a step of asymmetric deflection (rad) in the 6-DOF, as
    two first-order lags: (a, τ_fast, τ_slow), r(t)/r_∞ = a (1 − e^{−t/τ_fast}) + (1 − a)
    (1 − e^{−t/τ_slow}) fitted over the 60 s after the step (least squares) — the canopy
    yaws at once, the payload's roll into the turn follows."""
    from scipy.optimize import curve_fit

    from ramair.dynamics.inputs import ControlSchedule, Ramp
    from ramair.dynamics.integrate import simulate
    from ramair.mission.gnc.navigation import heading_rate

    x0, _ = model.equilibrium(0.0, altitude)
    start = 2.0
    step = ControlSchedule((Ramp(start, 0.0, deflection, "right"),))
    h = simulate(model, x0, start + 80.0, dt=0.02, controls=step, record_every=5)
    rate = np.array([heading_rate(x) for x in h.states[0]])
    t = h.t - start
    steady = float(np.mean(rate[t >= 60.0]))
    after = (t >= 0.0) & (t <= 60.0)

    def two_lags(t, a, fast, slow):
        return a * (1.0 - np.exp(-t / fast)) + (1.0 - a) * (1.0 - np.exp(-t / slow))

    (a, fast, slow), _ = curve_fit(
        two_lags, t[after], rate[after] / steady, p0=(0.4, 0.3, 8.0),
        bounds=([0.0, 0.01, 0.5], [1.0, 5.0, 120.0]),
    )  # fmt: skip
    return float(a), float(fast), float(slow)


def flare_glide(model, gp, altitude: float) -> tuple[float, float]:
    """The flare of dynamics `model` (§7) as a glide: its mean horizontal airspeed and
    rate of descent (m/s) from the pull (both brakes to the guidance's flare brake at its
    line speed, from the trimmed glide at `altitude`, m) to its smallest rate of descent —
    the touchdown the flare height is chosen for."""
    from ramair.dynamics.eom import S6
    from ramair.dynamics.inputs import ControlSchedule, Ramp
    from ramair.dynamics.integrate import simulate
    from ramair.mission.gnc.navigation import ground_velocity

    brake, rate = float(gp[GP.FLARE_BRAKE]), float(gp[GP.BRAKE_RATE])
    x0, _ = model.equilibrium(0.0, altitude)
    start = 1.0
    pull = ControlSchedule((Ramp(start, brake / rate, brake),))
    h = simulate(model, x0, start + 20.0, dt=0.02, controls=pull)
    s = h.states[0]
    down = np.array([ground_velocity(x)[2] for x in s])
    after = np.flatnonzero(h.t >= start)
    end = after[np.argmin(down[after])]
    first = after[0]
    time = h.t[end] - h.t[first]
    run = np.hypot(s[end, S6.X] - s[first, S6.X], s[end, S6.Y] - s[first, S6.Y])
    return float(run / time), float((s[first, S6.Z] - s[end, S6.Z]) / -time)


#: Points of the smoothed response table (over the same range).
SMOOTH_POINTS = 201


def _smooth(response: np.ndarray) -> np.ndarray:
    """The response table (…, RESPONSE_POINTS over −1 … 1) on SMOOTH_POINTS: a cubic spline
    through each row's trims — the glide's response is far from linear (the small system's
    sink rises 5 % at drag −5 % and 26 % at −20 %, its trim α moving) — held beyond the
    last that trims (NaN: none there; the middle is the nominal system, which does)."""
    from scipy.interpolate import CubicSpline

    unit = np.linspace(-1.0, 1.0, RESPONSE_POINTS)
    fine = np.linspace(-1.0, 1.0, SMOOTH_POINTS)
    rows = response.reshape(-1, RESPONSE_POINTS)
    out = np.empty((rows.shape[0], SMOOTH_POINTS))
    middle = RESPONSE_POINTS // 2
    for row, smooth in zip(rows, out, strict=True):
        good = np.isfinite(row)
        low, high = middle, middle  # the run of trims about the middle
        while low > 0 and good[low - 1]:
            low -= 1
        while high < RESPONSE_POINTS - 1 and good[high + 1]:
            high += 1
        x, y = unit[low : high + 1], row[low : high + 1]
        smooth[:] = CubicSpline(x, y)(np.clip(fine, x[0], x[-1])) if x.size > 2 else 0.0
    return out.reshape(*response.shape[:-1], SMOOTH_POINTS)


def braked_turns(model, brakes, deflections, altitude: float, duration: float = 90.0):
    """The steady turns of dynamics `model` at symmetric brakes `brakes` (rad) with one
    side pulled further by each of `deflections` (rad), from the trimmed braked glide near
    `altitude` (m; the turn read over the last quarter of `duration` s, one batch): their
    rates (rad/s) at the density of `altitude` (V ∝ 1/√ρ: at one deflection the radius
    holds), their sinks over the straight braked glide's times the load factor's — the
    drag of the brake pulled — and their horizontal airspeeds over the straight glide's
    (brakes × deflections each). Braked, a turn is slower: at
    half brakes the standard system's turn rate is some 60 % of its unbraked one."""
    from ramair.dynamics.inputs import ControlSchedule, Ramp
    from ramair.dynamics.integrate import simulate
    from ramair.mission.gnc.navigation import ground_velocity, heading_rate

    env = model.environment
    reference = float(env.density(np.array([altitude]))[0])
    start = altitude + 8.0 * duration * 0.75  # the window about the altitude asked
    pairs = [(float(b), float(d)) for b in brakes for d in deflections]
    states, schedules, straight = [], [], {}
    for b in brakes:
        x0, _ = model.equilibrium(float(b), start)
        straight[float(b)] = (x0, ground_velocity(x0)[2])
    for b, d in pairs:
        states.append(straight[b][0])
        schedules.append(ControlSchedule((Ramp(1.0, 0.0, min(b + d, model.system.brakes.max),
                                               "right"),), initial=(b, b)))  # fmt: skip
    h = simulate(model, np.array(states), duration, dt=0.02, controls=schedules, record_every=5)
    late = h.t >= 0.75 * duration
    rates, sinks, speeds = np.empty(len(pairs)), np.empty(len(pairs)), np.empty(len(pairs))
    for k, (b, _) in enumerate(pairs):
        s = h.states[k][late]
        rate = np.array([heading_rate(x) for x in s])
        v = np.array([ground_velocity(x) for x in s])
        speed = np.hypot(v[:, 0], v[:, 1])  # calm air: the horizontal airspeed
        density = env.density(-s[:, 2])
        # the straight glide's sink at these heights: √(ρ_start/ρ) times the start's
        thinner = np.sqrt(float(env.density(np.array([start]))[0]) / density)
        x0 = straight[b][0]
        sink, level = straight[b][1] * thinner, np.hypot(*ground_velocity(x0)[:2]) * thinner
        rates[k] = np.mean(np.abs(rate) * np.sqrt(density / reference))
        sinks[k] = np.mean(v[:, 2] / (sink * (1.0 + (speed * rate / G0) ** 2) ** 0.75))
        speeds[k] = np.mean(speed / level)
    shape = (len(brakes), len(deflections))
    return rates.reshape(shape), sinks.reshape(shape), speeds.reshape(shape)


#: Symmetric brakes (fractions of the glide control's largest) of the turn table.
TURN_BRAKES = (0.0, 0.5, 1.0)
#: Asymmetric deflections (fractions of the largest the guidance asks) of the turn table.
TURN_FRACTIONS = (0.05, 0.125, 0.25, 0.375, 0.5, 0.75, 1.0)
#: The largest changes (±) of the dispersed quantities the glide's response is tabulated
#: over (RESPONSE_POINTS evenly, held beyond): the payload mass and the aerodynamic factors
#: (fractions), the rigging angle (rad) — 4σ of the default dispersions and more.
RESPONSE_RANGE = (0.12, math.radians(2.0), 0.15, 0.25)
RESPONSE_POINTS = 11


@dataclass(frozen=True, eq=False)
class ReducedPlant:
    """What the kinematic glider knows of a system: its turn tables at symmetric brakes
    turn_brake × asymmetric deflections turn_deflection (rad; `braked_turns`) — the steady
    turn rate (rad/s, at the density rho_ref), the turn's sink over the load factor's and
    its horizontal airspeed over the straight glide's — its turn's step response as two lags
    (`turn_response`), its flare's mean glide (`flare_glide`), the density table
    (m MSL → kg/m³) and the density its glide table holds at, and the response of its
    trimmed glide to the payload mass (a fraction), the rigging angle (rad), and the lift
    and drag factors (fractions): ln u and ln w of the §6 trims of the varied models over
    ± RESPONSE_RANGE at RESPONSE_POINTS, a cubic spline through them (`response`: 4 × rows
    ln u, ln w × SMOOTH_POINTS), the four effects added."""

    turn_brake: np.ndarray = field(repr=False)
    turn_deflection: np.ndarray = field(repr=False)
    turn_rate: np.ndarray = field(repr=False)
    turn_sink: np.ndarray = field(repr=False)
    turn_speed: np.ndarray = field(repr=False)
    turn_lags: tuple[float, float, float]  # (fast fraction, τ_fast s, τ_slow s)
    flare: tuple[float, float]  # the flare's mean horizontal airspeed and sink (m/s)
    rho_altitude: np.ndarray = field(repr=False)
    rho: np.ndarray = field(repr=False)
    rho_ref: float
    response: np.ndarray = field(repr=False)  # (4, 2, SMOOTH_POINTS)

    @classmethod
    def of(cls, model, gp, top: float) -> ReducedPlant:
        """The plant of dynamics `model` (a 6-DOF) with guidance parameters `gp`
        (`guidance_params`) for drops from altitude `top` (m MSL) down to its ground."""
        from ramair.steady.trim import NoTrimError, trim

        system, env = model.system, model.environment
        ground = float(gp[GP.GROUND])
        low = ground + 200.0  # where guidance_params trims the glide table
        largest = min(float(gp[GP.MAX_ASYM]), system.brakes.max)
        deflections = largest * np.array(TURN_FRACTIONS)
        # the symmetric brakes flown outside the flare are the glide control's; without one
        # (glide_brake_fraction 0) the table still needs an axis, and half brakes give it
        top_brake = float(gp[GP.GLIDE_BRAKE]) or 0.5 * system.brakes.max
        braking = top_brake * np.array(TURN_BRAKES)
        rates, sinks, speeds = braked_turns(model, braking, deflections, low)
        heights = np.linspace(ground - 50.0, top + 500.0, 200)
        base = trim(system, 0.0, low, aero=model.aero)

        def glide(varied):
            t = trim(varied.system, 0.0, low, aero=varied.aero)
            return math.log(t.u / base.u), math.log(t.w / base.w)

        m0, mu0 = system.payload.mass, system.rigging.angle
        varied = (
            lambda c: model.varied(payload_mass=m0 * (1.0 + c)),
            lambda c: model.varied(rigging=mu0 + c),
            lambda c: model.with_aero_factors(1.0 + c, 1.0),
            lambda c: model.with_aero_factors(1.0, 1.0 + c),
        )
        unit = np.linspace(-1.0, 1.0, RESPONSE_POINTS)
        response = np.full((4, 2, RESPONSE_POINTS), np.nan)
        for k, (make, top_change) in enumerate(zip(varied, RESPONSE_RANGE, strict=True)):
            for i, c in enumerate(top_change * unit):
                try:
                    response[k, :, i] = glide(make(float(c)))
                except NoTrimError:  # beyond where this system trims: held from the last
                    pass
        response = _smooth(response)
        return cls(
            braking,
            np.concatenate([[0.0], deflections]),
            np.concatenate([np.zeros((braking.size, 1)), rates], axis=1),
            np.concatenate([np.ones((braking.size, 1)), sinks], axis=1),
            np.concatenate([np.ones((braking.size, 1)), speeds], axis=1),
            turn_response(model, altitude=low + 500.0),
            flare_glide(model, gp, low),
            heights,
            np.asarray(env.density(heights), dtype=float),
            float(env.density(np.array([low]))[0]),
            response,
        )

    def params(self, mass=0.0, rigging=0.0, lift=0.0, drag=0.0) -> np.ndarray:
        """REDUCED_PARAMS (N × size) of drops whose payload mass, rigging angle (rad), lift
        and drag factors are changed by the arrays given (mass, lift, drag: fractions)."""
        change = np.stack(np.broadcast_arrays(*(np.atleast_1d(np.asarray(a, float))
                                                for a in (mass, rigging, lift, drag))))  # fmt: skip
        log_u, log_w = np.zeros(change.shape[1]), np.zeros(change.shape[1])
        unit = np.linspace(-1.0, 1.0, SMOOTH_POINTS)
        for k, top_change in enumerate(RESPONSE_RANGE):
            log_u += np.interp(change[k], top_change * unit, self.response[k, 0])
            log_w += np.interp(change[k], top_change * unit, self.response[k, 1])
        rp = np.zeros((change.shape[1], REDUCED_PARAMS.size))
        rp[:, RP.SPEED_FACTOR] = np.exp(log_u)
        rp[:, RP.SINK_FACTOR] = np.exp(log_w)
        rp[:, RP.TURN_FAST], rp[:, RP.TURN_LAG_FAST], rp[:, RP.TURN_LAG] = self.turn_lags
        rp[:, RP.FLARE_U], rp[:, RP.FLARE_W] = self.flare
        rp[:, RP.RHO_REF] = self.rho_ref
        return rp


@dataclass(frozen=True, eq=False)
class ReducedFlight:
    """N drops of the reduced plant: each one's status (GROUND: landed), stop time (s),
    touchdown (LANDING_SIZE) and time past §8.3's spiral boundary (s, in all and its
    longest spell); its end states (N × STATE_SIZE)."""

    status: np.ndarray
    stopped_at: np.ndarray
    landing: np.ndarray
    spiral_total: np.ndarray
    spiral_longest: np.ndarray
    states: np.ndarray = field(repr=False)

    def touchdown(self, k: int = 0):
        """Drop k's touchdown (AnalysisError if it did not land)."""
        from ramair.errors import AnalysisError
        from ramair.mission.flight import Touchdown

        if int(self.status[k]) != GROUND:
            raise AnalysisError("the reduced-order drop did not reach the ground in its time")
        n, e, w, u, course, heading = (float(v) for v in self.landing[k])
        return Touchdown(n, e, w, u, heading, float(self.stopped_at[k]), course)


def fly_reduced(
    plant: ReducedPlant,
    start: np.ndarray,
    gp,
    rp=None,
    wind=None,
    duration: float = 3600.0,
    period: float = 0.2,
    substeps: int = 1,
    turbulence=None,
    turbulence_scale=1.0,
    turbulence_seed=None,
    navigation_seed=None,
    brakes=(0.0, 0.0),
    guidance_law="phased",
    lp=None,
) -> ReducedFlight:
    """Fly N drops of the reduced plant from `start` (N × STATE_SIZE, or one: m north and
    east of the target, the canopy's altitude m MSL, heading rad, the turn rate's two
    parts rad/s),
    the guidance `gp` (one vector or one per drop) setting the brakes every `period` s,
    the plant stepped `substeps` times a period; rp: REDUCED_PARAMS, one per drop (default
    the undispersed `plant.params()`); wind, turbulence and seeds as `flight.fly`'s;
    brakes: the left and right brakes (rad) the drops start with — held by an unguided one
    (the law "none"), as a stuck toggle would hold them; guidance_law and lp as
    `flight.fly`'s."""
    from ramair.dynamics.eom import RIGID_STATE, S6
    from ramair.dynamics.integrate import _gusts
    from ramair.environment.wind import WindProfile
    from ramair.mission.flight import _law_inputs, _per_drop, _turbulence_inputs, _winds

    x = np.array(start, dtype=float, ndmin=2)
    n = x.shape[0]
    if x.shape[1] != STATE_SIZE:
        raise InputError("start", x.shape, f"must be N × {STATE_SIZE} (north, east, h, ψ, r, r)")
    if isinstance(substeps, bool) or int(substeps) != substeps or substeps < 1:
        raise InputError("substeps", substeps, "must be a whole number ≥ 1")
    if not period > 0.0:
        raise InputError("control_period", period, "must be > 0 s")
    gps = np.array(
        np.broadcast_to(np.asarray(gp, float), (n, GUIDANCE_PARAMS.size)), float, order="C"
    )
    if navigation_seed is None:
        gps[:, GP.SEED] += np.arange(n)
    else:
        gps[:, GP.SEED] = np.asarray(_per_drop(navigation_seed, n, "navigation_seed"), float)
    chosen, lps = _law_inputs(guidance_law, lp, gps)
    rp = plant.params() if rp is None else np.asarray(rp, float)
    rp = np.ascontiguousarray(np.broadcast_to(rp, (n, REDUCED_PARAMS.size)), dtype=float)
    dt = period / int(substeps)
    held = np.array(np.broadcast_to(np.asarray(brakes, dtype=float), (n, 2)))
    if (
        np.any(~np.isfinite(held))
        or np.any(held < 0.0)
        or np.any(held > gps[:, GP.BRAKE_MAX, None])
    ):
        raise InputError("brakes", held.tolist(), "must be from 0 to full brakes (rad)")
    winds = [w or WindProfile.calm() for w in _per_drop(wind, n, "wind")]
    wind_h, wind_v = _winds(winds, n)
    x6 = np.zeros((n, RIGID_STATE.size))
    x6[:, S6.Z] = -x[:, H_]  # the start's altitudes: the turbulence table reaches them
    turb_h, turb_p, turb_scale, turb_seed = _turbulence_inputs(
        turbulence, turbulence_scale, turbulence_seed, n, gps, x6, float(gps[0, GP.GROUND])
    )
    from ramair.dynamics.stepping import ModelParams
    from ramair.mission.flight import Records, run_guided

    status = np.zeros(n, dtype=np.int64)
    stopped = np.full(n, np.nan)
    landing = np.full((n, LANDING_SIZE), np.nan)
    spiral = np.zeros((n, 2))
    tables = ReducedTables(
        *(
            np.ascontiguousarray(a, dtype=float)
            for a in (
                plant.rho_altitude, plant.rho, plant.turn_brake, plant.turn_deflection,
                plant.turn_rate, plant.turn_sink, plant.turn_speed,
            )
        ),
    )  # fmt: skip
    nsteps = round(duration / dt)
    run_guided(
        chosen.compiled,
        x,
        Steps(dt, nsteps, int(substeps), nsteps + 1),  # no records: the touchdown alone
        ModelParams(REDUCED, rp),
        tables,
        Winds(_gusts(None, n), wind_h, wind_v),
        Guidance(gps, lps, np.zeros((n, GUIDANCE_STATE.size)), held),
        Turbulence(turb_h, turb_p, turb_scale, turb_seed),
        Records(
            np.full((n, 1, STATE_SIZE), np.nan), np.full((n, 1, 2), np.nan),
            np.full((n, 1), np.nan), status, stopped, landing, spiral,
        ),
    )  # fmt: skip
    return ReducedFlight(status, stopped, landing, spiral[:, 0], spiral[:, 1], x)


def start_of(state6: np.ndarray) -> np.ndarray:
    """The reduced plant's start (STATE_SIZE) of a dynamics state (6-DOF or 9-DOF): its
    position, altitude and heading; no turn."""
    from ramair.dynamics.eom import S6

    x = np.asarray(state6, dtype=float)
    return np.array([x[S6.X], x[S6.Y], -x[S6.Z], x[S6.PSI], 0.0, 0.0])
