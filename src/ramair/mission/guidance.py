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
from ramair.dynamics.eom import S6
from ramair.dynamics.layout import Layout, Slot

HOMING, LOITER, FINAL, FLARE = 0, 1, 2, 3
#: The largest angle (rad) the final leg weaves off the line to the target.
MAX_WEAVE = np.radians(50.0)
#: Symmetric deflections tabulated for the final's glide control (GLIDE_U, GLIDE_W).
GLIDE_POINTS = 5
#: The turn rate asked stays this fraction inside the spiral boundary: the rate flown
#: overshoots the rate asked by some 5 % in the S-turns' reversals.
SPIRAL_MARGIN = 0.85
#: The final's glide control lets the brakes go at this many flare heights.
RELEASE = 3.0
#: The final's glide control brakes only within this course error (rad): braked, a turn
#: is slower and steeper, and a turn toward the target is no place to spend height.
ON_COURSE = np.radians(20.0)
PHASE_NAMES = ("homing", "loiter", "final", "flare")

GUIDANCE_PARAMS = Layout(
    "guidance params",
    (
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
        Slot("ground", "m", "ground elevation, m MSL"),
        Slot("reach", "m", "payload's depth below the canopy's quarter chord, m"),
    ),
)
GP = GUIDANCE_PARAMS.index

GUIDANCE_STATE = Layout(
    "guidance state",
    (
        Slot("phase", "—", "HOMING, LOITER, FINAL or FLARE"),
        Slot("side", "—", "+1 or −1: the side of the wind line the S-turn is flying to"),
        Slot("integral", "rad", "the controller's integral of the turn-rate error"),
        Slot("brake_l", "rad", "left brake as last commanded"),
        Slot("brake_r", "rad", "right brake as last commanded"),
        Slot("final_n", "—", "direction of the final leg, north (unit, toward the target)"),
        Slot("final_e", "—", "direction of the final leg, east"),
        Slot("rate_cmd", "rad/s", "turn rate asked"),
        Slot("course_cmd", "rad", "ground course asked"),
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
def heading_rate(x):  # pragma: no cover - compiled
    """ψ̇ (rad/s) of a state: (q sin φ + r cos φ)/cos Θ."""
    phi, th = x[S6.PHI], x[S6.THETA]
    return (x[S6.Q] * np.sin(phi) + x[S6.R] * np.cos(phi)) / np.cos(th)


@njit(cache=True)
def ground_velocity(x):  # pragma: no cover - compiled
    """The canopy's north, east and down velocity (m/s) of a state."""
    cph, sph = np.cos(x[S6.PHI]), np.sin(x[S6.PHI])
    cth, sth = np.cos(x[S6.THETA]), np.sin(x[S6.THETA])
    cps, sps = np.cos(x[S6.PSI]), np.sin(x[S6.PSI])
    u, v, w = x[S6.U], x[S6.V], x[S6.W]
    vn = cth * cps * u + (sph * sth * cps - cph * sps) * v + (cph * sth * cps + sph * sps) * w
    ve = cth * sps * u + (sph * sth * sps + cph * cps) * v + (cph * sth * sps - sph * cps) * w
    vd = -sth * u + sph * cth * v + cph * cth * w
    return vn, ve, vd


@njit(cache=True)
def start_guidance(x, wind_n, wind_e, gp, gs):  # pragma: no cover - compiled
    """The guidance state of a drop starting at state x in a wind (m/s) at its height: the
    final leg into the wind, or, in calm air, along the line from the start to the target."""
    gs[GS.PHASE] = HOMING
    gs[GS.SIDE] = 1.0
    gs[GS.INTEGRAL] = 0.0
    gs[GS.BRAKE_L] = 0.0
    gs[GS.BRAKE_R] = 0.0
    set_final_direction(x, wind_n, wind_e, gp, gs)


@njit(cache=True)
def set_final_direction(x, wind_n, wind_e, gp, gs):  # pragma: no cover - compiled
    """Aim the final leg into the wind (toward the air's source), or keep the line from the
    canopy to the target when the wind is below `calm_wind`."""
    speed = np.hypot(wind_n, wind_e)
    if speed >= gp[GP.CALM_WIND]:
        gs[GS.FINAL_N], gs[GS.FINAL_E] = -wind_n / speed, -wind_e / speed
    else:
        d = np.hypot(x[S6.X], x[S6.Y])
        if d > 1.0:
            gs[GS.FINAL_N], gs[GS.FINAL_E] = -x[S6.X] / d, -x[S6.Y] / d
        else:
            gs[GS.FINAL_N], gs[GS.FINAL_E] = 1.0, 0.0


@njit(cache=True)
def guide(x, dt_control, wind_n, wind_e, gp, gs):  # pragma: no cover - compiled
    """One control period of guidance and control: update the guidance state `gs` of the
    canopy at state x in the wind (m/s) at its height, and set its brakes (GS.BRAKE_L,
    GS.BRAKE_R, rad) for the next `dt_control` s."""
    n, e = x[S6.X], x[S6.Y]
    height = -x[S6.Z] - gp[GP.GROUND] - gp[GP.REACH]  # of the payload
    vn, ve, _ = ground_velocity(x)
    ground_speed = np.hypot(vn, ve)
    course = np.arctan2(ve, vn)
    fn, fe = gs[GS.FINAL_N], gs[GS.FINAL_E]
    phase = int(gs[GS.PHASE])
    if phase != FLARE and height <= gp[GP.FLARE_HEIGHT]:
        phase = FLARE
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
    if phase == HOMING:
        target_course = np.arctan2(le - e, ln - n)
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
        steepest = _glide_height(gp, GLIDE_POINTS - 1, along_wind, to_target)
        # a weave only once the turn toward the target is done: a reversal asked in the
        # middle of that turn sends a slow-turning canopy round a loop
        aimed = abs(_wrap(target_course - course)) < MAX_WEAVE + ON_COURSE
        if phase == FINAL and aimed and height > steepest and height > 0.0:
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
    limit = min(gp[GP.MAX_RATE], SPIRAL_MARGIN * gp[GP.SPIRAL_ACCEL] / max(ground_speed, 1.0))
    rate = min(max(rate, -limit), limit)
    gs[GS.RATE_CMD] = rate
    # control: feedforward of the rate asked, PI on its error; + pulls the right side
    err = rate - heading_rate(x)
    gs[GS.INTEGRAL] += gp[GP.KI] * err * dt_control
    cap = gp[GP.MAX_ASYM]
    gs[GS.INTEGRAL] = min(max(gs[GS.INTEGRAL], -cap), cap)
    asym = gp[GP.RATE_GAIN] * (rate + gp[GP.KP] * err) + gp[GP.RATE_GAIN] * gs[GS.INTEGRAL]
    asym = min(max(asym, -cap), cap)
    sym = 0.0
    if phase == FLARE:
        sym = gp[GP.FLARE_BRAKE]
    elif phase == FINAL and abs(error) < ON_COURSE:  # the glide's slope only once aimed
        # the brakes let go RELEASE flare heights up, so that the flare pulls from the
        # unbraked glide's speed; the glide below that is the unbraked one's
        release = RELEASE * gp[GP.FLARE_HEIGHT]
        if height > release:
            last = release * max(gp[GP.GLIDE_U] - along_wind, 0.5) / gp[GP.GLIDE_W]
            reach = max(to_target - last, 0.0)
            sym = _glide_brake(gp, along_wind, reach, height - release)
    top = gp[GP.BRAKE_MAX]
    want_l = min(sym + (-asym if asym < 0.0 else 0.0), top)
    want_r = min(sym + (asym if asym > 0.0 else 0.0), top)
    # the actuators: a first-order lag, then the line speed's limit
    blend = 1.0 - np.exp(-dt_control / gp[GP.LAG]) if gp[GP.LAG] > 0.0 else 1.0
    step = gp[GP.BRAKE_RATE] * dt_control
    for k in range(2):
        slot = GS.BRAKE_L if k == 0 else GS.BRAKE_R
        want = want_l if k == 0 else want_r
        move = blend * (want - gs[slot])
        gs[slot] += min(max(move, -step), step)
    gs[GS.PHASE] = phase


keep_cache_current(globals())
