"""`phased` (the default): homing, energy management by S-turns, a final leg into the wind
timed by height, the flare (docs/guidance.md).

HOMING flies the ground course to the loiter point L, the final leg's length downwind of
the target; there, with height to spare, LOITER flies S-turns across the wind line through
L — crosswind legs that alternate left and right, so no turn is sustained one way — until
the height left is what the final leg needs (with a margin for the turn onto it); FINAL
flies the ground course to the target (into the wind), weaving across the line to it while
it has height to spare; FLARE pulls both brakes at the flare height.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ramair.compiled import keep_cache_current
from ramair.layout import Layout, Slot
from ramair.mission.gnc.control import fly_rate
from ramair.mission.gnc.glide import glide_brake, glide_height, glide_speed2, wrap
from ramair.mission.gnc.laws import GuidanceLaw, LawSetting
from ramair.mission.gnc.layout import (
    FINAL,
    FLARE,
    G0,
    GLIDE_POINTS,
    GP,
    GS,
    HOMING,
    LOITER,
)

#: Above this fraction of the airspeed, the wind where the canopy loiters is strong: it
#: faces the wind instead of flying S-turns across it.
STRONG_WIND = 0.5
#: A loiter more than this many S-turn half widths from the loiter point L goes back to L.
LEASH = 3.0
#: The largest angle (rad) the final leg weaves off the line to the target.
MAX_WEAVE = np.radians(50.0)
#: The final joins its line into the wind aiming this fraction of the target's distance
#: ahead along it (at least 30 m): the landing on the line, heading into the wind.
LOOK_AHEAD = 0.5
#: The final's glide control brakes only within this course error (rad): braked, a turn
#: is slower and steeper, and a turn toward the target is no place to spend height.
ON_COURSE = np.radians(20.0)
#: Below this many final layers (the height the final leg flies through) the forecast's
#: low-level wind the final is planned by is corrected by the error met there.
NEAR = 2.0
#: On the approach (the last turn margin above the flare) the final converges on its line
#: at no more than this angle (rad).
INTERCEPT = np.radians(15.0)

PARAMS = Layout(
    "phased law params",
    (
        Slot("final_leg", "m", "length of the final leg into the wind"),
        Slot("half_width", "m", "half the width of the S-turns across the wind line"),
        Slot("dead_band", "rad", "course error under which no turn is asked"),
        Slot("course_gain", "1/s", "turn rate asked per course error"),
        Slot("turn_margin", "s", "time allowed beyond the turn onto the final leg"),
        Slot("calm_wind", "m/s", "below this wind speed the final leg keeps its approach"),
        Slot("final_wind_n", "m/s", "the forecast's wind over the final's heights, north"),
        Slot("final_wind_e", "m/s", "… east"),
        Slot("final_wind_known", "—", "1: plan the final by that wind; 0: by the wind here"),
        Slot("final_layer", "m", "the height the final leg flies through (unbraked)"),
        Slot("near_wind_n", "m/s", "the forecast's wind from one to NEAR final layers, north"),
        Slot("near_wind_e", "m/s", "… east"),
    ),
)
PP = PARAMS.index
#: The final leg's default length in seconds of the unbraked glide (s): long enough for the
#: glide control's brakes to move the landing by more than an S-turn's quantum of height.
FINAL_TIME = 45.0


def parameters(settings, context) -> np.ndarray:
    """The phased law's parameters: the final leg (`final_leg_m`, or FINAL_TIME of the
    unbraked glide), the S-turns' half width (`half_width_m`, or the turn's diameter at
    the rate it reaches), and the forecast's wind over the final's heights — the final is
    aimed and timed by it (without a forecast, by the wind where the canopy is)."""
    u0, w0 = context.airspeed, context.sink
    lp = PARAMS.zeros()
    radius = u0 / context.turn_rate
    half_width = settings.law_setting("half_width")
    half_width = half_width if half_width is not None else 2.0 * radius
    final_leg = settings.law_setting("final_leg")
    final_leg = final_leg if final_leg is not None else FINAL_TIME * u0
    lp[PP.FINAL_LEG], lp[PP.HALF_WIDTH] = final_leg, half_width
    lp[PP.DEAD_BAND], lp[PP.COURSE_GAIN] = settings.dead_band, settings.course_gain
    lp[PP.TURN_MARGIN] = settings.law_setting("turn_margin")
    lp[PP.CALM_WIND] = settings.law_setting("calm_wind")
    if context.forecast is not None:
        layer = final_leg * w0 / u0  # the height the final leg takes, unbraked

        def mean_wind(bottom, top):  # the forecast's horizontal wind over heights, m/s
            heights = context.ground + np.linspace(bottom, top, 41)
            v = np.asarray(context.forecast.at(heights), dtype=float)
            return np.mean(v[:, 0]), np.mean(v[:, 1])

        lp[PP.FINAL_WIND_N], lp[PP.FINAL_WIND_E] = mean_wind(0.0, layer)
        lp[PP.FINAL_WIND_KNOWN] = 1.0
        lp[PP.FINAL_LAYER] = layer
        lp[PP.NEAR_WIND_N], lp[PP.NEAR_WIND_E] = mean_wind(layer, NEAR * layer)
    return lp


@njit(cache=True)
def set_final_direction(n, e, wind_n, wind_e, lp, gs, keep):  # pragma: no cover - compiled
    """Aim the final leg into the wind (toward the air's source); below `calm_wind`, keep
    the direction it has (`keep`), or take the line from (n, e) to the target."""
    speed = np.hypot(wind_n, wind_e)
    if speed >= lp[PP.CALM_WIND]:
        gs[GS.FINAL_N], gs[GS.FINAL_E] = -wind_n / speed, -wind_e / speed
    elif not keep:
        d = np.hypot(n, e)
        if d > 1.0:
            gs[GS.FINAL_N], gs[GS.FINAL_E] = -n / d, -e / d
        else:
            gs[GS.FINAL_N], gs[GS.FINAL_E] = 1.0, 0.0


@njit(cache=True)
def steer(nav, dt_control, wind_n, wind_e, lp, gp, gs):  # pragma: no cover - compiled
    """One control period of guidance and control: update the guidance state `gs` of the
    canopy by its navigation solution `nav` (`navigate`) in the wind (m/s) it flies by,
    and set its brakes (GS.BRAKE_L, GS.BRAKE_R, rad) for the next `dt_control` s."""
    n, e = nav[0], nav[1]
    height = nav[2] - gp[GP.GROUND] - gp[GP.REACH]  # of the payload
    vn, ve = nav[3], nav[4]
    phase = int(gs[GS.PHASE])
    # §8.3's spiral boundary is on the turn in the air: the airspeed times the turn rate
    airspeed = np.hypot(vn - wind_n, ve - wind_e)
    wind_n_here, wind_e_here = wind_n, wind_e
    here = np.hypot(wind_n, wind_e)  # the wind where the canopy is (m/s)
    if lp[PP.FINAL_WIND_KNOWN] != 0.0 and (phase == HOMING or phase == LOITER):
        # the final is planned by the wind it will fly in, near the ground (the forecast's),
        # not the wind up here: aloft it can blow from elsewhere, and harder. Within NEAR
        # final layers of the ground, the forecast's error there is the error met here (it
        # is correlated over a kilometre of height): the forecast's final wind corrected by
        # the wind met less the forecast's at these heights
        met_n, met_e = wind_n, wind_e
        wind_n, wind_e = lp[PP.FINAL_WIND_N], lp[PP.FINAL_WIND_E]
        if height <= NEAR * lp[PP.FINAL_LAYER]:
            wind_n += met_n - lp[PP.NEAR_WIND_N]
            wind_e += met_e - lp[PP.NEAR_WIND_E]
    if phase == HOMING or phase == LOITER:  # into the wind
        set_final_direction(n, e, wind_n, wind_e, lp, gs, True)
    course = np.arctan2(ve, vn)
    fn, fe = gs[GS.FINAL_N], gs[GS.FINAL_E]
    if phase != FLARE and height <= gp[GP.FLARE_HEIGHT]:
        phase = FLARE
    # the final leg: its ground speed into the wind and the height it takes from here
    along_wind = -(wind_n * fn + wind_e * fe)  # head wind on the final leg, m/s
    to_target = np.hypot(n, e)
    # the height the final takes from here: at the middle of the glide control's range (so
    # that it can stretch or steepen the glide), and the turn margin's at the unbraked sink
    # and the turn toward the target from the present course, at the reachable turn rate
    needed = glide_height(gp, GLIDE_POINTS // 2, along_wind, to_target)
    turn = abs(wrap(np.arctan2(-e, -n) - course)) / gp[GP.TURN_RATE]
    needed += gp[GP.SINK] * (turn + lp[PP.TURN_MARGIN])
    # the loiter point: the final leg's length short of the target, on its line
    ln, le = -lp[PP.FINAL_LEG] * fn, -lp[PP.FINAL_LEG] * fe
    if phase == HOMING:
        if np.hypot(n - ln, e - le) < lp[PP.HALF_WIDTH]:
            phase = LOITER
        if height <= needed:
            phase = FINAL
    elif phase == LOITER and height <= needed:
        phase = FINAL
    reverse = 0.0  # a turn direction imposed on a reversal (0: the shorter way)
    # the approach: the last turn margin above the flare, flown unbraked and steady down the
    # final's line — no weave and no sharp intercept: a canopy still turning as it flares
    # lands on a wing, and off the wind
    approach = height <= gp[GP.FLARE_HEIGHT] + gp[GP.SINK] * lp[PP.TURN_MARGIN]
    if phase == HOMING:
        target_course = np.arctan2(le - e, ln - n)
    elif phase == LOITER and np.hypot(n - ln, e - le) > LEASH * lp[PP.HALF_WIDTH]:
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
        target_course = np.arctan2(into_e, into_n) - np.arctan2(cross, lp[PP.HALF_WIDTH])
    elif phase == LOITER:
        # S-turns: crosswind legs to either side of the wind line through L, each leaning
        # toward L along the line so that the pattern does not drift off it
        cross = -(n - ln) * fe + (e - le) * fn  # right of the final direction, m
        if cross * gs[GS.SIDE] > lp[PP.HALF_WIDTH]:
            gs[GS.SIDE] = -gs[GS.SIDE]
        along = (n - ln) * fn + (e - le) * fe  # past L toward the target, m
        lean = np.arctan2(along, lp[PP.HALF_WIDTH])  # back toward L, either side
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
        windy = np.hypot(wind_n, wind_e) >= lp[PP.CALM_WIND]
        if windy and ahead > 0.0:  # onto the line into the wind, converging as it nears
            cross = -n * fe + e * fn  # right of the line, m
            look = max(LOOK_AHEAD * ahead, 30.0)
            intercept = np.arctan2(cross, look)
            if approach:
                intercept = min(max(intercept, -INTERCEPT), INTERCEPT)
            target_course = np.arctan2(fe, fn) - intercept
        elif windy and phase != FLARE and to_target > lp[PP.HALF_WIDTH]:
            # far past the target along a line the wind has since turned from (the final's
            # direction is fixed when it starts): back to the target — straight on, the
            # wind estimate's error of a few degrees had carried drops 2 km beyond it
            target_course = np.arctan2(-e, -n)
        elif windy or phase == FLARE:
            # past the target into the wind, or flaring: straight on along the final's line.
            # Turning back to a target just overflown lands downwind, and a turn in the
            # flare lands on one wing
            target_course = np.arctan2(fe, fn)
        steepest = glide_height(gp, GLIDE_POINTS - 1, along_wind, to_target)
        # a weave only once the turn toward the target is done: a reversal asked in the
        # middle of that turn sends a slow-turning canopy round a loop
        aimed = abs(wrap(target_course - course)) < MAX_WEAVE + ON_COURSE
        if phase == FINAL and aimed and height > steepest and not approach:
            beta = np.arccos(max(steepest / height, np.cos(MAX_WEAVE)))
            cross = -n * fe + e * fn  # right of the final line through the target, m
            if cross * gs[GS.SIDE] > 0.5 * lp[PP.HALF_WIDTH]:
                gs[GS.SIDE] = -gs[GS.SIDE]
            target_course += gs[GS.SIDE] * beta
            reverse = gs[GS.SIDE]
    gs[GS.COURSE_CMD] = target_course
    # the turn rate asked, inside the dead band none, inside the spiral boundary always
    error = wrap(target_course - course)
    if reverse != 0.0 and abs(error) > 0.5 * np.pi and error * reverse < 0.0:
        error = reverse * (2.0 * np.pi - abs(error))  # S-turns: each reversal the other way
    rate = 0.0 if abs(error) < lp[PP.DEAD_BAND] else lp[PP.COURSE_GAIN] * error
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
            dive = 0.5 * (glide_speed2(gp, 0.0) - glide_speed2(gp, b)) / G0
            release = gp[GP.FLARE_HEIGHT] + gp[GP.SINK] * lp[PP.TURN_MARGIN]
            last = (release - dive) * max(gp[GP.GLIDE_U] - along_wind, 0.5) / gp[GP.GLIDE_W]
            reach = max(to_target - max(last, 0.0), 0.0)
            sym = glide_brake(gp, along_wind, reach, height - release)
    fly_rate(nav, dt_control, rate, airspeed, sym, gp, gs)
    gs[GS.PHASE] = phase


def _entry(nav, dt_control, wind_n, wind_e, lp, gp, gs):  # pragma: no cover - compiled
    steer(nav, dt_control, wind_n, wind_e, lp, gp, gs)


LAW = GuidanceLaw(
    "phased",
    "homing, S-turns across the wind, a final leg into the wind timed by height, the flare",
    PARAMS,
    parameters,
    steer,
    _entry,
    settings=(
        # None: FINAL_TIME of the unbraked glide's airspeed; two radii of the tightest turn
        LawSetting("final_leg", "final_leg_m", 20.0, 5000.0, "m"),
        LawSetting("half_width", "half_width_m", 10.0, 5000.0, "m"),
        LawSetting("turn_margin", "turn_margin_s", 0.0, 120.0, "s", 8.0),
        LawSetting("calm_wind", "calm_wind_m_s", 0.0, 20.0, "m/s", 0.5),
    ),
)

keep_cache_current(globals())
