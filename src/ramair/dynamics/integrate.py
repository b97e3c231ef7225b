"""Batched fixed-step integration: N trajectories of any dynamics model advance together
(state arrays N × the model's state size: 12 for the 6-DOF, 18 for the 9-DOF).

Classical fourth-order Runge–Kutta with a fixed step: the motions of interest have periods
of seconds (phugoid, pendulum, Dutch roll) and the fastest, the roll subsidence, decays over
tenths of a second, so a step of 0.02 s resolves all of them with RK4's error of O(dt⁴) —
halving the step changes a flare's minimum rate of descent by far less than 0.5 % (tested);
and a fixed step keeps N trajectories in lock-step, which is what lets a controller read all
their states at once and lets the loop run compiled and in parallel over trajectories.

Controls are piecewise-linear brake histories per trajectory (breakpoint tables); a
controller that reads the states is served by advancing in chunks and rewriting the tables
between chunks (see `simulate`). The wind is a steady profile against altitude plus gusts.
Each trajectory stops, keeping its history, when its payload reaches the ground, its state
stops being finite, or it tumbles (|Θ| or |φ| beyond 80°, or the 9-DOF's |θ_r|), with a status
code saying which.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ramair.dynamics.eom import S6
from ramair.dynamics.inputs import ControlSchedule
from ramair.dynamics.protocol import Dynamics
from ramair.dynamics.stepping import (
    GROUND,
    NOT_FINITE,
    PARALLEL_FROM,
    RUNNING,
    TUMBLING,
    Air,
    Controls,
    History,
    ModelParams,
    Steps,
    run_batch,
    run_serial,
)
from ramair.environment.wind import Gust, WindProfile, gust_table
from ramair.errors import InputError

STATUS_TEXT = {
    RUNNING: "ran to the end",
    GROUND: "payload reached the ground",
    NOT_FINITE: "the state stopped being finite (the simulation diverged)",
    TUMBLING: "the system tumbled: pitch or roll attitude beyond 80°, or the payload swung "
    "beyond 80° to the canopy",
}


@dataclass(frozen=True)
class TimeHistory:
    """Recorded states of N trajectories: t (n,), states (N, n, the model's state size);
    status per trajectory
    with the time it stopped (NaN if it ran to the end); the brakes and the air velocity at
    the canopy (NED, m/s) at each record."""

    t: np.ndarray
    states: np.ndarray
    brakes: np.ndarray  # (N, n, 2) rad
    status: np.ndarray
    stopped_at: np.ndarray
    model: Dynamics
    wind: np.ndarray  # (N, n, 3) m/s NED

    @property
    def valid(self) -> np.ndarray:
        """(N, n) mask of the records each trajectory actually reached."""
        end = np.where(np.isnan(self.stopped_at), np.inf, self.stopped_at)
        return self.t[None, :] <= end[:, None] + 1e-9

    def reason(self, k: int = 0) -> str:
        return STATUS_TEXT[int(self.status[k])]


def _controls(controls, n) -> tuple[np.ndarray, np.ndarray]:
    if isinstance(controls, ControlSchedule):
        controls = [controls] * n
    if len(controls) != n:
        raise InputError(
            "controls", len(controls), f"give one schedule or one per trajectory ({n})"
        )
    tables = [c.breakpoints() for c in controls]
    k = max(t.size for t, _ in tables)
    times = np.empty((n, k))
    values = np.empty((n, k, 2))
    for j, (t, v) in enumerate(tables):
        pad = k - t.size
        times[j] = np.concatenate([t, t[-1] + 1e-9 * np.arange(1, pad + 1)])
        values[j] = np.vstack([v, np.repeat(v[-1:], pad, axis=0)])
    return times, values


def _gusts(gusts, n) -> np.ndarray:
    if gusts is None or (len(gusts) > 0 and isinstance(gusts[0], Gust)) or len(gusts) == 0:
        table = gust_table(list(gusts or ()))
        return np.repeat(table[None], n, axis=0)
    rows = [gust_table(list(g)) for g in gusts]
    k = max(r.shape[0] for r in rows)
    out = np.zeros((n, k, 7))
    for j, r in enumerate(rows):
        out[j, : r.shape[0]] = r
        out[j, r.shape[0] :, 2] = 1.0  # empty rows: zero velocity, positive duration
    return out


def simulate(
    model: Dynamics,
    initial: np.ndarray,
    duration: float,
    dt: float = 0.02,
    controls: ControlSchedule | list[ControlSchedule] | None = None,
    gusts: list[Gust] | list[list[Gust]] | None = None,
    wind: WindProfile | None = None,
    record_every: int = 5,
    controller: Callable[[float, np.ndarray], np.ndarray] | None = None,
    control_period: float = 0.2,
    parallel: bool | None = None,
) -> TimeHistory:
    """Integrate N trajectories of `model` (the 6-DOF or the 9-DOF) from `initial` (N × the
    model's state size, or one state) for `duration` s at step `dt` s.

    controls: one brake schedule for all, or one per trajectory; or `controller(t, states)`
    returning (N, 2) left/right deflections (rad), called every `control_period` s with the
    current states (the brakes then hold until the next call). gusts: for all, or one list
    per trajectory. wind: steady profile (default calm). record_every: steps between records.
    parallel: run the parallel batch kernel (True: its body inlined, a trajectory about 2.5×
    as fast, but it compiles for a minute or two on its first use) or the serial one (False:
    it compiles in seconds); default: parallel from PARALLEL_FROM trajectories. The two
    agree to rounding; the parallel kernel flies each trajectory alike whatever the batch.
    """
    x = np.array(initial, dtype=float, ndmin=2)
    size = model.state_layout.size
    if x.shape[1] != size:
        raise InputError("initial", x.shape, f"must be N × {size} states of the {model.name}")
    if not dt > 0:
        raise InputError("dt", dt, "must be > 0 s")
    if not duration > 0:
        raise InputError("duration", duration, "must be > 0 s")
    if record_every < 1:
        raise InputError("record_every", record_every, "must be a whole number >= 1")
    n = x.shape[0]
    nsteps = round(duration / dt)
    wind = wind or WindProfile.calm()
    wind_h = np.asarray(wind.altitude, dtype=float)
    wind_v = np.ascontiguousarray(wind.velocity, dtype=float)
    gust_rows = _gusts(gusts, n)
    batch = n >= PARALLEL_FROM if parallel is None else bool(parallel)
    status = np.zeros(n, dtype=np.int64)
    stopped = np.full(n, np.nan)

    def advance(t0, steps, ctrl_t, ctrl_v, nrec):
        """Run the compiled batch `steps` steps from t0; returns its records (n, nrec, size)."""
        rec = np.full((n, nrec, size), np.nan)
        (run_batch if batch else run_serial)(
            x,
            Steps(t0, dt, steps, record_every),
            ModelParams(model.kind, model.params),
            model.tables,
            Controls(ctrl_t, ctrl_v),
            Air(gust_rows, wind_h, wind_v),
            History(rec, status, stopped),
        )
        return rec

    if controller is None:
        ctrl_t, ctrl_v = _controls(controls or ControlSchedule(), n)
        nrec = nsteps // record_every + 1
        rec = advance(0.0, nsteps, ctrl_t, ctrl_v, nrec)
        t = np.arange(nrec) * dt * record_every
        brakes = np.stack(
            [
                np.stack([np.interp(t, ctrl_t[j], ctrl_v[j, :, s]) for s in (0, 1)], axis=-1)
                for j in range(n)
            ]
        )
    else:
        chunk = max(1, round(control_period / dt))
        if chunk % record_every:
            raise InputError(
                "control_period",
                control_period,
                "must be a whole number of records (record_every × dt)",
            )
        per = chunk // record_every
        nchunks = int(np.ceil(nsteps / chunk))
        recs, brk = [x[:, None, :].copy()], []
        for k in range(nchunks):
            t0 = k * chunk * dt
            steps = min(chunk, nsteps - k * chunk)
            cmd = np.asarray(controller(t0, x.copy()), dtype=float).reshape(n, 2)
            rec = advance(t0, steps, np.zeros((n, 1)) + t0, cmd[:, None, :].copy(), per + 1)
            nr = steps // record_every
            recs.append(rec[:, 1 : nr + 1])
            brk.append(np.repeat(cmd[:, None, :], nr, axis=1))
        rec = np.concatenate(recs, axis=1)
        t = np.arange(rec.shape[1]) * dt * record_every
        brakes = np.concatenate([brk[0][:, :1], *brk], axis=1) if brk else np.zeros((n, 1, 2))
    # after a stop, hold the last recorded state so arrays stay rectangular
    for j in range(n):
        row = rec[j]
        good = np.flatnonzero(np.all(np.isfinite(row), axis=1))
        if good.size and good[-1] < row.shape[0] - 1:
            row[good[-1] + 1 :] = row[good[-1]]
    air = wind.at(-rec[:, :, S6.Z])
    for j in range(n):
        for g in _gust_list(gusts, j):
            air[j] += g.at(t)
    return TimeHistory(
        t=t, states=rec, brakes=brakes, status=status, stopped_at=stopped, model=model, wind=air
    )


def _gust_list(gusts, j: int) -> list[Gust]:
    """The gusts that apply to trajectory `j` (one list for all, or one per trajectory)."""
    if not gusts:
        return []
    if isinstance(gusts[0], Gust):
        return list(gusts)
    return list(gusts[j])
