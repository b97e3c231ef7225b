"""`course`: a straight glide along a fixed ground course (`[guidance] course_deg`), held by
the turn-rate loop against the wind the guidance estimates; the flare at the flare height.
No target: a test flight's straight legs, a drop whose guidance is to hold a line."""

from __future__ import annotations

import numpy as np
from numba import njit

from ramair.compiled import keep_cache_current
from ramair.errors import InputError
from ramair.layout import Layout, Slot
from ramair.mission.gnc.control import fly_rate
from ramair.mission.gnc.glide import wrap
from ramair.mission.gnc.laws import GuidanceLaw, LawSetting
from ramair.mission.gnc.layout import FLARE, GP, GS, HOMING

PARAMS = Layout(
    "course law params",
    (
        Slot("course", "rad", "the ground course held (from north, clockwise)"),
        Slot("course_gain", "1/s", "turn rate asked per course error"),
        Slot("dead_band", "rad", "course error under which no turn is asked"),
    ),
)
CP = PARAMS.index


def parameters(settings, context) -> np.ndarray:
    """The course (`[guidance] course_deg`, which this law needs), and the course gain
    and dead band of `[guidance]`."""
    course = settings.law_setting("course")
    if course is None:
        raise InputError("guidance.course_deg", None, 'the law "course" needs it: 0 to 360 deg')
    lp = PARAMS.zeros()
    lp[CP.COURSE] = course
    lp[CP.COURSE_GAIN], lp[CP.DEAD_BAND] = settings.course_gain, settings.dead_band
    return lp


@njit(cache=True)
def steer(nav, dt_control, wind_n, wind_e, lp, gp, gs):  # pragma: no cover - compiled
    """The turn rate asked: the course error (to the course held) times the course gain,
    none inside the dead band, flown by the rate loop; at the flare height the flare's
    brakes, no turn."""
    height = nav[2] - gp[GP.GROUND] - gp[GP.REACH]  # of the payload
    phase = FLARE if height <= gp[GP.FLARE_HEIGHT] or gs[GS.PHASE] == FLARE else HOMING
    gs[GS.COURSE_CMD] = lp[CP.COURSE]
    error = wrap(lp[CP.COURSE] - np.arctan2(nav[4], nav[3]))
    rate = 0.0 if abs(error) < lp[CP.DEAD_BAND] or phase == FLARE else lp[CP.COURSE_GAIN] * error
    airspeed = np.hypot(nav[3] - wind_n, nav[4] - wind_e)  # §8.3's boundary is in the air
    sym = gp[GP.FLARE_BRAKE] if phase == FLARE else 0.0
    fly_rate(nav, dt_control, rate, airspeed, sym, gp, gs)
    gs[GS.PHASE] = phase


def _entry(nav, dt_control, wind_n, wind_e, lp, gp, gs):  # pragma: no cover - compiled
    steer(nav, dt_control, wind_n, wind_e, lp, gp, gs)


LAW = GuidanceLaw(
    "course", "a straight glide along a fixed ground course, the flare", PARAMS, parameters,
    steer, _entry, settings=(LawSetting("course", "course_deg", 0.0, 360.0, "deg"),),
)  # fmt: skip

keep_cache_current(globals())
