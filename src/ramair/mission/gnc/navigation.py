"""The navigation solution a guidance law flies by: the true state (NAV_TRUE, an oracle that
says so in every output) or GNSS fixes (NAV_GPS: a Gauss–Markov position error, white
velocity noise, a rate and a latency; an AHRS heading with bias and noise; a laser
altimeter near the ground), each fix fed to the wind estimator (docs/guidance.md)."""

from __future__ import annotations

import numpy as np
from numba import njit

from ramair.compiled import into_batch_kernels, keep_cache_current
from ramair.dynamics.eom import S6, _rotation
from ramair.environment.noise import normal_pair
from ramair.mission.gnc.estimator import estimate_wind
from ramair.mission.gnc.layout import GP, GS, NAV_TRUE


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
def navigate(x, t, gp, gs, nav):  # pragma: no cover - compiled
    """The navigation solution the guidance flies by, into nav (north, east, altitude MSL,
    velocity north, east, down; heading rate): the true state's, or — NAV_GPS — the last
    GNSS fix carried forward at its velocity, with the gyros' true heading rate; every fix
    also feeds the wind estimator, with the heading sensor's ψ (`navigate_by`). The noise is
    the drop's own: its stream's seed is gp[GP.SEED] (`fly` gives each drop its own)."""
    vn, ve, vd = ground_velocity(x)
    navigate_by(x[S6.X], x[S6.Y], -x[S6.Z], vn, ve, vd, x[S6.PSI], heading_rate(x), t, gp, gs, nav)


@njit(cache=True, inline=into_batch_kernels)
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


@njit(cache=True, inline=into_batch_kernels)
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


keep_cache_current(globals())
