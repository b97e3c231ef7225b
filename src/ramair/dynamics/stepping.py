"""Compiled fixed-step integration of N trajectories of any dynamics model (the Python side
is `ramair.dynamics.integrate`).

One kernel serves every model: its `kind` (`ramair.dynamics.kinds`: RIGID, the 6-DOF of
`eom`; TWO_BODY, the 9-DOF of `two_body`) is a type, so numba compiles the kernel once per
model with that model's derivative alone in it, and the state's length comes from the
arrays. The canopy's twelve states lead every model's state (CANOPY_STATE), so the
stop rules read them alike; only the payload's altitude differs.
"""

from __future__ import annotations

from collections import namedtuple

import numpy as np
from numba import njit, prange

from ramair.compiled import into_batch_kernels, keep_cache_current
from ramair.dynamics.eom import FAST, PA, S6
from ramair.dynamics.kinds import (
    batch_flies,
    derivative_of,
    in_batch,
    payload_altitude_of,
    payload_tumbles,
)
from ramair.dynamics.kinds import state_derivative as model_derivative
from ramair.dynamics.two_body import WORK
from ramair.environment.wind import GUST_ONE_MINUS_COSINE

# The records the batch kernels take, so that no two arrays of one type can be swapped by
# position (N trajectories a batch).
#: The steps: from t0 (s), nsteps of dt (s), a record every `every` steps.
Steps = namedtuple("Steps", "t0 dt nsteps every")
#: The model flown: its kind (`kinds.RIGID`, `kinds.TWO_BODY`) and its parameters (that model's
#: Layout; N × it where each trajectory has its own); its AeroTables go beside it (a record
#: inside a record does not pass into numba's parallel loop).
ModelParams = namedtuple("ModelParams", "kind params")
#: Each trajectory's brakes: the times (N × K, s) and (left, right) values (N × K × 2,
#: rad) of its piecewise-linear schedule.
Controls = namedtuple("Controls", "times values")
#: The air: each trajectory's gusts (N × G × 7) and the wind profile all fly, its
#: altitudes (K, m MSL) and velocities (K × 3, m/s NED).
Air = namedtuple("Air", "gusts altitude velocity")
#: What a batch writes: the records (N × slots × state; [:, 0] the start), each
#: trajectory's stop status and time (s).
History = namedtuple("History", "records status stopped_at")
RUNNING, GROUND, NOT_FINITE, TUMBLING = 0, 1, 2, 3
#: |Θ|, |φ| of the canopy (or |θ_r| of the payload to it) beyond which a run tumbles, rad.
TUMBLE_ANGLE = 1.396


@njit(cache=True, inline="always")
def _table_at(times, values, side, t):
    n = times.size
    if t <= times[0]:
        return values[0, side]
    if t >= times[n - 1]:
        return values[n - 1, side]
    k = 0
    while times[k + 1] < t:
        k += 1
    f = (t - times[k]) / (times[k + 1] - times[k])
    return values[k, side] * (1.0 - f) + values[k + 1, side] * f


@njit(cache=True, inline=into_batch_kernels)
def wind_at(t, h, gusts, wind_h, wind_v, out_v, out_grad, out_rate):  # pragma: no cover - compiled
    """Air velocity (m/s), its gradient with altitude (the profile's, 1/s) and its rate at a
    fixed point (the gusts', m/s²) at time t (s) and altitude h (m)."""
    n = wind_h.size
    if h <= wind_h[0]:
        k, f, grad = 0, 0.0, 0.0
    elif h >= wind_h[n - 1]:
        k, f, grad = n - 2, 1.0, 0.0
    else:
        k = np.searchsorted(wind_h, h) - 1  # wind_h[k] < h <= wind_h[k + 1]
        f = (h - wind_h[k]) / (wind_h[k + 1] - wind_h[k])
        grad = 1.0 / (wind_h[k + 1] - wind_h[k])
    for i in range(3):
        out_v[i] = wind_v[k, i] * (1.0 - f) + wind_v[k + 1, i] * f
        out_grad[i] = (wind_v[k + 1, i] - wind_v[k, i]) * grad
        out_rate[i] = 0.0
    for g in range(gusts.shape[0]):
        kind, t0, dur, rise = gusts[g, 0], gusts[g, 1], gusts[g, 2], gusts[g, 3]
        s = t - t0
        if s < 0.0 or s > dur:
            continue
        if int(kind) == GUST_ONE_MINUS_COSINE:
            w = 2.0 * np.pi / dur
            amp = 0.5 * (1.0 - np.cos(w * s))
            rate = 0.5 * w * np.sin(w * s)
        else:
            amp, rate = 1.0, 0.0
            if rise > 0.0:
                if s < rise:
                    amp, rate = s / rise, 1.0 / rise
                elif s > dur - rise:
                    amp, rate = (dur - s) / rise, -1.0 / rise
        for i in range(3):
            out_v[i] += amp * gusts[g, 4 + i]
            out_rate[i] += rate * gusts[g, 4 + i]


@njit(cache=True, inline="always")
def stop_code(kind, x, prm, reach):  # pragma: no cover - compiled
    """RUNNING, or why a trajectory at state x stops: NOT_FINITE, TUMBLING, GROUND (the
    payload at or below the ground; reach: how far below C a part can hang, m)."""
    for i in range(x.size):
        if not np.isfinite(x[i]):
            return NOT_FINITE
    if abs(x[S6.THETA]) > TUMBLE_ANGLE or abs(x[S6.PHI]) > TUMBLE_ANGLE:
        return TUMBLING
    if payload_tumbles(kind, x, TUMBLE_ANGLE):
        return TUMBLING
    if -x[S6.Z] - reach < prm[PA.GROUND] and payload_altitude_of(kind, x, prm) < prm[PA.GROUND]:
        return GROUND
    return RUNNING


@njit(cache=True, inline=into_batch_kernels)
def step_one(
    kind, x, t, dt, ctrl_t, ctrl_v, gusts, wind_h, wind_v, prm, tab, kd, ksum, tmp, air, work
):  # pragma: no cover - compiled
    # Inlined into each loop that steps, and that loop into its parallel loop (called, the
    # 6-DOF flew 7,100× real time against 17,700×: the parallel loop's arrays are noalias);
    # one derivative in it, inlined once (four inlined copies took LLVM minutes to
    # compile); its output kd is summed into ksum with RK4's weights as it comes, so no
    # stage array is chosen per stage. The middle two stages share their time and brakes.
    # air (12): the wind, its gradient with altitude and its rate; then the turbulence's
    # gust (NED, m/s), held through the step and added to the wind at every stage.
    n = x.size
    h2 = 0.5 * dt
    wv, wg, wr = air[0:3], air[3:6], air[6:9]
    for i in range(n):
        tmp[i] = x[i]
        ksum[i] = 0.0
    bl, br = 0.0, 0.0
    for stage in range(4):
        ts = t if stage == 0 else (t + dt if stage == 3 else t + h2)
        if stage != 2:
            bl = _table_at(ctrl_t, ctrl_v, 0, ts)
            br = _table_at(ctrl_t, ctrl_v, 1, ts)
        wind_at(ts, -tmp[S6.Z], gusts, wind_h, wind_v, wv, wg, wr)
        wv[0] += air[9]
        wv[1] += air[10]
        wv[2] += air[11]
        if batch_flies(kind):  # the 6-DOF's derivative inlined into the parallel kernels
            model_derivative(kind, tmp, bl, br, wv, wg, wr, prm, tab, kd, work)
        else:  # called: compiled once, with the equilibrium solve's
            derivative_of(kind)(tmp, bl, br, wv, wg, wr, prm, tab, kd, work)
        weight = 1.0 if stage == 0 or stage == 3 else 2.0
        reach = dt if stage == 2 else h2
        for i in range(n):
            ksum[i] += weight * kd[i]
            tmp[i] = x[i] + reach * kd[i]
    for i in range(n):
        x[i] += dt / 6.0 * ksum[i]


@njit(cache=True, inline=into_batch_kernels)
def _advance(
    kind, j, states, t0, dt, nsteps, every, ctrl_t, ctrl_v, gusts, wind_h, wind_v, prm, tab,
    rec, status, stopped_at,
):  # fmt: skip  # pragma: no cover - compiled
    """Trajectory j of a batch, `nsteps` steps (run_batch's body)."""
    if status[j] != RUNNING:
        return
    n = states.shape[1]
    x = states[j].copy()
    kd = np.empty(n)
    ksum = np.empty(n)
    tmp = np.empty(n)
    air = np.zeros(12)  # no turbulence
    work = np.empty(WORK)
    for i in range(n):
        rec[j, 0, i] = x[i]
    # views taken once: a view made in the loop costs two atomic reference counts a step
    ct, cv, gj = ctrl_t[j], ctrl_v[j], gusts[j]
    reach = prm[PA.REACH]  # no part lies lower below C
    r_slot = 0
    for s in range(nsteps):
        t = t0 + s * dt
        step_one(kind, x, t, dt, ct, cv, gj, wind_h, wind_v, prm, tab, kd, ksum, tmp, air, work)
        code = stop_code(kind, x, prm, reach)
        if (s + 1) % every == 0 or code != RUNNING:
            r_slot = (s + 1 + every - 1) // every
            if r_slot < rec.shape[1]:
                for i in range(n):
                    rec[j, r_slot, i] = x[i]
        if code != RUNNING:
            status[j] = code
            stopped_at[j] = t + dt
            break
    for i in range(n):
        states[j, i] = x[i]


@njit(cache=True, parallel=True, error_model="numpy", fastmath=FAST)
def _run_batch(
    kind, states, t0, dt, nsteps, every, ctrl_t, ctrl_v, gusts, wind_h, wind_v, prm, tab,
    rec, status, stopped_at,
):  # fmt: skip  # pragma: no cover
    """run_batch's parallel loop, over the records' arrays (unpacked inside a parallel
    loop, a record's arrays lost their writes: `flight._run_guided`)."""
    kind = in_batch(kind)
    for j in prange(states.shape[0]):
        _advance(
            kind, j, states, t0, dt, nsteps, every, ctrl_t, ctrl_v, gusts, wind_h, wind_v, prm,
            tab, rec, status, stopped_at,
        )  # fmt: skip


@njit(cache=True)
def _arguments(states, steps, dynamics, tables, controls, air, out):  # pragma: no cover
    """The records' arrays, in the order `_run_batch` takes them."""
    return (
        dynamics.kind, states, steps.t0, steps.dt, steps.nsteps, steps.every, controls.times,
        controls.values, air.gusts, air.altitude, air.velocity, dynamics.params, tables,
        out.records, out.status, out.stopped_at,
    )  # fmt: skip


@njit(cache=True)
def run_batch(states, steps, dynamics, tables, controls, air, out):  # pragma: no cover
    """Advance every running trajectory of `states` (N × the model's state) steps.nsteps
    steps (`Steps`) of the model `dynamics` (`ModelParams`; its AeroTables `tables`) under
    its brake schedule (`Controls`) in `air` (`Air`); record every steps.every steps into
    out.records[:, 1:] (`History`; [:, 0] holds the start); stop a trajectory on the
    ground, on a non-finite state or when it tumbles. Trajectories run in parallel."""
    _run_batch(*_arguments(states, steps, dynamics, tables, controls, air, out))


#: Batches smaller than this run the serial kernels (`run_serial`, `flight.run_serial`):
#: they compile in seconds where the parallel ones take minutes, and waking the pool costs
#: more than it saves (a controller calls the kernel every control period).
PARALLEL_FROM = 4


@njit(cache=True, error_model="numpy", fastmath=FAST)
def run_serial(states, steps, dynamics, tables, controls, air, out):  # pragma: no cover
    """`run_batch` one trajectory after another, its body called rather than inlined: for a
    few trajectories, where compiling in seconds matters more than the parallel batch's
    speed (`ramair.compiled.BATCH_KERNELS`). The records unpacked here, not through
    `_arguments`: each function between costs the first run a second of compiling."""
    for j in range(states.shape[0]):
        _advance(
            dynamics.kind, j, states, steps.t0, steps.dt, steps.nsteps, steps.every,
            controls.times, controls.values, air.gusts, air.altitude, air.velocity,
            dynamics.params, tables, out.records, out.status, out.stopped_at,
        )  # fmt: skip


# numba keys its cache by this file alone; this keys it by every source of compiled code
keep_cache_current(globals())
