"""The onboard wind estimator and the wind the guidance flies by: a Kalman filter over the
forecast's error (north, east) and the heading sensor's bias, fed by GNSS fixes and the
glide table's airspeed at the brakes set (docs/guidance.md, "Navigation")."""

from __future__ import annotations

import numpy as np
from numba import njit

from ramair.compiled import keep_cache_current
from ramair.mission.gnc.glide import glide_airspeed
from ramair.mission.gnc.layout import EST_SIZE, FLARE, FORECAST_POINTS, GP, GS, NAV_TRUE

#: The wind estimator takes no fix while the canopy turns faster than this (rad/s): in a
#: turn the horizontal airspeed is not the straight glide's the glide table gives.
EST_STRAIGHT = np.radians(3.0)
#: ... nor while the brakes differ by more than this (rad).
EST_ASYM = np.radians(8.0)
#: ... nor while the symmetric brake moved by more than this (rad) since the last fix ...
EST_BRAKE_STEP = np.radians(0.5)
#: ... nor until the canopy has flown so for this long (s).
EST_SETTLE = 6.0
#: ... and rejects a fix whose innovation is beyond this many of its σ.
EST_GATE = 5.0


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
