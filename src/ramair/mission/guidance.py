"""Guidance and control of a guided drop, compiled to run inside the batch kernel
(`ramair.mission.flight`): a phased law — homing, energy management by S-turns, a final leg
into the wind timed by height, the flare — and a turn-rate controller by asymmetric
deflection with magnitude, rate and actuator-lag limits (docs/guidance.md).

Frames: positions are north-east offsets (m) of the canopy from the target on the ground's
tangent plane; the wind is the air's velocity (m/s, NED). Each trajectory carries its own
guidance state (GUIDANCE_STATE) beside the shared parameters (GUIDANCE_PARAMS), both
declared once as Layouts.

Phases: HOMING flies the ground course to the loiter point L, the final leg's length
downwind of the target; there, with height to spare, LOITER flies S-turns across the wind
line through L — crosswind legs that alternate left and right, so no turn is sustained one
way — until the height left is what the final leg needs (with a margin for the turn onto
it); FINAL flies the ground course to the target (into the wind), weaving across the line
to it while it has height to spare; FLARE pulls both brakes at the flare height.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ramair.compiled import keep_cache_current
from ramair.dynamics.eom import S6, _rotation
from ramair.dynamics.layout import Layout, Slot
from ramair.noise import normal_pair

HOMING, LOITER, FINAL, FLARE, UNGUIDED = 0, 1, 2, 3, 4
NAV_TRUE, NAV_GPS = 0, 1
#: The laws, in the order of `settings.LAWS`: phased; homing with a dead band; none.
LAW_PHASED, LAW_HOMING, LAW_NONE = 0, 1, 2
#: Above this fraction of the airspeed, the wind where the canopy loiters is strong: it
#: faces the wind instead of flying S-turns across it.
STRONG_WIND = 0.5
#: A loiter more than this many S-turn half widths from the loiter point L goes back to L.
LEASH = 3.0
#: The largest angle (rad) the final leg weaves off the line to the target.
MAX_WEAVE = np.radians(50.0)
#: Symmetric deflections tabulated for the final's glide control (GLIDE_U, GLIDE_W).
GLIDE_POINTS = 5
#: The turn rate asked stays this fraction inside the spiral boundary: the rate flown
#: overshoots the rate asked by some 5 % in the S-turns' reversals.
SPIRAL_MARGIN = 0.85
#: The final joins its line into the wind aiming this fraction of the target's distance
#: ahead along it (at least 30 m): the landing on the line, heading into the wind.
LOOK_AHEAD = 0.5
#: Standard gravity (m/s²): the dive of letting the glide brakes go, ½(V₀² − V_b²)/g.
G0 = 9.80665
#: The final's glide control brakes only within this course error (rad): braked, a turn
#: is slower and steeper, and a turn toward the target is no place to spend height.
ON_COURSE = np.radians(20.0)
#: Below this many final layers (the height the final leg flies through) the forecast's
#: low-level wind the final is planned by is corrected by the error met there.
NEAR = 2.0
#: On the approach (the last turn margin above the flare) the final converges on its line
#: at no more than this angle (rad).
INTERCEPT = np.radians(15.0)
#: The glide's true airspeed is tabulated at this many altitudes (AIR_ratio) ...
AIR_POINTS = 17
#: ... this far apart (m), from the ground up.
AIR_STEP = 1000.0
#: The forecast the guidance knows is tabulated at this many heights from the ground up.
FORECAST_POINTS = 240
#: The wind estimator takes no fix while the canopy turns faster than this (rad/s): in a
#: turn the horizontal airspeed is not the straight glide's the glide table gives.
EST_STRAIGHT = np.radians(3.0)
#: ... nor while the brakes differ by more than this (rad).
EST_ASYM = np.radians(8.0)
#: The wind estimator's state: the forecast's error north and east, the heading sensor's
#: bias. (The airspeed is the glide table's: a factor on it as a state too gave the filter
#: k = 0, W = v_g — no airspeed, all wind — which fits every fix whatever the heading's
#: noise, and it went there: k 0.2 after 2,000 fixes of 1.5° noise.)
EST_SIZE = 3
#: ... nor while the symmetric brake moved by more than this (rad) since the last fix ...
EST_BRAKE_STEP = np.radians(0.5)
#: ... nor until the canopy has flown so for this long (s).
EST_SETTLE = 6.0
#: ... and rejects a fix whose innovation is beyond this many of its σ.
EST_GATE = 5.0
PHASE_NAMES = ("homing", "loiter", "final", "flare", "unguided")

GUIDANCE_PARAMS = Layout(
    "guidance params",
    (
        Slot("law", "—", "LAW_PHASED, LAW_HOMING (to the target, dead band) or LAW_NONE"),
        Slot("final_leg", "m", "length of the final leg into the wind"),
        Slot("half_width", "m", "half the width of the S-turns across the wind line"),
        Slot("flare_height", "m", "height of the payload above the ground to flare at"),
        Slot("dead_band", "rad", "course error under which no turn is asked"),
        Slot("course_gain", "1/s", "turn rate asked per course error"),
        Slot("max_rate", "rad/s", "largest turn rate asked (inside the spiral boundary)"),
        Slot("spiral_accel", "m/s²", "§8.3's spiral boundary u·r"),
        Slot("rate_gain", "rad per rad/s", "asymmetric deflection per turn rate (feedforward)"),
        Slot("kp", "—", "proportional gain on the turn-rate error, times rate_gain"),
        Slot("ki", "1/s", "integral gain on the turn-rate error, times rate_gain"),
        Slot("max_asym", "rad", "largest asymmetric deflection"),
        Slot("brake_rate", "rad/s", "fastest a brake line moves"),
        Slot("lag", "s", "time constant of the actuators"),
        Slot("flare_brake", "rad", "symmetric deflection of the flare"),
        Slot("brake_max", "rad", "full brakes: no line is pulled further"),
        Slot("sink", "m/s", "rate of descent of the unbraked glide (for the final's timing)"),
        Slot("airspeed", "m/s", "horizontal airspeed of the unbraked glide"),
        Slot("turn_margin", "s", "time allowed beyond the turn onto the final leg"),
        Slot("turn_rate", "rad/s", "the turn rate the system reaches at the largest deflection"),
        Slot("calm_wind", "m/s", "below this wind speed the final leg keeps its approach"),
        Slot("glide_brake", "rad", "largest symmetric deflection the final's glide control uses"),
        Slot(
            "glide_u", "m/s", "horizontal airspeed at GLIDE_POINTS brakes from 0 to glide_brake", 5
        ),
        Slot("glide_w", "m/s", "rate of descent at the same brakes", 5),
        Slot("navigation", "—", "NAV_TRUE: the true state (an oracle); NAV_GPS: GNSS fixes"),
        Slot("sigma_position", "m", "GNSS horizontal position error (σ, each axis)"),
        Slot("sigma_altitude", "m", "GNSS altitude error (σ)"),
        Slot("gnss_correlation", "s", "correlation time of the GNSS position error"),
        Slot("sigma_velocity", "m/s", "GNSS velocity noise (σ, each axis, white)"),
        Slot("gps_period", "s", "time between GNSS fixes"),
        Slot("latency", "s", "age of a GNSS fix when it reaches the guidance"),
        Slot("sigma_heading", "rad", "the heading sensor's noise (σ, each fix)"),
        Slot("heading_bias", "rad", "… and its bias (σ, one for the drop)"),
        Slot("agl_range", "m", "a laser altimeter's range: below it the height is its own"),
        Slot("sigma_agl", "m", "… its noise (σ)"),
        Slot("seed", "—", "the navigation noise's seed, the drop's own"),
        Slot("est_sigma_wind", "m/s", "the wind estimator's prior: the forecast's error (σ)"),
        Slot("est_correlation", "m", "… correlated over this height"),
        Slot("est_sigma_speed", "—", "… and of the airspeed factor on the glide table (σ)"),
        Slot("est_noise", "m/s", "σ of the airspeed the glide table predicts, fix by fix"),
        Slot("forecast_step", "m", "height between the forecast's tabulated winds"),
        Slot("forecast_n", "m/s", "the forecast's wind north, from the ground up", FORECAST_POINTS),
        Slot("forecast_e", "m/s", "… east", FORECAST_POINTS),
        Slot("final_wind_n", "m/s", "the forecast's wind over the final's heights, north"),
        Slot("final_wind_e", "m/s", "… east"),
        Slot("final_wind_known", "—", "1: plan the final by that wind; 0: by the wind here"),
        Slot("final_layer", "m", "the height the final leg flies through (unbraked)"),
        Slot("near_wind_n", "m/s", "the forecast's wind from one to NEAR final layers, north"),
        Slot("near_wind_e", "m/s", "… east"),
        Slot(
            "air_ratio",
            "—",
            "the glide's true airspeed at AIR_POINTS altitudes AIR_STEP apart from the ground "
            "up, over its airspeed near the ground (1/√ρ): the turn per deflection goes as it",
            AIR_POINTS,
        ),
        Slot("ground", "m", "ground elevation, m MSL"),
        Slot("reach", "m", "payload's depth below the canopy's quarter chord, m"),
    ),
)
GP = GUIDANCE_PARAMS.index

GUIDANCE_STATE = Layout(
    "guidance state",
    (
        Slot("phase", "—", "HOMING, LOITER, FINAL, FLARE or UNGUIDED"),
        Slot("side", "—", "+1 or −1: the side of the wind line the S-turn is flying to"),
        Slot("integral", "rad", "the controller's integral of the turn-rate error"),
        Slot("brake_l", "rad", "left brake as last commanded"),
        Slot("brake_r", "rad", "right brake as last commanded"),
        Slot("final_n", "—", "direction of the final leg, north (unit, toward the target)"),
        Slot("final_e", "—", "direction of the final leg, east"),
        Slot("rate_cmd", "rad/s", "turn rate asked"),
        Slot("course_cmd", "rad", "ground course asked"),
        Slot("fix_n", "m", "the last GPS fix: north"),
        Slot("fix_e", "m", "… east"),
        Slot("fix_h", "m", "… altitude (MSL)"),
        Slot("fix_vn", "m/s", "… velocity north"),
        Slot("fix_ve", "m/s", "… velocity east"),
        Slot("fix_vd", "m/s", "… velocity down"),
        Slot("fix_t", "s", "… the time it was taken (its latency before it arrived)"),
        Slot("fix_arrived", "s", "… the time it arrived"),
        Slot("fixes", "—", "GNSS fixes so far (the noise's counter)"),
        Slot("heading_bias", "rad", "the heading sensor's bias"),
        Slot("gnss_err", "m", "the GNSS position error, north, east, altitude", 3),
        Slot(
            "est",
            "—",
            "the wind estimator: forecast error north, east (m/s), the heading sensor's bias (rad)",
            EST_SIZE,
        ),
        Slot("est_p", "—", "… its covariance (3 × 3)", EST_SIZE * EST_SIZE),
        Slot("est_h", "m", "… the altitude it was last brought to"),
        Slot("est_updates", "—", "… the fixes it has taken"),
        Slot("est_steady", "s", "… the time flown straight with the brakes held"),
        Slot("est_brake", "rad", "… the symmetric brake at the last fix"),
        Slot("wind_n", "m/s", "estimated wind at the last fix's height, north"),
        Slot("wind_e", "m/s", "… east"),
        Slot("wind_ok", "—", "1 once the estimator has started (the forecast its prior)"),
    ),
)
GS = GUIDANCE_STATE.index


@njit(cache=True, inline="always")
def _wrap(a):  # pragma: no cover - compiled
    """An angle (rad) in (−π, π]."""
    return (a + np.pi) % (2.0 * np.pi) - np.pi


@njit(cache=True)
def _glide_height(gp, k, head_wind, distance):  # pragma: no cover - compiled
    """Height (m) the glide at tabulated brake k loses over `distance` (m) into a head wind
    (m/s)."""
    ground = max(gp[GP.GLIDE_U + k] - head_wind, 0.5)
    return gp[GP.GLIDE_W + k] * distance / ground


@njit(cache=True)
def _glide_brake(gp, head_wind, distance, height):  # pragma: no cover - compiled
    """The symmetric deflection (rad) whose glide into the head wind (m/s) spends `height`
    (m) over `distance` (m): linear between the tabulated brakes, 0 when even the unbraked
    glide falls short, the largest when even it is too shallow."""
    if height <= 0.0:
        return 0.0
    previous = _glide_height(gp, 0, head_wind, distance)
    if previous >= height:
        return 0.0
    step = gp[GP.GLIDE_BRAKE] / (GLIDE_POINTS - 1)
    for k in range(1, GLIDE_POINTS):
        needed = _glide_height(gp, k, head_wind, distance)
        if needed >= height:
            return step * (k - 1 + (height - previous) / (needed - previous))
        previous = needed
    return gp[GP.GLIDE_BRAKE]


@njit(cache=True)
def _glide_speed2(gp, brake):  # pragma: no cover - compiled
    """The square of the glide's airspeed (m²/s²) at symmetric deflection `brake` (rad),
    linear between the tabulated brakes."""
    step = gp[GP.GLIDE_BRAKE] / (GLIDE_POINTS - 1)
    if step <= 0.0:
        return gp[GP.GLIDE_U] ** 2 + gp[GP.GLIDE_W] ** 2
    f = min(max(brake / step, 0.0), GLIDE_POINTS - 1.0)
    k = min(int(f), GLIDE_POINTS - 2)
    f -= k
    u = (1.0 - f) * gp[GP.GLIDE_U + k] + f * gp[GP.GLIDE_U + k + 1]
    w = (1.0 - f) * gp[GP.GLIDE_W + k] + f * gp[GP.GLIDE_W + k + 1]
    return u * u + w * w


@njit(cache=True, inline="always")
def air_ratio(gp, altitude):  # pragma: no cover - compiled
    """The glide's true airspeed at `altitude` (m MSL) over its airspeed near the ground
    (AIR_RATIO, linear between the tabulated altitudes; 1 where it is not tabulated)."""
    if gp[GP.AIR_RATIO] <= 0.0:
        return 1.0
    f = min(max((altitude - gp[GP.GROUND]) / AIR_STEP, 0.0), AIR_POINTS - 1.0)
    k = min(int(f), AIR_POINTS - 2)
    f -= k
    return (1.0 - f) * gp[GP.AIR_RATIO + k] + f * gp[GP.AIR_RATIO + k + 1]


@njit(cache=True)
def heading_rate(x):  # pragma: no cover - compiled
    """ψ̇ (rad/s) of a state: (q sin φ + r cos φ)/cos Θ."""
    phi, th = x[S6.PHI], x[S6.THETA]
    return (x[S6.Q] * np.sin(phi) + x[S6.R] * np.cos(phi)) / np.cos(th)


@njit(cache=True)
def ground_velocity(x):  # pragma: no cover - compiled
    """The canopy's north, east and down velocity (m/s) of a state: R_bnᵀ (u, v, w)."""
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = _rotation(
        np.cos(x[S6.PHI]),
        np.sin(x[S6.PHI]),
        np.cos(x[S6.THETA]),
        np.sin(x[S6.THETA]),
        np.cos(x[S6.PSI]),
        np.sin(x[S6.PSI]),
    )
    u, v, w = x[S6.U], x[S6.V], x[S6.W]
    return r00 * u + r10 * v + r20 * w, r01 * u + r11 * v + r21 * w, r02 * u + r12 * v + r22 * w


@njit(cache=True)
def start_guidance(x, wind_n, wind_e, gp, gs):  # pragma: no cover - compiled
    """The guidance state of a drop starting at dynamics state x in a wind (m/s) at its
    height (`start_guidance_at` its position)."""
    start_guidance_at(x[S6.X], x[S6.Y], -x[S6.Z], wind_n, wind_e, gp, gs)


@njit(cache=True)
def start_guidance_at(n, e, h, wind_n, wind_e, gp, gs):  # pragma: no cover - compiled
    """The guidance state of a drop starting at (n, e) (m from the target) and altitude h
    (m MSL) in a wind (m/s) at its height: the final leg into the wind, or, in calm air,
    along the line from the start to the target, and the wind estimator at its prior —
    for any plant."""
    for i in range(gs.size):
        gs[i] = 0.0
    gs[GS.PHASE] = UNGUIDED if int(gp[GP.LAW]) == LAW_NONE else HOMING
    gs[GS.SIDE] = 1.0
    gs[GS.INTEGRAL] = 0.0
    gs[GS.BRAKE_L] = 0.0
    gs[GS.BRAKE_R] = 0.0
    set_final_direction(n, e, wind_n, wind_e, gp, gs, False)
    start_estimator(h, gp, gs)


@njit(cache=True)
def set_final_direction(n, e, wind_n, wind_e, gp, gs, keep):  # pragma: no cover - compiled
    """Aim the final leg into the wind (toward the air's source); below `calm_wind`, keep
    the direction it has (`keep`), or take the line from (n, e) to the target."""
    speed = np.hypot(wind_n, wind_e)
    if speed >= gp[GP.CALM_WIND]:
        gs[GS.FINAL_N], gs[GS.FINAL_E] = -wind_n / speed, -wind_e / speed
    elif not keep:
        d = np.hypot(n, e)
        if d > 1.0:
            gs[GS.FINAL_N], gs[GS.FINAL_E] = -n / d, -e / d
        else:
            gs[GS.FINAL_N], gs[GS.FINAL_E] = 1.0, 0.0


@njit(cache=True)
def guide(nav, dt_control, wind_n, wind_e, gp, gs):  # pragma: no cover - compiled
    """One control period of guidance and control: update the guidance state `gs` of the
    canopy by its navigation solution `nav` (`navigate`) in the wind (m/s) it flies by,
    and set its brakes (GS.BRAKE_L, GS.BRAKE_R, rad) for the next `dt_control` s."""
    n, e = nav[0], nav[1]
    height = nav[2] - gp[GP.GROUND] - gp[GP.REACH]  # of the payload
    vn, ve = nav[3], nav[4]
    phase = int(gs[GS.PHASE])
    law = int(gp[GP.LAW])
    if law == LAW_NONE:  # hands off: the brakes stay where they are
        gs[GS.PHASE] = UNGUIDED
        return
    # §8.3's spiral boundary is on the turn in the air: the airspeed times the turn rate
    airspeed = np.hypot(vn - wind_n, ve - wind_e)
    wind_n_here, wind_e_here = wind_n, wind_e
    here = np.hypot(wind_n, wind_e)  # the wind where the canopy is (m/s)
    if gp[GP.FINAL_WIND_KNOWN] != 0.0 and (phase == HOMING or phase == LOITER):
        # the final is planned by the wind it will fly in, near the ground (the forecast's),
        # not the wind up here: aloft it can blow from elsewhere, and harder. Within NEAR
        # final layers of the ground, the forecast's error there is the error met here (it
        # is correlated over a kilometre of height): the forecast's final wind corrected by
        # the wind met less the forecast's at these heights
        met_n, met_e = wind_n, wind_e
        wind_n, wind_e = gp[GP.FINAL_WIND_N], gp[GP.FINAL_WIND_E]
        if height <= NEAR * gp[GP.FINAL_LAYER]:
            wind_n += met_n - gp[GP.NEAR_WIND_N]
            wind_e += met_e - gp[GP.NEAR_WIND_E]
    if law == LAW_PHASED and (phase == HOMING or phase == LOITER):  # into the wind
        set_final_direction(n, e, wind_n, wind_e, gp, gs, True)
    course = np.arctan2(ve, vn)
    fn, fe = gs[GS.FINAL_N], gs[GS.FINAL_E]
    if phase != FLARE and height <= gp[GP.FLARE_HEIGHT]:
        phase = FLARE
    if law == LAW_HOMING:
        _homing(nav, dt_control, phase, course, airspeed, gp, gs)
        return
    # the final leg: its ground speed into the wind and the height it takes from here
    along_wind = -(wind_n * fn + wind_e * fe)  # head wind on the final leg, m/s
    to_target = np.hypot(n, e)
    # the height the final takes from here: at the middle of the glide control's range (so
    # that it can stretch or steepen the glide), and the turn margin's at the unbraked sink
    # and the turn toward the target from the present course, at the reachable turn rate
    needed = _glide_height(gp, GLIDE_POINTS // 2, along_wind, to_target)
    turn = abs(_wrap(np.arctan2(-e, -n) - course)) / gp[GP.TURN_RATE]
    needed += gp[GP.SINK] * (turn + gp[GP.TURN_MARGIN])
    # the loiter point: the final leg's length short of the target, on its line
    ln, le = -gp[GP.FINAL_LEG] * fn, -gp[GP.FINAL_LEG] * fe
    if phase == HOMING:
        if np.hypot(n - ln, e - le) < gp[GP.HALF_WIDTH]:
            phase = LOITER
        if height <= needed:
            phase = FINAL
    elif phase == LOITER and height <= needed:
        phase = FINAL
    reverse = 0.0  # a turn direction imposed on a reversal (0: the shorter way)
    # the approach: the last turn margin above the flare, flown unbraked and steady down the
    # final's line — no weave and no sharp intercept: a canopy still turning as it flares
    # lands on a wing, and off the wind
    approach = height <= gp[GP.FLARE_HEIGHT] + gp[GP.SINK] * gp[GP.TURN_MARGIN]
    if phase == HOMING:
        target_course = np.arctan2(le - e, ln - n)
    elif phase == LOITER and np.hypot(n - ln, e - le) > LEASH * gp[GP.HALF_WIDTH]:
        # blown or wandered off the pattern: back to L before any more S-turns (in a wind
        # near the airspeed, the S-turns' downwind reversals had carried drops kilometres
        # from L, and the final that began there fell short)
        target_course = np.arctan2(le - e, ln - n)
    elif phase == LOITER and here > STRONG_WIND * airspeed:
        # in a wind near the airspeed, S-turns across it are blown downwind by the wind less
        # nothing: the loiter faces the wind here instead, onto the wind line through L,
        # and holds its ground (in a jet stronger than the canopy it loses the least)
        cross = -(n - ln) * fe + (e - le) * fn  # right of the final direction, m
        into_n, into_e = -wind_n_here / here, -wind_e_here / here
        target_course = np.arctan2(into_e, into_n) - np.arctan2(cross, gp[GP.HALF_WIDTH])
    elif phase == LOITER:
        # S-turns: crosswind legs to either side of the wind line through L, each leaning
        # toward L along the line so that the pattern does not drift off it
        cross = -(n - ln) * fe + (e - le) * fn  # right of the final direction, m
        if cross * gs[GS.SIDE] > gp[GP.HALF_WIDTH]:
            gs[GS.SIDE] = -gs[GS.SIDE]
        along = (n - ln) * fn + (e - le) * fe  # past L toward the target, m
        lean = np.arctan2(along, gp[GP.HALF_WIDTH])  # back toward L, either side
        side = gs[GS.SIDE]
        # the crosswind direction toward the side asked: the final direction turned by ±90°
        cn, ce = -fe * side, fn * side
        target_course = np.arctan2(ce, cn) + side * lean
        reverse = side  # the reversals turn through the final direction: left and right
    else:
        # final: to the target, the glide's slope held by symmetric brakes (GLIDE_U,
        # GLIDE_W: steeper the more they are pulled); with more height than full glide
        # brakes can spend, weave across the line to it — the course off the bearing by β,
        # cos β = (height the steepest glide needs)/(height), at most MAX_WEAVE, to either
        # side in turn
        target_course = np.arctan2(-e, -n)
        ahead = -(n * fn + e * fe)  # the target's distance ahead along the final line, m
        windy = np.hypot(wind_n, wind_e) >= gp[GP.CALM_WIND]
        if windy and ahead > 0.0:  # onto the line into the wind, converging as it nears
            cross = -n * fe + e * fn  # right of the line, m
            look = max(LOOK_AHEAD * ahead, 30.0)
            intercept = np.arctan2(cross, look)
            if approach:
                intercept = min(max(intercept, -INTERCEPT), INTERCEPT)
            target_course = np.arctan2(fe, fn) - intercept
        elif windy and phase != FLARE and to_target > gp[GP.HALF_WIDTH]:
            # far past the target along a line the wind has since turned from (the final's
            # direction is fixed when it starts): back to the target — straight on, the
            # wind estimate's error of a few degrees had carried drops 2 km beyond it
            target_course = np.arctan2(-e, -n)
        elif windy or phase == FLARE:
            # past the target into the wind, or flaring: straight on along the final's line.
            # Turning back to a target just overflown lands downwind, and a turn in the
            # flare lands on one wing
            target_course = np.arctan2(fe, fn)
        steepest = _glide_height(gp, GLIDE_POINTS - 1, along_wind, to_target)
        # a weave only once the turn toward the target is done: a reversal asked in the
        # middle of that turn sends a slow-turning canopy round a loop
        aimed = abs(_wrap(target_course - course)) < MAX_WEAVE + ON_COURSE
        if phase == FINAL and aimed and height > steepest and not approach:
            beta = np.arccos(max(steepest / height, np.cos(MAX_WEAVE)))
            cross = -n * fe + e * fn  # right of the final line through the target, m
            if cross * gs[GS.SIDE] > 0.5 * gp[GP.HALF_WIDTH]:
                gs[GS.SIDE] = -gs[GS.SIDE]
            target_course += gs[GS.SIDE] * beta
            reverse = gs[GS.SIDE]
    gs[GS.COURSE_CMD] = target_course
    # the turn rate asked, inside the dead band none, inside the spiral boundary always
    error = _wrap(target_course - course)
    if reverse != 0.0 and abs(error) > 0.5 * np.pi and error * reverse < 0.0:
        error = reverse * (2.0 * np.pi - abs(error))  # S-turns: each reversal the other way
    rate = 0.0 if abs(error) < gp[GP.DEAD_BAND] else gp[GP.COURSE_GAIN] * error
    sym = 0.0
    if phase == FLARE:
        sym = gp[GP.FLARE_BRAKE]
    elif phase == FINAL and abs(error) < ON_COURSE:  # the glide's slope only once aimed
        # the glide planned down to the approach, where the brakes are let go: the flare then
        # starts from the unbraked glide its height is set for (from the glide brakes, the
        # small system touched down at 2.9 m/s, not 1.4). Letting them go, the canopy dives
        # to its unbraked speed, ½(V₀² − V_b²)/g below its new glide: planned for
        if not approach:
            b = min(max(min(gs[GS.BRAKE_L], gs[GS.BRAKE_R]), 0.0), gp[GP.GLIDE_BRAKE])
            dive = 0.5 * (_glide_speed2(gp, 0.0) - _glide_speed2(gp, b)) / G0
            release = gp[GP.FLARE_HEIGHT] + gp[GP.SINK] * gp[GP.TURN_MARGIN]
            last = (release - dive) * max(gp[GP.GLIDE_U] - along_wind, 0.5) / gp[GP.GLIDE_W]
            reach = max(to_target - max(last, 0.0), 0.0)
            sym = _glide_brake(gp, along_wind, reach, height - release)
    _control(nav, dt_control, rate, airspeed, sym, gp, gs)
    gs[GS.PHASE] = phase


@njit(cache=True)
def _homing(nav, dt_control, phase, course, airspeed, gp, gs):  # pragma: no cover
    """The reference's baseline (§1; Li & Lin's non-proportional homing): outside the dead
    band about the course to the target, a fixed asymmetric deflection toward it — the
    feedforward's for the largest rate asked inside the spiral boundary, no rate loop —
    inside it none; no energy management, no final leg; the flare at the flare height."""
    target_course = np.arctan2(-nav[1], -nav[0])
    gs[GS.COURSE_CMD] = target_course
    error = _wrap(target_course - course)
    limit = min(gp[GP.MAX_RATE], SPIRAL_MARGIN * gp[GP.SPIRAL_ACCEL] / max(airspeed, 1.0))
    rate = 0.0 if abs(error) < gp[GP.DEAD_BAND] else np.sign(error) * limit
    gs[GS.RATE_CMD] = rate
    gain = gp[GP.RATE_GAIN] / air_ratio(gp, nav[2])
    asym = min(max(gain * rate, -gp[GP.MAX_ASYM]), gp[GP.MAX_ASYM])
    _actuate(dt_control, asym, gp[GP.FLARE_BRAKE] if phase == FLARE else 0.0, gp, gs)
    gs[GS.PHASE] = phase


@njit(cache=True, inline="always")
def _control(nav, dt_control, rate, airspeed, sym, gp, gs):  # pragma: no cover
    """The turn rate asked (rad/s), within max_rate and the spiral boundary (at `airspeed`,
    m/s), flown by asymmetric deflection — the feedforward of the rate, PI on its error —
    on top of the symmetric deflection `sym` (rad). At one deflection the turn's radius
    holds and its rate goes as the true airspeed, so the deflection per rate is scheduled
    by 1/AIR_RATIO: at 3,400 m, 17 % faster than near the ground, the feedforward tuned
    there turned the standard system 25 % past the rate asked, beyond the spiral boundary."""
    limit = min(gp[GP.MAX_RATE], SPIRAL_MARGIN * gp[GP.SPIRAL_ACCEL] / max(airspeed, 1.0))
    saturated = abs(rate) >= limit
    rate = min(max(rate, -limit), limit)
    gs[GS.RATE_CMD] = rate
    # control: feedforward of the rate asked, PI on its error; + pulls the right side. The
    # integral is held while the rate asked is at its limit, unless it unwinds: a large
    # canopy's turn builds up over some 9 s, and the integral wound up meanwhile carried
    # the standard system's S-turn reversals 20 % past the spiral boundary for 10–15 s
    # (116 of 1,000 drops over the sounding, 2 with it held). Unwinding is judged by the
    # integral's own sign, not the rate asked's: judged by the rate, an integral wound the
    # other way before a saturated reversal was frozen there, and held the canopy straight
    # downwind (92 of 1,000 GPS-navigated drops 5–13 km off)
    err = rate - nav[6]
    if not saturated or err * gs[GS.INTEGRAL] < 0.0:
        gs[GS.INTEGRAL] += gp[GP.KI] * err * dt_control
    cap = gp[GP.MAX_ASYM]
    gs[GS.INTEGRAL] = min(max(gs[GS.INTEGRAL], -cap), cap)
    gain = gp[GP.RATE_GAIN] / air_ratio(gp, nav[2])
    asym = gain * (rate + gp[GP.KP] * err) + gain * gs[GS.INTEGRAL]
    asym = min(max(asym, -cap), cap)
    _actuate(dt_control, asym, sym, gp, gs)


@njit(cache=True, inline="always")
def _actuate(dt_control, asym, sym, gp, gs):  # pragma: no cover - compiled
    """Move the brake lines toward the asymmetric deflection `asym` (rad, + pulls the right
    side) on top of the symmetric `sym` (rad), through the actuators' first-order lag and
    line-speed limit, never beyond full brakes."""
    top = gp[GP.BRAKE_MAX]
    want_l = min(sym + (-asym if asym < 0.0 else 0.0), top)
    want_r = min(sym + (asym if asym > 0.0 else 0.0), top)
    blend = 1.0 - np.exp(-dt_control / gp[GP.LAG]) if gp[GP.LAG] > 0.0 else 1.0
    step = gp[GP.BRAKE_RATE] * dt_control
    for k in range(2):
        slot = GS.BRAKE_L if k == 0 else GS.BRAKE_R
        want = want_l if k == 0 else want_r
        move = blend * (want - gs[slot])
        gs[slot] += min(max(move, -step), step)


# --- navigation: the true state, or GPS-like fixes with a wind estimator ------------------


@njit(cache=True)
def navigate(x, t, gp, gs, nav):  # pragma: no cover - compiled
    """The navigation solution the guidance flies by, into nav (north, east, altitude MSL,
    velocity north, east, down; heading rate): the true state's, or — NAV_GPS — the last
    GNSS fix carried forward at its velocity, with the gyros' true heading rate; every fix
    also feeds the wind estimator, with the heading sensor's ψ (`navigate_by`). The noise is
    the drop's own: its stream's seed is gp[GP.SEED] (`fly` gives each drop its own)."""
    vn, ve, vd = ground_velocity(x)
    navigate_by(x[S6.X], x[S6.Y], -x[S6.Z], vn, ve, vd, x[S6.PSI], heading_rate(x), t, gp, gs, nav)


@njit(cache=True, inline="always")
def navigate_by(n, e, h, vn, ve, vd, psi, rate, t, gp, gs, nav):  # pragma: no cover
    """`navigate` for any plant: its true position (m north and east of the target,
    altitude m MSL), ground velocity (m/s, NED), heading ψ (rad) and heading rate (rad/s)
    at time t (s).

    NAV_GPS: a GNSS fix every gps_period — the position a latency old, with a first-order
    Gauss–Markov error (σ sigma_position, sigma_altitude; correlation time
    gnss_correlation) and white velocity noise (sigma_velocity) — carried forward from the
    time it was taken at its velocity; every fix also feeds the wind estimator."""
    nav[6] = rate
    if int(gp[GP.NAVIGATION]) == NAV_TRUE:
        nav[0], nav[1], nav[2] = n, e, h
        nav[3], nav[4], nav[5] = vn, ve, vd
        return
    if gs[GS.FIXES] == 0.0 or t - gs[GS.FIX_ARRIVED] >= gp[GP.GPS_PERIOD] - 1e-9:
        _take_fix(n, e, h, vn, ve, vd, t, gp, gs)
        # the heading sensor's ψ: a bias of its own for the drop, and noise
        k = 5.0 * (gs[GS.FIXES] - 1.0)  # the fix's own counters (`_take_fix`)
        bias, noise = normal_pair(gp[GP.SEED], k + 4)
        if gs[GS.FIXES] == 1.0:
            gs[GS.HEADING_BIAS] = gp[GP.HEADING_BIAS] * bias
        heading = psi + gs[GS.HEADING_BIAS] + gp[GP.SIGMA_HEADING] * noise
        estimate_wind(gs[GS.FIX_VN], gs[GS.FIX_VE], gs[GS.FIX_H], heading, rate, gp, gs)
    age = t - gs[GS.FIX_T]
    nav[0] = gs[GS.FIX_N] + gs[GS.FIX_VN] * age
    nav[1] = gs[GS.FIX_E] + gs[GS.FIX_VE] * age
    nav[2] = gs[GS.FIX_H] - gs[GS.FIX_VD] * age
    nav[3], nav[4], nav[5] = gs[GS.FIX_VN], gs[GS.FIX_VE], gs[GS.FIX_VD]


@njit(cache=True, inline="always")
def _take_fix(n, e, h, vn, ve, vd, t, gp, gs):  # pragma: no cover - compiled
    """A GNSS fix arriving at t: the state `latency` s before (extrapolated back at the
    present velocity) plus the receiver's errors, from the drop's own counter-based noise."""
    seed = gp[GP.SEED]
    # a fix's ten normal numbers, in Box–Muller pairs: counters 5·fix … 5·fix + 4
    k = 5.0 * gs[GS.FIXES]
    z0, z1 = normal_pair(seed, k)
    z2, z3 = normal_pair(seed, k + 1)
    z4, z5 = normal_pair(seed, k + 2)
    z6, _ = normal_pair(seed, k + 3)  # the pair k + 4 is the heading sensor's (navigate_by)
    first = gs[GS.FIXES] == 0.0
    tau = gp[GP.GNSS_CORRELATION]
    rho = 0.0 if first or tau <= 0.0 else np.exp(-gp[GP.GPS_PERIOD] / tau)
    keep = np.sqrt(1.0 - rho * rho)
    gs[GS.GNSS_ERR] = rho * gs[GS.GNSS_ERR] + keep * gp[GP.SIGMA_POSITION] * z0
    gs[GS.GNSS_ERR + 1] = rho * gs[GS.GNSS_ERR + 1] + keep * gp[GP.SIGMA_POSITION] * z1
    gs[GS.GNSS_ERR + 2] = rho * gs[GS.GNSS_ERR + 2] + keep * gp[GP.SIGMA_ALTITUDE] * z2
    late = gp[GP.LATENCY]
    sv = gp[GP.SIGMA_VELOCITY]
    gs[GS.FIX_N] = n - vn * late + gs[GS.GNSS_ERR]
    gs[GS.FIX_E] = e - ve * late + gs[GS.GNSS_ERR + 1]
    gs[GS.FIX_H] = h + vd * late + gs[GS.GNSS_ERR + 2]
    # near the ground the height is the laser altimeter's (the payload's above the ground):
    # GNSS's altitude error, some metres, is the whole of a small canopy's flare height
    payload = h - gp[GP.GROUND] - gp[GP.REACH]
    if payload < gp[GP.AGL_RANGE]:
        gs[GS.FIX_H] = h + vd * late + gp[GP.SIGMA_AGL] * z6
    gs[GS.FIX_VN] = vn + sv * z3
    gs[GS.FIX_VE] = ve + sv * z4
    gs[GS.FIX_VD] = vd + sv * z5
    gs[GS.FIX_T] = t - late
    gs[GS.FIX_ARRIVED] = t
    gs[GS.FIXES] += 1.0


@njit(cache=True, inline="always")
def forecast_at(gp, altitude):  # pragma: no cover - compiled
    """The forecast's horizontal wind (m/s, north, east) the guidance was given, at
    `altitude` (m MSL): linear between its tabulated heights, held beyond them."""
    step = gp[GP.FORECAST_STEP]
    if step <= 0.0:
        return 0.0, 0.0
    f = min(max((altitude - gp[GP.GROUND]) / step, 0.0), FORECAST_POINTS - 1.0)
    k = min(int(f), FORECAST_POINTS - 2)
    f -= k
    wn = (1.0 - f) * gp[GP.FORECAST_N + k] + f * gp[GP.FORECAST_N + k + 1]
    we = (1.0 - f) * gp[GP.FORECAST_E + k] + f * gp[GP.FORECAST_E + k + 1]
    return wn, we


@njit(cache=True)
def start_estimator(h, gp, gs):  # pragma: no cover - compiled
    """The wind estimator at altitude h (m MSL) before its first fix: the forecast's wind,
    its error of σ est_sigma_wind, the heading sensor unbiased (σ heading_bias)."""
    for i in range(EST_SIZE):
        gs[GS.EST + i] = 0.0
    for i in range(EST_SIZE * EST_SIZE):
        gs[GS.EST_P + i] = 0.0
    prior = (
        gp[GP.EST_SIGMA_WIND] ** 2,
        gp[GP.EST_SIGMA_WIND] ** 2,
        max(gp[GP.HEADING_BIAS], 1e-4) ** 2,
    )
    for i in range(EST_SIZE):
        gs[GS.EST_P + (EST_SIZE + 1) * i] = prior[i]
    gs[GS.EST_H] = h
    gs[GS.EST_UPDATES] = 0.0
    wn, we = forecast_at(gp, h)
    gs[GS.WIND_N], gs[GS.WIND_E] = wn, we
    gs[GS.WIND_OK] = 1.0


@njit(cache=True, inline="always")
def glide_airspeed(gp, brake, altitude):  # pragma: no cover - compiled
    """The horizontal airspeed (m/s) the glide table gives at symmetric deflection `brake`
    (rad; linear between its brakes) at `altitude` (m MSL): GLIDE_U times AIR_RATIO."""
    step = gp[GP.GLIDE_BRAKE] / (GLIDE_POINTS - 1)
    if step <= 0.0:
        u = gp[GP.GLIDE_U]
    else:
        f = min(max(brake / step, 0.0), GLIDE_POINTS - 1.0)
        k = min(int(f), GLIDE_POINTS - 2)
        f -= k
        u = (1.0 - f) * gp[GP.GLIDE_U + k] + f * gp[GP.GLIDE_U + k + 1]
    return u * air_ratio(gp, altitude)


@njit(cache=True)
def estimate_wind(vn, ve, h, heading, rate, gp, gs):  # pragma: no cover - compiled
    """Feed one GNSS fix — ground velocity (m/s), altitude h (m MSL) — and the heading
    sensor's ψ_m (rad) to the wind estimator, a Kalman filter (extended in the bias) over
    x = (e_n, e_e, β): the wind is the forecast's plus the error (e_n, e_e); the air
    velocity is the glide table's horizontal airspeed at the brakes set (`glide_airspeed`:
    its dependence on the symmetric brake, in the air at h) along the heading ψ_m − β, β
    the heading sensor's bias:

        v_g = F(h) + e + V(brake, h)·(cos(ψ_m − β), sin(ψ_m − β)) + noise

    (noise: along the heading, est_noise and the glide table's error, est_sigma_speed of
    V; across it, est_noise and the heading's noise times V). The bias is a state because
    it is not noise: its steady error across the heading is a wind error that turns with
    the canopy, which the S-turns tell apart from the wind's.
    Between fixes the error is carried down as the forecast's error is modelled, a
    Gauss–Markov process in height (σ est_sigma_wind, correlated over est_correlation m).
    A fix is taken only once the canopy has flown EST_SETTLE s straight (EST_STRAIGHT) with
    its brakes even (EST_ASYM), held (EST_BRAKE_STEP) and within the glide table, and it is
    gated at EST_GATE σ. The estimate at h goes to
    GS.WIND_N, GS.WIND_E."""
    m = EST_SIZE
    p = gs[GS.EST_P : GS.EST_P + m * m]
    x = gs[GS.EST : GS.EST + m]
    # carried down from the last fix's height: the forecast's error decorrelates with height
    rho = np.exp(-abs(h - gs[GS.EST_H]) / gp[GP.EST_CORRELATION])
    fresh = gp[GP.EST_SIGMA_WIND] ** 2 * (1.0 - rho * rho)
    x[0] *= rho
    x[1] *= rho
    for i in range(m):
        for k in range(m):
            p[m * i + k] *= (rho if i < 2 else 1.0) * (rho if k < 2 else 1.0)
    p[0] += fresh
    p[m + 1] += fresh
    gs[GS.EST_H] = h
    fn, fe = forecast_at(gp, h)
    brake_l, brake_r = gs[GS.BRAKE_L], gs[GS.BRAKE_R]
    sym = min(brake_l, brake_r)
    steady = (
        abs(rate) < EST_STRAIGHT
        and abs(brake_r - brake_l) < EST_ASYM
        and abs(sym - gs[GS.EST_BRAKE]) < EST_BRAKE_STEP
        and sym <= gp[GP.GLIDE_BRAKE] + 1e-9
        and gs[GS.PHASE] != FLARE
    )
    # the time flown steady so far: out of a turn or a change of brakes the canopy takes
    # some seconds to settle to the glide the table gives (1 m/s slow and 1.5° off its
    # heading, in the standard system's S-turns)
    gs[GS.EST_STEADY] = gs[GS.EST_STEADY] + gp[GP.GPS_PERIOD] if steady else 0.0
    gs[GS.EST_BRAKE] = sym
    usable = gs[GS.EST_STEADY] >= EST_SETTLE - 1e-9
    speed = glide_airspeed(gp, sym, h)
    if usable and speed > 1.0:
        c, s = np.cos(heading - x[2]), np.sin(heading - x[2])
        # the measurement's rows ∂v_g/∂x, north (1, 0, V s) and east (0, 1, −V c), and its
        # innovation; scalars throughout: no array is made per fix
        a0, a1 = speed * s, -speed * c
        y0 = vn - (fn + x[0] + speed * c)
        y1 = ve - (fe + x[1] + speed * s)
        # its noise: the airspeed model's along ψ; across it, with the heading's noise too
        common = gp[GP.EST_NOISE] ** 2 + gp[GP.SIGMA_VELOCITY] ** 2
        along = common + (gp[GP.EST_SIGMA_SPEED] * speed) ** 2
        across = common + (speed * gp[GP.SIGMA_HEADING]) ** 2
        # P Hᵀ, column by column
        u0 = p[0] + p[2] * a0
        u1 = p[3] + p[5] * a0
        u2 = p[6] + p[8] * a0
        w0 = p[1] + p[2] * a1
        w1 = p[4] + p[5] * a1
        w2 = p[7] + p[8] * a1
        s00 = along * c * c + across * s * s + u0 + a0 * u2
        s01 = (along - across) * c * s + w0 + a0 * w2
        s11 = along * s * s + across * c * c + w1 + a1 * w2
        det = s00 * s11 - s01 * s01
        if det > 0.0:
            i00, i01, i11 = s11 / det, -s01 / det, s00 / det  # S⁻¹
            mahalanobis = y0 * (i00 * y0 + i01 * y1) + y1 * (i01 * y0 + i11 * y1)
            if mahalanobis <= EST_GATE * EST_GATE:
                # K = P Hᵀ S⁻¹; x += K y; P −= K (P Hᵀ)ᵀ
                u, w = (u0, u1, u2), (w0, w1, w2)
                for i in range(EST_SIZE):
                    k0 = u[i] * i00 + w[i] * i01
                    k1 = u[i] * i01 + w[i] * i11
                    x[i] += k0 * y0 + k1 * y1
                    for k in range(EST_SIZE):
                        p[EST_SIZE * i + k] -= k0 * u[k] + k1 * w[k]
                gs[GS.EST_UPDATES] += 1.0
    gs[GS.WIND_N], gs[GS.WIND_E] = fn + x[0], fe + x[1]


@njit(cache=True)
def guidance_wind(altitude, wind_n, wind_e, gp, gs):  # pragma: no cover - compiled
    """The wind the guidance flies by at `altitude` (m MSL, its navigation's): the true
    one (wind_n, wind_e: NAV_TRUE, the oracle), or the forecast's plus the estimator's
    error (NAV_GPS: the true wind is not read)."""
    if int(gp[GP.NAVIGATION]) == NAV_TRUE:
        return wind_n, wind_e
    fn, fe = forecast_at(gp, altitude)
    # the error as it was at the last fix's height, carried to this one
    rho = np.exp(-abs(altitude - gs[GS.EST_H]) / gp[GP.EST_CORRELATION])
    return fn + rho * gs[GS.EST], fe + rho * gs[GS.EST + 1]


keep_cache_current(globals())
