"""The turn-rate loop and the actuators every guidance law steers through: a turn rate asked,
within the spiral boundary, flown by asymmetric deflection (feedforward and PI), and the
brake lines moved through the actuators' lag and line-speed limit."""

from __future__ import annotations

import numpy as np
from numba import njit

from ramair.compiled import keep_cache_current
from ramair.mission.gnc.glide import air_ratio
from ramair.mission.gnc.layout import GP, GS

#: The turn rate asked stays this fraction inside the spiral boundary: the rate flown
#: overshoots the rate asked by some 5 % in the S-turns' reversals.
SPIRAL_MARGIN = 0.85


@njit(cache=True, inline="always")
def rate_limit(gp, airspeed):  # pragma: no cover - compiled
    """The largest turn rate asked (rad/s): max_rate, and SPIRAL_MARGIN inside §8.3's
    spiral boundary u·r at the airspeed (m/s)."""
    return min(gp[GP.MAX_RATE], SPIRAL_MARGIN * gp[GP.SPIRAL_ACCEL] / max(airspeed, 1.0))


@njit(cache=True)
def fly_rate(nav, dt_control, rate, airspeed, sym, gp, gs):  # pragma: no cover
    """The turn rate asked (rad/s), within max_rate and the spiral boundary (at `airspeed`,
    m/s), flown by asymmetric deflection — the feedforward of the rate, PI on its error —
    on top of the symmetric deflection `sym` (rad). At one deflection the turn's radius
    holds and its rate goes as the true airspeed, so the deflection per rate is scheduled
    by 1/AIR_RATIO: at 3,400 m, 17 % faster than near the ground, the feedforward tuned
    there turned the standard system 25 % past the rate asked, beyond the spiral boundary."""
    limit = rate_limit(gp, airspeed)
    saturated = abs(rate) >= limit
    rate = min(max(rate, -limit), limit)
    gs[GS.RATE_CMD] = rate
    # control: feedforward of the rate asked, PI on its error; + pulls the right side. The
    # integral is held while the rate asked is at its limit, unless it unwinds: a large
    # canopy's turn builds up over some 9 s, and the integral wound up meanwhile carried
    # the standard system's S-turn reversals 20 % past the spiral boundary for 10–15 s
    # (116 of 1,000 drops over the sounding, 2 with it held). Unwinding is judged by the
    # integral's own sign, not the rate asked's: judged by the rate, an integral wound the
    # other way before a saturated reversal was frozen there, and held the canopy straight
    # downwind (92 of 1,000 GPS-navigated drops 5–13 km off)
    err = rate - nav[6]
    if not saturated or err * gs[GS.INTEGRAL] < 0.0:
        gs[GS.INTEGRAL] += gp[GP.KI] * err * dt_control
    cap = gp[GP.MAX_ASYM]
    gs[GS.INTEGRAL] = min(max(gs[GS.INTEGRAL], -cap), cap)
    gain = gp[GP.RATE_GAIN] / air_ratio(gp, nav[2])
    asym = gain * (rate + gp[GP.KP] * err) + gain * gs[GS.INTEGRAL]
    asym = min(max(asym, -cap), cap)
    actuate(dt_control, asym, sym, gp, gs)


@njit(cache=True, inline="always")
def actuate(dt_control, asym, sym, gp, gs):  # pragma: no cover - compiled
    """Move the brake lines toward the asymmetric deflection `asym` (rad, + pulls the right
    side) on top of the symmetric `sym` (rad), through the actuators' first-order lag and
    line-speed limit, never beyond full brakes."""
    top = gp[GP.BRAKE_MAX]
    want_l = min(sym + (-asym if asym < 0.0 else 0.0), top)
    want_r = min(sym + (asym if asym > 0.0 else 0.0), top)
    blend = 1.0 - np.exp(-dt_control / gp[GP.LAG]) if gp[GP.LAG] > 0.0 else 1.0
    step = gp[GP.BRAKE_RATE] * dt_control
    for k in range(2):
        slot = GS.BRAKE_L if k == 0 else GS.BRAKE_R
        want = want_l if k == 0 else want_r
        move = blend * (want - gs[slot])
        gs[slot] += min(max(move, -step), step)


keep_cache_current(globals())
