"""The closed loop's control period, one for every plant: what the flight kernels of the
6-DOF and 9-DOF (`ramair.mission.flight`) and of the reduced plant
(`ramair.mission.reduced`) do once a control period, given the plant's true state as
position, velocity, heading and turn rate — §8.3's spiral-boundary bookkeeping, the
navigation solution, the wind the guidance flies by, and the law (a compiled guidance
law of `ramair.mission.gnc.laws`) setting the brakes. A plant's kernel steps its own
dynamics between control periods and lands its drops; this is the part they share.
"""

from __future__ import annotations

from collections import namedtuple

from numba import njit

from ramair.compiled import keep_cache_current
from ramair.mission.gnc.estimator import guidance_wind
from ramair.mission.gnc.layout import GP
from ramair.mission.gnc.navigation import navigate_by

# The records the flight kernels take, so that no two arrays of one type can be swapped by
# position: each field names what it holds (N drops a batch).
#: The steps: dt (s), nsteps in all, the steps of a control period, the steps between records.
Steps = namedtuple("Steps", "dt nsteps period every")
#: Each drop's air: gusts (N × G × 7), its wind profile's altitudes (N × K, m MSL) and
#: velocities (N × K × 3, m/s NED).
Winds = namedtuple("Winds", "gusts altitude velocity")
#: Each drop's guidance: the shared parameters (N × GUIDANCE_PARAMS), the law's own
#: (N × its Layout), the guidance state (N × GUIDANCE_STATE, written) and the brakes each
#: drop starts with (N × 2, left and right, rad; held by one that flies no guidance).
Guidance = namedtuple("Guidance", "params law_params state brakes")
#: The Dryden table (altitudes, m MSL; TURBULENCE_COLUMNS by altitude) and each drop's
#: intensity factor (0: none) and noise seed.
Turbulence = namedtuple("Turbulence", "altitude table scale seed")


@njit(cache=True)
def control_period(
    law, guided, j, t, period, n, e, h, vn, ve, vd, psi, rate, airspeed, wind_n, wind_e,
    gp, lp, gs, nav, spiral, beyond,
):  # fmt: skip  # pragma: no cover - compiled
    """One control period of drop j at time t (s), `period` s long: its true position (m
    from the target; altitude h, m MSL), ground velocity (m/s, NED), heading ψ (rad), heading
    rate (rad/s), horizontal airspeed (m/s) and the true wind at it (m/s; read by the
    oracle's navigation alone). Counts the time past §8.3's spiral boundary u·r into
    spiral[j] (in all, and the longest spell); with guidance (`guided`), navigates, takes
    the guidance's wind and calls the law, which sets the brakes in gs. Returns the present
    spell past the boundary (s), `beyond` carried on or ended."""
    if abs(rate) * airspeed > gp[GP.SPIRAL_ACCEL]:
        beyond += period
        spiral[j, 0] += period
        spiral[j, 1] = max(spiral[j, 1], beyond)
    else:
        beyond = 0.0
    if guided:
        navigate_by(n, e, h, vn, ve, vd, psi, rate, t, gp, gs, nav)
        wn, we = guidance_wind(nav[2], wind_n, wind_e, gp, gs)
        law(nav, period, wn, we, lp, gp, gs)
    return beyond


keep_cache_current(globals())
