"""The shared layouts of guided flight: the parameters every law, the navigation, the
wind estimator and the controller read (GUIDANCE_PARAMS), the per-drop guidance state
(GUIDANCE_STATE), the phases — and LAW_SIGNATURE, the call every guidance law answers.

Frames: positions are north-east offsets (m) of the canopy from the target on the
ground's tangent plane; the wind is the air's velocity (m/s, NED). A law's own parameters
are in its own Layout (`ramair.mission.gnc.laws`), not here.
"""

from __future__ import annotations

from numba import types

from ramair.layout import Layout, Slot

HOMING, LOITER, FINAL, FLARE, UNGUIDED = 0, 1, 2, 3, 4
PHASE_NAMES = ("homing", "loiter", "final", "flare", "unguided")
NAV_TRUE, NAV_GPS = 0, 1
#: Symmetric deflections tabulated for the glide (GLIDE_U, GLIDE_W).
GLIDE_POINTS = 5
#: The glide's true airspeed is tabulated at this many altitudes (AIR_RATIO) ...
AIR_POINTS = 17
#: ... this far apart (m), from the ground up.
AIR_STEP = 1000.0
#: The forecast the guidance knows is tabulated at this many heights from the ground up.
FORECAST_POINTS = 240
#: The wind estimator's state: the forecast's error north and east, the heading sensor's
#: bias. (The airspeed is the glide table's: a factor on it as a state too gave the filter
#: k = 0, W = v_g — no airspeed, all wind — which fits every fix whatever the heading's
#: noise, and it went there: k 0.2 after 2,000 fixes of 1.5° noise.)
EST_SIZE = 3
#: Standard gravity (m/s²).
G0 = 9.80665
#: The navigation solution's length: north, east, altitude (m MSL), velocity north, east,
#: down (m/s), heading rate (rad/s).
NAV_SIZE = 7

GUIDANCE_PARAMS = Layout(
    "guidance params",
    (
        Slot("guided", "—", "1: navigation and guidance run; 0: hands off (the law `none`)"),
        Slot("flare_height", "m", "height of the payload above the ground to flare at"),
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
        Slot("sink", "m/s", "rate of descent of the unbraked glide"),
        Slot("airspeed", "m/s", "horizontal airspeed of the unbraked glide"),
        Slot("turn_rate", "rad/s", "the turn rate the system reaches at the largest deflection"),
        Slot("glide_brake", "rad", "largest symmetric deflection of the glide table"),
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

_VECTOR = types.float64[::1]
#: The call every guidance law answers, once a control period:
#: steer(nav, dt_control, wind_n, wind_e, lp, gp, gs) — the navigation solution (NAV_SIZE),
#: the control period (s), the wind the guidance flies by (m/s: its estimate, or the
#: oracle's), the law's own parameters lp, the shared parameters gp (GUIDANCE_PARAMS) and
#: the drop's guidance state gs (GUIDANCE_STATE), which it updates: the phase, the brakes
#: asked (GS.BRAKE_L, GS.BRAKE_R, rad) through `ramair.mission.gnc.control`.
LAW_SIGNATURE = types.void(
    _VECTOR, types.float64, types.float64, types.float64, _VECTOR, _VECTOR, _VECTOR
)
