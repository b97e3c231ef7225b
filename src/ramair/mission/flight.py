"""Guided flight: N drops flown in one compiled call, their guidance and control inside the
loop (`ramair.mission.gnc`, through the shared control period of
`ramair.mission.closed_loop`), without a call back into Python per control period.

One per-drop driver (`_fly_one`) flies every plant: the dynamics models (the 6-DOF or the
9-DOF, `ramair.dynamics.stepping`, their parts of a drop here) and the reduced-order glider
(`ramair.mission.reduced`), each through its kind's `plant_step` overloads. The brakes the
law sets at the start of each control period are held through it; each drop stops when it
reaches the ground, its touchdown interpolated within the last step. The law is an
argument (a compiled guidance law of `ramair.mission.gnc.laws`): the kernel is compiled
once for every law.
"""

from __future__ import annotations

import math
from collections import namedtuple
from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np
from numba import njit, prange
from numba.extending import overload

from ramair.compiled import into_batch_kernels, keep_cache_current, renamed
from ramair.dynamics.eom import FAST, PA, S6
from ramair.dynamics.kinds import _MODEL as DYNAMICS_KINDS
from ramair.dynamics.kinds import in_batch, payload_altitude_of
from ramair.dynamics.stepping import (
    GROUND,
    PARALLEL_FROM,
    RUNNING,
    ModelParams,
    step_one,
    stop_code,
    wind_at,
)
from ramair.dynamics.two_body import WORK
from ramair.environment.turbulence import STATE_SIZE as TURBULENCE_SIZE
from ramair.environment.turbulence import advance_turbulence, start_turbulence
from ramair.errors import AnalysisError, InputError
from ramair.mission.closed_loop import Guidance, Steps, Turbulence, Winds, control_period
from ramair.mission.gnc.laws import GuidanceLaw, LawContext, law
from ramair.mission.gnc.layout import (
    AIR_POINTS,
    AIR_STEP,
    FORECAST_POINTS,
    GLIDE_POINTS,
    GP,
    GS,
    GUIDANCE_PARAMS,
    GUIDANCE_STATE,
    NAV_GPS,
    NAV_SIZE,
    NAV_TRUE,
    PHASE_NAMES,
)
from ramair.mission.gnc.navigation import ground_velocity, heading_rate
from ramair.mission.gnc.start import start_guidance
from ramair.mission.plant_step import advance, sense, start_drop, stop, touchdown
from ramair.mission.reduced import REDUCED  # noqa: F401  (its plant_step overloads)
from ramair.mission.settings import GuidanceSettings
from ramair.quantities import Quantity, quantity


@njit(cache=True, inline=into_batch_kernels)
def _turbulence(x, kd, air, dt, tz, turb_h, turb_p, scale, g):  # pragma: no cover - compiled
    """Step drop x's turbulence over dt and put its gust (NED, m/s) into air[9:12]: along
    the horizontal air-relative path, across it and down, met at the airspeed — both from
    the last step's final stage (kd: C's velocity; air: the wind it met)."""
    dn, de, dd = kd[0] - air[0], kd[1] - air[1], kd[2] - air[2]
    speed = np.sqrt(dn * dn + de * de + dd * dd)
    advance_turbulence(tz, dt, speed, -x[S6.Z], turb_h, turb_p, scale, g)
    horizontal = np.hypot(dn, de)
    c, s = (dn / horizontal, de / horizontal) if horizontal > 1e-6 else (1.0, 0.0)
    air[9] = g[0] * c - g[1] * s
    air[10] = g[0] * s + g[1] * c
    air[11] = g[2]


#: What a batch writes: the records (N × slots × state, × 2 brakes, phases), each drop's
#: stop status, its stop time (s), its state at touchdown and its time past the spiral
#: boundary (N × 2: in all, the longest spell).
Records = namedtuple("Records", "states brakes phases status stopped_at landing spiral")


# --- the dynamics models' part of a drop (`plant_step`), for every kind of `kinds` -----


def _dynamics(kind) -> bool:
    return getattr(kind, "instance_class", None) in DYNAMICS_KINDS


@overload(start_drop, inline="always")
def _dynamics_start(kind, x, dt, gp, gs, prm, kd, air, tz, scale, seed, gusts, wind_h, wind_v):
    if not _dynamics(kind):
        return None

    def start(kind, x, dt, gp, gs, prm, kd, air, tz, scale, seed, gusts, wind_h, wind_v):
        start_guidance(x, gp, gs)  # the final leg from the line flown
        if scale > 0.0:  # the first step meets the air at the state's own speed
            start_turbulence(seed, tz)
            kd[0], kd[1], kd[2] = ground_velocity(x)
            wind_at(0.0, -x[S6.Z], gusts, wind_h, wind_v, air[0:3], air[3:6], air[6:9])

    return start


def _dynamics_read(kind, control, x, t, dt, gusts, wind_h, wind_v, wv, wg, wr, prm, tables, gp,
                   gs, cv, air, tz, g, scale, turb_h, turb_p):  # fmt: skip  # pragma: no cover
    if not control:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    wind_at(t, -x[S6.Z], gusts, wind_h, wind_v, wv, wg, wr)
    vn, ve, vd = ground_velocity(x)
    airspeed = np.hypot(vn - wv[0], ve - wv[1])
    return x[S6.X], x[S6.Y], -x[S6.Z], vn, ve, vd, x[S6.PSI], heading_rate(x), airspeed


def _dynamics_step(kind, x, t, dt, ct, cv, gusts, wind_h, wind_v, prm, tables, kd, ksum, tmp,
                   air, work, tz, g, scale, turb_h, turb_p):  # fmt: skip  # pragma: no cover
    if scale > 0.0:
        _turbulence(x, kd, air, dt, tz, turb_h, turb_p, scale, g)
    step_one(kind, x, t, dt, ct, cv, gusts, wind_h, wind_v, prm, tables, kd, ksum, tmp, air,
             work)  # fmt: skip


def _step_part(kind, serial, batch):
    """A dynamics model's part of a step for numba type `kind`: `serial`, or its copy `batch`
    for a parallel batch kernel's kind (`kinds.in_batch`); None for another plant's kind."""
    if not _dynamics(kind):
        return None
    return batch if DYNAMICS_KINDS[kind.instance_class] is not kind.instance_class else serial


# the parallel batch kernels' copies: what they call inlined (numba's parfor passes over
# step_one's body doubled the batch's speed), where the serial kernels call it
_batch_sense = renamed(_dynamics_read, "_batch_sense")
_batch_advance = renamed(_dynamics_step, "_batch_advance")


@overload(sense, inline="always")
def _dynamics_sense(kind, control, x, t, dt, gusts, wind_h, wind_v, wv, wg, wr, prm, tables,
                    gp, gs, cv, air, tz, g, scale, turb_h, turb_p):  # fmt: skip
    return _step_part(kind, _dynamics_read, _batch_sense)


@overload(advance, inline="always")
def _dynamics_advance(kind, x, t, dt, ct, cv, gusts, wind_h, wind_v, prm, tables, kd, ksum,
                      tmp, air, work, tz, g, scale, turb_h, turb_p):  # fmt: skip
    return _step_part(kind, _dynamics_step, _batch_advance)


@overload(stop, inline="always")
def _dynamics_stop(kind, x, prm, gp):
    if not _dynamics(kind):
        return None
    return lambda kind, x, prm, gp: stop_code(kind, x, prm, prm[PA.REACH])


@overload(touchdown, inline="always")
def _dynamics_touchdown(kind, code, prev, x, dt, prm, gp, air, landing):
    if not _dynamics(kind):
        return None

    def land(kind, code, prev, x, dt, prm, gp, air, landing):
        f = 1.0
        if code == GROUND:  # the touchdown within the step: payload altitude linear in t
            a0 = payload_altitude_of(kind, prev, prm) - prm[PA.GROUND]
            a1 = payload_altitude_of(kind, x, prm) - prm[PA.GROUND]
            f = a0 / (a0 - a1) if a0 > a1 else 1.0
        for i in range(x.size):
            landing[i] = prev[i] + f * (x[i] - prev[i])
        return f

    return land


# --- the one per-drop driver --------------------------------------------------------------


@njit(cache=True, inline=into_batch_kernels)
def _fly_one(
    law, kind, j, states, dt, nsteps, period, every, gusts, wind_h, wind_v, prm, tab, gp, lp,
    gstate, brakes, turb_h, turb_p, turb_scale, turb_seed, rec, rec_brakes, rec_phase, status,
    stopped_at, landing, spiral,
):  # fmt: skip  # pragma: no cover - compiled
    """Drop j of a batch of any plant (its `kind`: `plant_step`), flown by the guidance law
    `law` (LAW_SIGNATURE) from the brakes `brakes[j]` (held when it flies no guidance):
    run_guided's body, inlined into its parallel loops (`compiled.into_batch_kernels`),
    called by the serial kernel."""
    n = states.shape[1]
    x = states[j].copy()
    prev = x.copy()
    kd, ksum, tmp = np.empty(n), np.empty(n), np.empty(n)
    air, work = np.zeros(12), np.empty(WORK)
    scale = turb_scale[j]
    tz, g = np.empty(TURBULENCE_SIZE), np.zeros(3)
    wv, wg, wr = np.empty(3), np.empty(3), np.empty(3)
    ct, cv = np.zeros(1), np.zeros((1, 2))
    nav = np.empty(NAV_SIZE)
    # this drop's own: gusts, guidance state and parameters, plant parameters, wind
    gj, gsj, gpj, lpj, pj = gusts[j], gstate[j], gp[j], lp[j], prm[j]
    wh, wvj = wind_h[j], wind_v[j]
    guided = gpj[GP.GUIDED] != 0.0  # unguided: no navigation, no guidance; brakes held
    for i in range(n):
        rec[j, 0, i] = x[i]
    start_drop(kind, x, dt, gpj, gsj, pj, kd, air, tz, scale, turb_seed[j], gj, wh, wvj)
    gsj[GS.BRAKE_L], gsj[GS.BRAKE_R] = brakes[j, 0], brakes[j, 1]
    cv[0, 0], cv[0, 1] = brakes[j, 0], brakes[j, 1]
    beyond = 0.0  # s: the present spell past the spiral boundary
    for s in range(nsteps):
        t = s * dt
        control = s % period == 0
        north, east, h, vn, ve, vd, psi, rate, airspeed = sense(
            kind, control, x, t, dt, gj, wh, wvj, wv, wg, wr, pj, tab, gpj, gsj, cv, air, tz, g,
            scale, turb_h, turb_p,
        )  # fmt: skip
        if control:
            beyond = control_period(
                law, guided, j, t, period * dt, north, east, h, vn, ve, vd, psi, rate,
                airspeed, wv[0], wv[1], gpj, lpj, gsj, nav, spiral, beyond,
            )  # fmt: skip
            if guided:
                cv[0, 0], cv[0, 1] = gsj[GS.BRAKE_L], gsj[GS.BRAKE_R]
                ct[0] = t
        if s == 0:
            rec_brakes[j, 0, 0], rec_brakes[j, 0, 1] = cv[0, 0], cv[0, 1]
            rec_phase[j, 0] = gsj[GS.PHASE]
        for i in range(n):
            prev[i] = x[i]
        advance(
            kind, x, t, dt, ct, cv, gj, wh, wvj, pj, tab, kd, ksum, tmp, air, work, tz, g, scale,
            turb_h, turb_p,
        )  # fmt: skip
        code = stop(kind, x, pj, gpj)
        if (s + 1) % every == 0 or code != RUNNING:
            slot = (s + 1 + every - 1) // every
            if slot < rec.shape[1]:
                for i in range(n):
                    rec[j, slot, i] = x[i]
                rec_brakes[j, slot, 0], rec_brakes[j, slot, 1] = cv[0, 0], cv[0, 1]
                rec_phase[j, slot] = gsj[GS.PHASE]
        if code != RUNNING:
            status[j] = code
            f = touchdown(kind, code, prev, x, dt, pj, gpj, air, landing[j])
            stopped_at[j] = t + f * dt
            break
    for i in range(n):
        states[j, i] = x[i]


@njit(cache=True, parallel=True, error_model="numpy", fastmath=FAST)
def _run_guided(
    law, kind, states, dt, nsteps, period, every, gusts, wind_h, wind_v, prm, tab, gp, lp,
    gstate, brakes, turb_h, turb_p, turb_scale, turb_seed, rec, rec_brakes, rec_phase, status,
    stopped_at, landing, spiral,
):  # fmt: skip  # pragma: no cover
    """run_guided's parallel loop, over the records' arrays: unpacked inside a parallel
    loop, a record's arrays lost the drops' status."""
    kind = in_batch(kind)
    for j in prange(states.shape[0]):
        _fly_one(
            law, kind, j, states, dt, nsteps, period, every, gusts, wind_h, wind_v, prm, tab, gp,
            lp, gstate, brakes, turb_h, turb_p, turb_scale, turb_seed, rec, rec_brakes,
            rec_phase, status, stopped_at, landing, spiral,
        )  # fmt: skip


@njit(cache=True)
def run_guided(
    law, states, steps, dynamics, tables, winds, guidance, turbulence, out
):  # pragma: no cover - compiled
    """Fly every drop of `states` (N × the plant's state) up to steps.nsteps steps of
    steps.dt s, guided by `law` (a compiled guidance law, LAW_SIGNATURE:
    `ramair.mission.gnc.laws`), each with its own plant parameters (`stepping.ModelParams`:
    a dynamics model's, or the reduced glider's; the plant's tables `tables`: its
    AeroTables, or `reduced.ReducedTables`), air
    (`Winds`), guidance parameters, law parameters and guidance state (`Guidance`) and
    turbulence (`Turbulence`), the law setting the brakes every steps.period steps; into
    `out` (`Records`): a record every steps.every steps ([:, 0] the start; as many as they
    hold), each drop's status, on the ground its state at touchdown and its time, and its
    time past §8.3's spiral boundary in all and its longest spell (s)."""
    _run_guided(
        law, dynamics.kind, states, steps.dt, steps.nsteps, steps.period, steps.every,
        winds.gusts, winds.altitude, winds.velocity, dynamics.params, tables, guidance.params,
        guidance.law_params, guidance.state, guidance.brakes, turbulence.altitude,
        turbulence.table, turbulence.scale, turbulence.seed, out.states, out.brakes,
        out.phases, out.status, out.stopped_at, out.landing, out.spiral,
    )  # fmt: skip


@njit(cache=True, error_model="numpy", fastmath=FAST)
def run_serial(
    law, states, steps, dynamics, tables, winds, guidance, turbulence, out
):  # pragma: no cover - compiled
    """`run_guided` one drop after another, the body called rather than inlined: for a few
    drops (`ramair fly`), where compiling in seconds matters more than the parallel batch's
    speed (`ramair.compiled.BATCH_KERNELS`)."""
    for j in range(states.shape[0]):
        _fly_one(
            law, dynamics.kind, j, states, steps.dt, steps.nsteps, steps.period, steps.every,
            winds.gusts, winds.altitude, winds.velocity, dynamics.params, tables,
            guidance.params, guidance.law_params, guidance.state, guidance.brakes,
            turbulence.altitude, turbulence.table, turbulence.scale, turbulence.seed,
            out.states, out.brakes, out.phases, out.status, out.stopped_at, out.landing,
            out.spiral,
        )  # fmt: skip


keep_cache_current(globals())


# --- the Python side ---------------------------------------------------------------------


#: The forecast the guidance is given is tabulated every FORECAST_STEP m from the ground
#: (FORECAST_POINTS of them: 16.7 km).
FORECAST_STEP = 70.0
#: Without a forecast, the wind estimator starts from calm air with this σ (m/s).
UNKNOWN_WIND_SIGMA = 10.0
#: ... correlated over this height (m).
UNKNOWN_WIND_CORRELATION = 5000.0


def flare_height(model, brake: float, rate: float, altitude: float) -> float:
    """The height (m) the system loses from the start of a flare to its smallest rate of
    descent (its §7 flare response): pulling both brakes to `brake` (rad) at `rate` (rad/s)
    from the trimmed glide at `altitude` (m) — where to flare for the softest touchdown."""
    from ramair.dynamics.history import key_figures
    from ramair.dynamics.inputs import ControlSchedule, Ramp
    from ramair.dynamics.integrate import simulate

    x0, _ = model.equilibrium(0.0, altitude)
    pull = ControlSchedule((Ramp(1.0, brake / rate, brake),))
    return float(key_figures(simulate(model, x0, 20.0, controls=pull)).height_loss_to_min_w)


def turn_gain(system, altitude: float, deflection: float = math.radians(15.0)) -> float:
    """Asymmetric deflection per steady turn rate (rad per rad/s) of the system's turn
    flown in the 6-DOF at `deflection` (rad) near `altitude` (m)."""
    from ramair.dynamics.turn import flown_turn

    turn = flown_turn(system, deflection, altitude)
    return deflection / abs(turn.turn_rate)


def glide_air(model, altitude: float) -> float:
    """√(ρ_ISA/ρ) at `altitude` (m MSL) in the model's environment: the factor from the
    speeds of §6's trim (ISA) to the speeds in the drop's own air."""
    from ramair.environment.atmosphere import density

    env = getattr(model, "environment", None)
    if env is None:
        return 1.0
    return float(np.sqrt(density(altitude) / env.density(np.array([altitude]))[0]))


def guidance_params(model, settings: GuidanceSettings, ground: float, forecast=None) -> np.ndarray:
    """The shared GUIDANCE_PARAMS vector of `settings` for `model` over ground at `ground`
    (m MSL): the glide table from the trimmed glides near the ground, the controller's
    feedforward from the system's flown turn, the flare height from its flare response,
    the navigation's and the wind estimator's settings. forecast: the wind the drop is
    planned with (anything with `at(altitude)`), tabulated for the wind estimator. The
    law's own parameters are `law_params`'."""
    from ramair.dynamics.turn import flown_turn
    from ramair.environment.atmosphere import density
    from ramair.steady.trim import trim

    system = model.system
    low = ground + 200.0
    # the trimmed glides at brakes from 0 to the glide control's largest: the first is the
    # unbraked glide the final's timing, the S-turns and the sink are taken from. §6's trim
    # is in ISA air; the speeds are put into the drop's own air (V ∝ 1/√ρ at one α) — a hot
    # day's thinner air flies the final some 2 % faster
    glide_brake = settings.glide_brake * system.brakes.max
    air = glide_air(model, low)
    glides = [
        trim(system, float(b), low, aero=model.aero)
        for b in np.linspace(0.0, glide_brake, GLIDE_POINTS)
    ]
    u0, w0 = glides[0].u * air, glides[0].w * air
    brake = settings.flare_brake if settings.flare_brake is not None else system.brakes.max
    gp = GUIDANCE_PARAMS.zeros()
    gp[GP.GUIDED] = 1.0
    # the flown turns (ISA air too): at one deflection the radius holds, the rate goes as V
    gain = turn_gain(system, low) / air
    # the tightest turn: the rate flown at the largest asymmetric deflection (the response
    # saturates: not the small deflection's gain times it), within the limits asked
    largest = min(settings.max_asym, system.brakes.max)
    tightest = abs(flown_turn(system, largest, low).turn_rate) * air
    gp[GP.TURN_RATE] = min(settings.max_rate, tightest, settings.spiral_accel / u0)
    gp[GP.MAX_RATE], gp[GP.SPIRAL_ACCEL] = settings.max_rate, settings.spiral_accel
    gp[GP.RATE_GAIN] = gain
    gp[GP.KP], gp[GP.KI], gp[GP.MAX_ASYM] = settings.kp, settings.ki, settings.max_asym
    gp[GP.BRAKE_RATE], gp[GP.LAG] = settings.brake_rate, settings.lag
    gp[GP.FLARE_BRAKE] = brake
    gp[GP.BRAKE_MAX] = system.brakes.max
    gp[GP.FLARE_HEIGHT] = (
        settings.flare_height
        if settings.flare_height is not None
        else flare_height(model, brake, settings.brake_rate, low)
    )
    gp[GP.SINK], gp[GP.AIRSPEED] = w0, u0
    # the final's glide control: the trimmed glide at brakes from 0 to half of full
    gp[GP.GLIDE_BRAKE] = glide_brake
    for k, braked in enumerate(glides):
        gp[GP.GLIDE_U + k], gp[GP.GLIDE_W + k] = braked.u * air, braked.w * air
    gp[GP.GROUND] = ground
    # the glide's true airspeed aloft over its airspeed near the ground, at one α: √(ρ/ρ(h))
    env = getattr(model, "environment", None)
    heights = ground + AIR_STEP * np.arange(AIR_POINTS)
    rho = env.density(heights) if env is not None else np.array([density(h) for h in heights])
    rho_low = env.density(np.array([low]))[0] if env is not None else density(low)
    gp[GP.AIR_RATIO : GP.AIR_RATIO + AIR_POINTS] = np.sqrt(rho_low / np.asarray(rho, float))
    if forecast is not None:
        # the forecast the navigation's wind estimator starts from, from the ground up
        gp[GP.FORECAST_STEP] = FORECAST_STEP
        heights = ground + FORECAST_STEP * np.arange(FORECAST_POINTS)
        v = np.asarray(forecast.at(heights), dtype=float)
        gp[GP.FORECAST_N : GP.FORECAST_N + FORECAST_POINTS] = v[:, 0]
        gp[GP.FORECAST_E : GP.FORECAST_E + FORECAST_POINTS] = v[:, 1]
    gp[GP.REACH] = float(model.payload_offset[2])
    gp[GP.NAVIGATION] = NAV_GPS if settings.navigation == "gps" else NAV_TRUE
    for slot, value in (
        (GP.SIGMA_POSITION, settings.sigma_position),
        (GP.SIGMA_ALTITUDE, settings.sigma_altitude),
        (GP.GNSS_CORRELATION, settings.gnss_correlation),
        (GP.SIGMA_VELOCITY, settings.sigma_velocity),
        (GP.GPS_PERIOD, settings.gps_period),
        (GP.LATENCY, settings.latency),
        (GP.SIGMA_HEADING, settings.sigma_heading),
        (GP.HEADING_BIAS, settings.heading_bias),
        (GP.AGL_RANGE, settings.agl_range),
        (GP.SIGMA_AGL, settings.sigma_agl),
        (GP.EST_SIGMA_WIND, settings.est_sigma_wind),
        (GP.EST_CORRELATION, settings.est_correlation),
        (GP.EST_SIGMA_SPEED, settings.est_sigma_speed),
        (GP.EST_NOISE, settings.est_noise),
        (GP.SEED, settings.seed),
    ):
        gp[slot] = value
    if forecast is None:  # nothing known of the wind: calm, and a wide prior about it —
        # the wind itself, which holds over a longer height than a forecast's error does
        gp[GP.EST_SIGMA_WIND] = max(settings.est_sigma_wind, UNKNOWN_WIND_SIGMA)
        gp[GP.EST_CORRELATION] = max(settings.est_correlation, UNKNOWN_WIND_CORRELATION)
    return gp


def law_params(guidance_law, settings: GuidanceSettings, gp: np.ndarray, forecast=None):
    """The law's own parameter vector (`guidance_law`: a GuidanceLaw or its name) from
    `settings` and the shared parameters `gp` it was made beside (`guidance_params`: the
    ground, the unbraked glide, the turn rate reached), with the forecast the drop is
    planned with."""
    chosen = law(guidance_law) if isinstance(guidance_law, str) else guidance_law
    context = LawContext(
        float(gp[GP.GROUND]),
        float(gp[GP.AIRSPEED]),
        float(gp[GP.SINK]),
        float(gp[GP.TURN_RATE]),
        forecast,
    )
    return np.asarray(chosen.parameters(settings, context), dtype=float)


@dataclass(frozen=True)
class Touchdown:
    """Where and how a drop landed: the payload's north-east offset from the target (m),
    its speeds over the ground (m/s; w down), the canopy's heading ψ (rad: where it points,
    which a landing into the wind is judged by), the time (s) and the payload's course over
    the ground (rad: in a crosswind it is off the heading by the drift angle)."""

    north: float
    east: float
    w: float
    u: float
    heading: float
    time: float
    course: float

    @property
    def miss(self) -> float:
        return float(math.hypot(self.north, self.east))


@dataclass(frozen=True, eq=False)
class GuidedFlight:
    """N guided drops: records t (n,), states (N, n, size), brakes (N, n, 2), phases (N, n);
    each drop's status, stop time and touchdown state."""

    t: np.ndarray
    states: np.ndarray
    brakes: np.ndarray
    phases: np.ndarray
    status: np.ndarray
    stopped_at: np.ndarray
    landing: np.ndarray
    model: object = field(repr=False)
    wind: np.ndarray = field(repr=False)
    guidance_state: np.ndarray | None = field(default=None, repr=False)  # (N, state) at the end
    models: tuple = field(default=(), repr=False)  # each drop's model (all `model` if empty)
    #: Each drop's time past §8.3's spiral boundary u·r (`SPIRAL_ACCEL`; u the horizontal
    #: airspeed, r the heading rate), in all and in its longest spell (s), sampled every
    #: control period.
    spiral_total: np.ndarray | None = field(default=None, repr=False)
    spiral_longest: np.ndarray | None = field(default=None, repr=False)

    QUANTITIES: ClassVar[tuple[Quantity, ...]] = (
        quantity("miss_m", "miss distance", "m", 1),
        quantity("touchdown.w", "touchdown: rate of descent w", "m/s", 2),
        quantity("touchdown.u", "touchdown: ground speed u", "m/s", 2),
        quantity("touchdown.heading_deg", "touchdown: heading ψ", "deg", 1),
        quantity("touchdown.course_deg", "touchdown: course over the ground", "deg", 1),
        quantity("touchdown.time_s", "touchdown: time from release", "s", 1),
    )

    @property
    def valid(self) -> np.ndarray:
        end = np.where(np.isnan(self.stopped_at), np.inf, self.stopped_at)
        return self.t[None, :] <= end[:, None] + 1e-9

    def touchdown(self, k: int = 0) -> Touchdown:
        """The touchdown of drop k (AnalysisError if it did not reach the ground)."""
        from ramair.dynamics.integrate import STATUS_TEXT

        if int(self.status[k]) != GROUND:
            raise AnalysisError(f"the guided drop did not land: {STATUS_TEXT[int(self.status[k])]}")
        x = self.landing[k][None]
        model = self.models[k] if self.models else self.model
        r_p, v_p = model.payload_body(x)
        from ramair.frames import body_to_ned

        rot = body_to_ned(x[0, S6.PHI], x[0, S6.THETA], x[0, S6.PSI])
        pos = x[0, S6.X : S6.Z + 1] + rot @ r_p[0]
        vel = rot @ v_p[0]
        return Touchdown(
            float(pos[0]),
            float(pos[1]),
            float(vel[2]),
            float(np.hypot(vel[0], vel[1])),
            float(x[0, S6.PSI]),
            float(self.stopped_at[k]),
            float(np.arctan2(vel[1], vel[0])),
        )

    def phase_names(self, k: int = 0) -> list[str]:
        return [PHASE_NAMES[int(p)] for p in self.phases[k]]


def same_tables(a, b) -> bool:
    """Whether two models' tables are the same to rounding (the lines' tables per unit
    factor over α + μ are made of each model's own μ and f, equal to a few ulps)."""
    return all(
        x is y or (x.shape == y.shape and np.allclose(x, y, rtol=1e-12, atol=1e-15))
        for x, y in zip(a, b, strict=True)
    )


def _per_drop(values, n: int, field_name: str) -> list:
    """One value for every drop, or one each (N of them)."""
    if isinstance(values, np.ndarray) and values.ndim == 1:
        values = list(values)
    if isinstance(values, list | tuple):
        if len(values) != n:
            raise InputError(field_name, len(values), f"give one, or one per drop ({n})")
        return list(values)
    return [values] * n


def _turbulence_inputs(turbulence, scale, seed, n: int, gps, x, ground: float):
    """The kernel's turbulence arguments: the table (altitudes, columns), each drop's
    intensity factor and seed."""
    from ramair.environment.turbulence import TURBULENCE_COLUMNS, Dryden

    scales = np.asarray(_per_drop(scale, n, "turbulence_scale"), dtype=float)
    if np.any(~np.isfinite(scales)) or np.any(scales < 0.0):
        raise InputError("turbulence_scale", scales.tolist(), "must be finite factors ≥ 0")
    if turbulence is None:
        return (
            np.array([0.0, 1.0]),
            np.zeros((2, len(TURBULENCE_COLUMNS))),
            np.zeros(n),
            np.zeros(n),
        )
    if isinstance(turbulence, Dryden):
        h, p = turbulence.table(ground, float(np.max(-x[:, S6.Z])) + 100.0)
    else:
        h, p = (np.ascontiguousarray(a, dtype=float) for a in turbulence)
        step = np.diff(h)
        if h.ndim != 1 or h.size < 2 or np.any(step <= 0) or np.ptp(step) > 1e-9 * step[0]:
            raise InputError("turbulence", h.shape, "needs evenly spaced rising altitudes")
        if p.shape != (h.size, len(TURBULENCE_COLUMNS)) or np.any(p[:, 3:] <= 0):
            raise InputError(
                "turbulence", p.shape, f"needs {', '.join(TURBULENCE_COLUMNS)} (L > 0) a level"
            )
    if seed is None:  # the drop's navigation seed (the streams are mixed apart)
        seeds = gps[:, GP.SEED].copy()
    else:
        seeds = np.asarray(_per_drop(seed, n, "turbulence_seed"), dtype=float)
    return h, p, scales, seeds


def _winds(winds: list, n: int) -> tuple[np.ndarray, np.ndarray]:
    """The drops' wind profiles as (N × K) altitudes and (N × K × 3) velocities: a shorter
    profile is carried on above its top (its last velocity, altitudes 1 m apart), which is
    what the compiled wind does beyond a profile's ends."""
    k = max(w.altitude.size for w in winds)
    h, v = np.empty((n, k)), np.empty((n, k, 3))
    for j, w in enumerate(winds):
        m = w.altitude.size
        h[j, :m], v[j, :m] = w.altitude, w.velocity
        h[j, m:] = w.altitude[-1] + np.arange(1, k - m + 1)
        v[j, m:] = w.velocity[-1]
    return h, v


def _law_inputs(guidance_law, lp, gps: np.ndarray):
    """The law (a GuidanceLaw) and its parameters (N × its size) for a batch whose shared
    parameters are `gps` (N × GUIDANCE_PARAMS; their GUIDED slot set by the law)."""
    n = gps.shape[0]
    chosen = law(guidance_law) if isinstance(guidance_law, str) else guidance_law
    if not isinstance(chosen, GuidanceLaw):
        raise InputError("guidance_law", guidance_law, "must be a law's name or a GuidanceLaw")
    if lp is None:  # each drop's own: the law's defaults for its glide and turn
        lp = np.stack([law_params(chosen, GuidanceSettings(), g) for g in gps])
    lps = np.asarray(lp, dtype=float)
    size = max(chosen.params.size, 1)  # a law without parameters takes a row of one
    if lps.shape[-1] != size:
        raise InputError("lp", lps.shape, f"must be the {size} parameters of the law {chosen.name}")
    lps = np.array(np.broadcast_to(lps, (n, size)), dtype=float, order="C")
    gps[:, GP.GUIDED] = 1.0 if chosen.guided else 0.0
    return chosen, lps


def fly(
    model,
    initial: np.ndarray,
    gp,
    wind=None,
    duration: float = 3600.0,
    dt: float = 0.02,
    period: float = 0.2,
    record_every: int = 50,
    gusts=None,
    touchdown_only: bool = False,
    turbulence=None,
    turbulence_scale=1.0,
    turbulence_seed=None,
    navigation_seed=None,
    guidance_law="phased",
    lp=None,
    parallel: bool | None = None,
) -> GuidedFlight:
    """Fly N guided drops from `initial` (N × state, or one state: positions north-east of
    the target, m) for at most `duration` s, in one compiled call.

    model: one dynamics model for all, or one per drop — of one kind and one set of tables
    (varied masses, joints, rigging angles: `from_system` of each; aerodynamic factors:
    `with_aero_factors`);
    gp: the guidance parameters (`guidance_params`), one vector or one per drop; wind: a
    steady profile (default calm), or one per drop; touchdown_only: record the start and
    the touchdown alone (`landing`), kilobytes a drop whatever the duration.

    turbulence: a `Dryden` model (tabulated from the ground to the highest start) or a
    table (altitudes evenly spaced, m MSL; TURBULENCE_COLUMNS), flown by every drop with
    its intensities times `turbulence_scale` (one, or one per drop; 0: none) and its own
    noise from `turbulence_seed` (one per drop; default its navigation seed).
    navigation_seed: each drop's GPS noise seed (default the guidance parameters' seed +
    the drop's index).
    guidance_law: the law flown (a name of `ramair.mission.gnc.laws.LAW_NAMES`, or a
    GuidanceLaw); lp: its parameters, one vector or one per drop (default: the law's own
    from the default `[guidance]`, `law_params`).
    parallel: fly the parallel batch kernel (True) or the serial one (False; it compiles in
    seconds, and flies a drop at half the speed); default: parallel from PARALLEL_FROM
    drops. The two agree to rounding; a study flies the parallel one always, so that a drop
    rerun alone is its row to the last bit."""
    from ramair.dynamics.integrate import _gusts
    from ramair.environment.wind import WindProfile

    x = np.array(initial, dtype=float, ndmin=2)
    n = x.shape[0]
    models = _per_drop(model, n, "model")
    first = models[0]
    size = first.state_layout.size
    if x.shape[1] != size:
        raise InputError("initial", x.shape, f"must be N × {size} states of the {first.name}")
    for other in models[1:]:
        if other.kind != first.kind or not same_tables(other.tables, first.tables):
            raise InputError(
                "model",
                other.name,
                "the drops of a batch share one model kind and its aerodynamic tables: one "
                "canopy, arc (line length) and brakes; masses, joints, rigging angles, line "
                "drag and aerodynamic factors (with_aero_factors) may differ",
            )
    gps = np.asarray(gp, dtype=float)
    # C order: a copy of a broadcast view is Fortran-ordered, and the laws take C rows
    gps = np.array(np.broadcast_to(gps, (n, gps.shape[-1])), dtype=float, order="C")
    if gps.shape[1] != GUIDANCE_PARAMS.size:
        raise InputError("gp", gps.shape, f"must be {GUIDANCE_PARAMS.size} guidance parameters")
    if navigation_seed is None:
        gps[:, GP.SEED] += np.arange(n)
    else:
        gps[:, GP.SEED] = np.asarray(_per_drop(navigation_seed, n, "navigation_seed"), float)
    chosen, lps = _law_inputs(guidance_law, lp, gps)
    steps = round(period / dt)
    if steps < 1 or abs(steps * dt - period) > 1e-9:
        raise InputError("control_period", period, f"must be a whole number of steps of {dt:g} s")
    nsteps = round(duration / dt)
    winds = [w or WindProfile.calm() for w in _per_drop(wind, n, "wind")]
    wind_h, wind_v = _winds(winds, n)
    prm = np.ascontiguousarray(np.stack([m.params for m in models]))
    nrec = 1 if touchdown_only else nsteps // record_every + 1
    rec = np.full((n, nrec, size), np.nan)
    rec_brakes = np.full((n, nrec, 2), np.nan)
    rec_phase = np.full((n, nrec), np.nan)
    status = np.zeros(n, dtype=np.int64)
    stopped = np.full(n, np.nan)
    landing = np.full((n, size), np.nan)
    spiral = np.zeros((n, 2))
    gstate = np.zeros((n, GUIDANCE_STATE.size))
    turb_h, turb_p, turb_scale, turb_seed = _turbulence_inputs(
        turbulence, turbulence_scale, turbulence_seed, n, gps, x, float(first.params[PA.GROUND])
    )
    parallel = n >= PARALLEL_FROM if parallel is None else bool(parallel)
    (run_guided if parallel else run_serial)(
        chosen.compiled,
        x,
        Steps(dt, nsteps, steps, nsteps + 1 if touchdown_only else record_every),
        ModelParams(first.kind, prm),
        first.tables,
        Winds(_gusts(gusts, n), wind_h, wind_v),
        Guidance(gps, lps, gstate, np.zeros((n, 2))),
        Turbulence(turb_h, turb_p, turb_scale, turb_seed),
        Records(rec, rec_brakes, rec_phase, status, stopped, landing, spiral),
    )
    t = np.arange(nrec) * dt * record_every
    for j in range(n):  # after a stop, hold the last record so the arrays stay rectangular
        good = np.flatnonzero(np.isfinite(rec_phase[j]))
        if good.size and good[-1] < nrec - 1:
            rec[j, good[-1] + 1 :] = rec[j, good[-1]]
            rec_brakes[j, good[-1] + 1 :] = rec_brakes[j, good[-1]]
            rec_phase[j, good[-1] + 1 :] = rec_phase[j, good[-1]]
    air = np.stack([w.at(-rec[j, :, S6.Z]) for j, w in enumerate(winds)])
    return GuidedFlight(
        t, rec, rec_brakes, rec_phase, status, stopped, landing, first, air, gstate,
        tuple(models), spiral[:, 0], spiral[:, 1],
    )  # fmt: skip


@dataclass(frozen=True, eq=False)
class MissionFlight:
    """A mission's guided drop: the plan it was released by, the flight, the guidance it
    flew with (GUIDANCE_PARAMS) and where it started (north-east of the target, m; m MSL)."""

    plan: object = field(repr=False)
    flight: GuidedFlight = field(repr=False)
    gp: np.ndarray = field(repr=False)
    start: tuple[float, float, float]
    lp: np.ndarray = field(default=None, repr=False)  # the law's own parameters

    def to_dict(self) -> dict:
        from ramair.frames import ned_to_geodetic

        mission = self.plan.mission
        if int(self.flight.status[0]) != GROUND:
            from ramair.dynamics.integrate import STATUS_TEXT

            return {
                "mission": mission.name,
                "navigation": mission.guidance.navigation,
                "status": STATUS_TEXT[int(self.flight.status[0])],
            }
        td = self.flight.touchdown()
        lat, lon, _ = ned_to_geodetic([td.north, td.east, 0.0], mission.target)
        return {
            "mission": mission.name,
            "model": self.flight.model.name,
            # which navigation was flown: "gps" (GNSS and the wind estimator) or "true"
            # (the oracle: the true state and wind)
            "navigation": mission.guidance.navigation,
            "status": "landed",
            "miss_m": td.miss,
            "touchdown": {
                "lat": float(lat),
                "lon": float(lon),
                "north_m": td.north,
                "east_m": td.east,
                "w": td.w,
                "u": td.u,
                "heading_deg": math.degrees(td.heading) % 360.0,
                "course_deg": math.degrees(td.course) % 360.0,
                "time_s": td.time,
            },
            "release": self.plan.release.to_dict(),
            "start": {
                "north_m": self.start[0],
                "east_m": self.start[1],
                "altitude_m": self.start[2],
            },
            "law": mission.guidance.law,
            "flare_height_m": float(self.gp[GP.FLARE_HEIGHT]),
            **self._law_figures(),
        }

    def _law_figures(self) -> dict:
        """The law's own parameters that say where it flew (the phased law's final leg)."""
        chosen = law(self.plan.mission.guidance.law)
        if self.lp is None or "FINAL_LEG" not in chosen.params.index.__members__:
            return {}
        return {"final_leg_m": float(self.lp[chosen.params.index.FINAL_LEG])}


@dataclass(frozen=True, eq=False)
class Release:
    """A mission's drop as it leaves the deployment: the plan it was released by, the
    dynamics model, the canopy's trimmed state (north-east of the target, m), the guidance
    parameters, the mission's wind tabulated over the descent, the top of the descent (m
    MSL), and the time step and the longest time a drop is flown (s)."""

    plan: object = field(repr=False)
    model: object = field(repr=False)
    state: np.ndarray = field(repr=False)
    gp: np.ndarray = field(repr=False)
    profile: object = field(repr=False)
    top: float
    dt: float
    duration: float
    lp: np.ndarray = field(default=None, repr=False)  # the law's own parameters


def released(mission, dt: float = 0.02) -> Release:
    """`mission`'s drop released at its release point (the CARP when it names none): the
    canopy trimmed where and when the deployment leaves it (its height loss and travel),
    heading for the target, in the mission's wind and air."""
    from ramair.dynamics.protocol import build_model
    from ramair.environment.wind import tabulated
    from ramair.mission.release import plan as make_plan

    planned = make_plan(mission)
    env = mission.environment
    top = mission.release_altitude - planned.deployment.height_loss
    start = np.asarray(planned.release_ned[:2], dtype=float) + planned.deployment.shift
    heading = float(np.arctan2(-start[1], -start[0]))
    model = build_model(mission.system, mission.model, top, environment=env)
    wind_here = env.wind_at(np.array([top]))[0]
    x0, _ = model.equilibrium(0.0, top, heading, wind=wind_here)
    x0 = x0.copy()
    x0[S6.X], x0[S6.Y] = start
    gp = guidance_params(model, mission.guidance, env.ground, forecast=env.wind)
    lp = law_params(mission.guidance.law, mission.guidance, gp, forecast=env.wind)
    profile = tabulated(env.wind, np.linspace(env.ground - 10.0, top + 10.0, 800))
    # time enough to glide down at the braked sink's worst, and some
    duration = (
        3.0 * (top - env.ground) / float(np.min(gp[GP.GLIDE_W : GP.GLIDE_W + GLIDE_POINTS])) + 600.0
    )
    return Release(planned, model, x0, gp, profile, float(top), dt, duration, lp)


def fly_mission(mission, dt: float = 0.02, record_every: int = 25) -> MissionFlight:
    """Fly `mission`'s drop, guided, from its release (`released`)."""
    r = released(mission, dt)
    flight = fly(
        r.model,
        r.state,
        r.gp,
        wind=r.profile,
        duration=r.duration,
        dt=dt,
        period=mission.guidance.control_period,
        record_every=record_every,
        guidance_law=mission.guidance.law,
        lp=r.lp,
    )
    start = (float(r.state[S6.X]), float(r.state[S6.Y]), r.top)
    return MissionFlight(r.plan, flight, r.gp, start, r.lp)
