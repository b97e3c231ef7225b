"""Compiled opening-load integrator (§9.3, Fig 55): one case, or many in parallel.

State: V (m/s, along the path), θ (rad, the path from the vertical, Fig 55), h (m), x (m).

    m dV/dt = m g cos θ − F,   dθ/dt = −g sin θ / V,   dh/dt = −V cos θ,   dx/dt = V sin θ

Force-coefficient method: F = ½ρV²·C_F(t)·S0. Added-mass method: F = ½ρV²·C_D·S′ +
a11·dV/dt + V·da11/dt with a11 = ρD³/3, so that (m + a11) dV/dt = m g cos θ − ½ρV²C_D S′ −
V da11/dt. Either way F = m (g cos θ − dV/dt) is the force the lines carry.

Each stage is integrated in fixed RK4 steps of ti/n; a hold between stages lands exactly on
a disreef time. Every step boundary that is a discontinuity of the force law (end of a
stage's inflation, start of the next) is recorded twice — left and right limit — so the
recorded force history integrates exactly piecewise.

All compiled functions live in this one file: numba's cache tracks a function's own file.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from ramair.compiled import into_batch_kernels, keep_cache_current

METHOD_CF = 0
METHOD_ADDED_MASS = 1

TRIGGER_TIME = 1
TRIGGER_SPEED = 2

OK = 0
NEVER_DISREEFED = 1  # a speed trigger was not reached within the time limit
NOT_FINITE = 2  # the speed fell to zero or the state stopped being finite
FULL = 3  # the record arrays were too short (the caller retries with more room)
GROUND = 4  # the altitude reached zero before the canopy was fully open

WARN_LATE_DISREEF = 1  # a disreef time came before the previous stage had inflated

# A held stage changes only by the slow deceleration and turn of the path: its steps are
# this many inflation steps long (halving them is tested to change nothing that matters).
HOLD_STRIDE = 4.0

# Columns of a record row.
R_T, R_V, R_TH, R_H, R_X, R_F, R_STAGE, R_AREA = range(8)
N_REC = 8

# Summary layout: fixed part, then (peak force, its time) per stage.
S_STATUS, S_WARN, S_TFULL, S_VFULL, S_THFULL, S_HFULL, S_XFULL, S_NREC = range(8)
N_SUMMARY = 8

# Constants layout.
C_S0, C_D0, C_G, C_CF, C_METHOD, C_HOLD, C_STEPS, C_AFTER, C_TMAX, C_H0, C_DH, C_NH = range(12)
N_CONST = 12


@njit(cache=True, inline="always")
def _density(table, h0, dh, n, h):
    s = (h - h0) / dh
    if s <= 0.0:
        return table[0]
    if s >= n - 1:
        return table[n - 1]
    i = int(s)
    f = s - i
    return table[i] * (1.0 - f) + table[i + 1] * f


@njit(cache=True, inline="always")
def _signature(sig_x, sig_c, x):
    """Normalised C_F/C_F,steady at x = t/ti while inflating; §9.3's 1.5·x³ when no table
    is given. A table ending in a repeated x = 1 jumps there: inflation sees the left value."""
    if sig_x.size == 0:
        if x >= 1.0:
            return 1.5
        return 1.5 * x * x * x
    m = sig_x.size
    if sig_x[m - 2] == sig_x[m - 1]:
        m -= 1
    if x >= sig_x[m - 1]:
        return sig_c[m - 1]
    return np.interp(x, sig_x[:m], sig_c[:m])


@njit(cache=True)
def _rates(y, m, tloc, ti, inflating, base, target, c, sig_x, sig_c, rho_t, out):
    """Derivatives of (V, θ, h, x) into out[0:4]; returns (force N, area fraction)."""
    V, th, h = y[0], y[1], y[2]
    g = c[C_G]
    rho = _density(rho_t, c[C_H0], c[C_DH], int(c[C_NH]), h)
    q = 0.5 * rho * V * V
    gcos = g * math.cos(th)
    hold = c[C_HOLD] != 0.0
    if c[C_METHOD] == METHOD_CF:
        shape = _signature(sig_x, sig_c, tloc / ti) if inflating else 1.0
        cf = base + (target - base) * shape
        force = q * cf * c[C_S0]
        dV = 0.0 if hold else gcos - force / m
        area = cf / c[C_CF]
    else:
        if inflating:
            x = tloc / ti
            D = base + (target - base) * x**1.5
            dD = (target - base) * 1.5 * math.sqrt(x) / ti
        else:
            D, dD = target, 0.0
        a11 = rho * D * D * D / 3.0
        da11 = rho * D * D * dD
        drag = q * c[C_CF] * math.pi * D * D / 4.0
        dV = 0.0 if hold else (m * gcos - drag - V * da11) / (m + a11)
        force = drag + a11 * dV + V * da11  # = m (g cos θ − dV/dt) when free
        area = (D / c[C_D0]) ** 2
    out[0] = dV
    out[1] = 0.0 if hold else -g * math.sin(th) / V
    out[2] = -V * math.cos(th)
    out[3] = V * math.sin(th)
    return force, area


@njit(cache=True)
def _step(y, m, tloc, dt, ti, inflating, base, target, c, sig_x, sig_c, rho_t, k1, k2, k3, k4, tmp):
    """One RK4 step of (V, θ, h, x) in place; returns the force and area at its end."""
    _rates(y, m, tloc, ti, inflating, base, target, c, sig_x, sig_c, rho_t, k1)
    for j in range(4):
        tmp[j] = y[j] + 0.5 * dt * k1[j]
    _rates(tmp, m, tloc + 0.5 * dt, ti, inflating, base, target, c, sig_x, sig_c, rho_t, k2)
    for j in range(4):
        tmp[j] = y[j] + 0.5 * dt * k2[j]
    _rates(tmp, m, tloc + 0.5 * dt, ti, inflating, base, target, c, sig_x, sig_c, rho_t, k3)
    for j in range(4):
        tmp[j] = y[j] + dt * k3[j]
    _rates(tmp, m, tloc + dt, ti, inflating, base, target, c, sig_x, sig_c, rho_t, k4)
    for j in range(4):
        y[j] += dt * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]) / 6.0
    return _rates(y, m, tloc + dt, ti, inflating, base, target, c, sig_x, sig_c, rho_t, k1)


@njit(cache=True, inline=into_batch_kernels)
def _record(rec, n, t, y, force, stage, area):
    if n < rec.shape[0]:
        rec[n, R_T], rec[n, R_V], rec[n, R_TH] = t, y[0], y[1]
        rec[n, R_H], rec[n, R_X], rec[n, R_F] = y[2], y[3], force
        rec[n, R_STAGE], rec[n, R_AREA] = stage, area
    return n + 1


@njit(cache=True)
def open_case(V0, th0, h0, m, frac, tau0, ti_fixed, trig_kind, trig_val, c, sig_x, sig_c,
              rho_t, rec, summary):  # fmt: skip
    """Fly one opening through every stage; fills `summary` (and `rec` if it has rows)."""
    nst = frac.size
    steps = int(c[C_STEPS])
    y = np.array([V0, th0, h0, 0.0])
    k1, k2, k3, k4, tmp = np.empty(4), np.empty(4), np.empty(4), np.empty(4), np.empty(4)
    cf_method = c[C_METHOD] == METHOD_CF
    t = 0.0
    n = 0
    status = OK
    warn = 0
    base = 0.0
    summary[:] = 0.0
    for k in range(nst):
        target = frac[k] * c[C_CF] if cf_method else c[C_D0] * math.sqrt(frac[k])
        D_stage = c[C_D0] * math.sqrt(frac[k])
        ti = ti_fixed[k] if ti_fixed[k] > 0.0 else tau0[k] * D_stage / y[0]
        dt = ti / steps
        peak, t_peak = 0.0, t
        # right limit at the stage's start
        force, area = _rates(y, m, 0.0, ti, True, base, target, c, sig_x, sig_c, rho_t, k1)
        n = _record(rec, n, t, y, force, k + 1, area)
        if force > peak:
            peak, t_peak = force, t
        for i in range(steps):
            force, area = _step(
                y, m, i * dt, dt, ti, True, base, target, c, sig_x, sig_c, rho_t, k1, k2, k3,
                k4, tmp,
            )  # fmt: skip
            t += dt
            n = _record(rec, n, t, y, force, k + 1, area)
            if force > peak:
                peak, t_peak = force, t
            if not (np.isfinite(y[0]) and y[0] > 0.0):
                status = NOT_FINITE
                break
            if y[2] <= 0.0:
                status = GROUND
                break
        if status != OK:
            summary[N_SUMMARY + 2 * k], summary[N_SUMMARY + 2 * k + 1] = peak, t_peak
            break
        # right limit: the stage is open and holds its area
        force, area = _rates(y, m, 0.0, ti, False, base, target, c, sig_x, sig_c, rho_t, k1)
        n = _record(rec, n, t, y, force, k + 1, area)
        if k == nst - 1:
            summary[S_TFULL], summary[S_VFULL], summary[S_THFULL] = t, y[0], y[1]
            summary[S_HFULL], summary[S_XFULL] = y[2], y[3]
            hold_steps = int(np.ceil(c[C_AFTER] * steps / HOLD_STRIDE))
            dt *= HOLD_STRIDE
            t_end = -1.0
        elif trig_kind[k + 1] == TRIGGER_TIME:
            t_end = trig_val[k + 1]
            if t_end <= t:
                warn |= WARN_LATE_DISREEF
                hold_steps = 0
            else:
                hold_steps = int(np.ceil((t_end - t) / (HOLD_STRIDE * dt) - 1e-9))
                dt = (t_end - t) / hold_steps
        else:
            t_end = -1.0
            dt *= HOLD_STRIDE
            hold_steps = int(np.ceil(c[C_TMAX] / dt))
        by_speed = k < nst - 1 and trig_kind[k + 1] == TRIGGER_SPEED
        reached = False
        for i in range(hold_steps):
            if by_speed and y[0] <= trig_val[k + 1]:
                reached = True
                break
            force, area = _step(
                y, m, 0.0, dt, ti, False, base, target, c, sig_x, sig_c, rho_t, k1, k2, k3,
                k4, tmp,
            )  # fmt: skip
            t = t_end if (t_end > 0.0 and i == hold_steps - 1) else t + dt
            n = _record(rec, n, t, y, force, k + 1, area)
            if force > peak:
                peak, t_peak = force, t
            if not (np.isfinite(y[0]) and y[0] > 0.0):
                status = NOT_FINITE
                break
            if y[2] <= 0.0:
                status = GROUND if k < nst - 1 else OK
                break
            if t > c[C_TMAX]:
                break
        summary[N_SUMMARY + 2 * k], summary[N_SUMMARY + 2 * k + 1] = peak, t_peak
        if status != OK:
            break
        if by_speed and not reached and y[0] > trig_val[k + 1]:
            status = NEVER_DISREEFED
            break
        base = target
    if rec.shape[0] > 0 and n > rec.shape[0]:
        status = FULL if status == OK else status
    summary[S_STATUS], summary[S_WARN], summary[S_NREC] = status, warn, min(n, rec.shape[0])


@njit(cache=True, parallel=True)
def open_batch(V0, th0, h0, m, frac, tau0, ti_fixed, trig_kind, trig_val, c, sig_x, sig_c,
               rho_t, summaries):  # fmt: skip
    """Many openings (arrays V0, th0, h0, m of one length) without records, in parallel."""
    rec = np.empty((0, N_REC))
    for j in prange(V0.size):
        open_case(
            V0[j], th0[j], h0[j], m[j], frac, tau0, ti_fixed, trig_kind, trig_val, c, sig_x,
            sig_c, rho_t, rec, summaries[j],
        )  # fmt: skip


# numba keys its cache by this file alone; this keys it by every source of compiled code
keep_cache_current(globals())
