"""`homing`: the reference's baseline (§1; Li & Lin's non-proportional homing) — outside a
dead band about the course to the target, a fixed asymmetric deflection toward it, inside
it none; no energy management, no final leg; the flare at the flare height."""

from __future__ import annotations

import numpy as np
from numba import njit

from ramair.compiled import keep_cache_current
from ramair.layout import Layout, Slot
from ramair.mission.gnc.control import actuate, rate_limit
from ramair.mission.gnc.glide import air_ratio, wrap
from ramair.mission.gnc.laws import GuidanceLaw
from ramair.mission.gnc.layout import FLARE, GP, GS

PARAMS = Layout(
    "homing law params",
    (Slot("dead_band", "rad", "course error under which no turn is asked"),),
)
HP = PARAMS.index


def parameters(settings, context) -> np.ndarray:
    """The dead band, `[guidance] dead_band_deg`."""
    lp = PARAMS.zeros()
    lp[HP.DEAD_BAND] = settings.dead_band
    return lp


@njit(cache=True)
def steer(nav, dt_control, wind_n, wind_e, lp, gp, gs):  # pragma: no cover - compiled
    """Outside the dead band, the deflection the feedforward gives for the largest rate
    asked inside the spiral boundary, toward the target — no rate loop; the flare's
    brakes at the flare height."""
    phase = int(gs[GS.PHASE])
    if nav[2] - gp[GP.GROUND] - gp[GP.REACH] <= gp[GP.FLARE_HEIGHT]:
        phase = FLARE
    course = np.arctan2(nav[4], nav[3])
    airspeed = np.hypot(nav[3] - wind_n, nav[4] - wind_e)  # §8.3's boundary is in the air
    target_course = np.arctan2(-nav[1], -nav[0])
    gs[GS.COURSE_CMD] = target_course
    error = wrap(target_course - course)
    limit = rate_limit(gp, airspeed)
    rate = 0.0 if abs(error) < lp[HP.DEAD_BAND] else np.sign(error) * limit
    gs[GS.RATE_CMD] = rate
    gain = gp[GP.RATE_GAIN] / air_ratio(gp, nav[2])
    asym = min(max(gain * rate, -gp[GP.MAX_ASYM]), gp[GP.MAX_ASYM])
    actuate(dt_control, asym, gp[GP.FLARE_BRAKE] if phase == FLARE else 0.0, gp, gs)
    gs[GS.PHASE] = phase


def _entry(nav, dt_control, wind_n, wind_e, lp, gp, gs):  # pragma: no cover - compiled
    steer(nav, dt_control, wind_n, wind_e, lp, gp, gs)


LAW = GuidanceLaw(
    "homing",
    "to the target, a fixed deflection outside a dead band (§1's baseline)",
    PARAMS,
    parameters,
    steer,
    _entry,
)

keep_cache_current(globals())
