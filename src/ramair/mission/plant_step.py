"""What a plant does within the one per-drop driver of guided flight (`flight._fly_one`).

The driver flies every plant alike — start the drop, then each step: sense (every control
period: the navigation's inputs), the shared control period (`closed_loop.control_period`)
and its brakes, advance the plant one step, stop it, record it, and on stopping its
touchdown within the last step. The plant's part of each is one of the functions here,
chosen when the kernel compiles by the type of the plant's kind (`@overload`s): the
dynamics models' (`ramair.dynamics.kinds`: the 6-DOF, the 9-DOF) in `ramair.mission.flight`,
the reduced-order glider's in `ramair.mission.reduced`. A new plant registers its kind's
overloads of these five; a kind that has none fails to compile.

The driver's scratch, the same for every plant: kd, ksum, tmp (one state each), air (12)
and work (`two_body.WORK`); the turbulence's state tz and its gust g (3, zero unless
turbulence flies); cv (1 × 2): the brakes (left, right; rad) the last control period set,
held through the period (ct: when).
"""

from __future__ import annotations


def start_drop(kind, x, dt, gp, gs, prm, kd, air, tz, scale, seed, gusts, wind_h, wind_v):
    """Start drop x: its guidance state `gs` at release, the plant's own scratch, and its
    turbulence (`scale` > 0) from `seed`."""
    raise NotImplementedError("compiled only: called from the kernels")


def sense(kind, control, x, t, dt, gusts, wind_h, wind_v, wv, wg, wr, prm, tables, gp, gs, cv,
          air, tz, g, scale, turb_h, turb_p):  # fmt: skip
    """The navigation's inputs at step time t (s), read when `control` (a control period
    starts here): (north, east, altitude MSL, ground velocity N, E, D, heading, heading
    rate, horizontal airspeed), and the true wind into wv. A plant whose step needs its
    rates at t (the reduced glider) works them out here every step, `cv`'s brakes held."""
    raise NotImplementedError("compiled only: called from the kernels")


def advance(kind, x, t, dt, ct, cv, gusts, wind_h, wind_v, prm, tables, kd, ksum, tmp, air,
            work, tz, g, scale, turb_h, turb_p):  # fmt: skip
    """Advance state x one step of dt (s) from t under the brakes cv."""
    raise NotImplementedError("compiled only: called from the kernels")


def stop(kind, x, prm, gp):
    """`stepping.RUNNING`, or why the drop at x stops (`stepping.GROUND`, …)."""
    raise NotImplementedError("compiled only: called from the kernels")


def touchdown(kind, code, prev, x, dt, prm, gp, air, landing):
    """Write the drop's stop (`code`) between states prev and x into `landing` (the plant's
    own record of it) and return the fraction of the last step it came at."""
    raise NotImplementedError("compiled only: called from the kernels")
