"""The turn-rate loop and the actuators (`ramair.mission.gnc.control`), called from Python
on numbers a reader can work out by hand: the rate limit, the feedforward scheduled by the
true airspeed, the anti-windup's edges, the actuators' lag, line speed and full brakes.
(They pass with NUMBA_DISABLE_JIT=1 too: the same functions, uncompiled.)"""

from __future__ import annotations

import math

import numpy as np
import pytest

from ramair.mission.gnc.control import SPIRAL_MARGIN, actuate, fly_rate, rate_limit
from ramair.mission.gnc.glide import air_ratio
from ramair.mission.gnc.layout import (
    AIR_POINTS,
    GP,
    GS,
    GUIDANCE_PARAMS,
    GUIDANCE_STATE,
    NAV_SIZE,
)


def _gp(lag: float = 0.0, brake_rate: float = 100.0) -> np.ndarray:
    """Round numbers: a 0.6 rad/s rate cap, u·r = 4 m/s², gains 1, 1, 0.5, the actuators
    as asked, full brakes 1.5 rad, and a true airspeed 20 % above the ground's at 3 km."""
    gp = GUIDANCE_PARAMS.zeros()
    gp[GP.MAX_RATE], gp[GP.SPIRAL_ACCEL] = 0.6, 4.0
    gp[GP.RATE_GAIN], gp[GP.KP], gp[GP.KI] = 1.0, 1.0, 0.5
    gp[GP.MAX_ASYM], gp[GP.BRAKE_MAX] = 0.8, 1.5
    gp[GP.LAG], gp[GP.BRAKE_RATE] = lag, brake_rate
    gp[GP.AIR_RATIO : GP.AIR_RATIO + AIR_POINTS] = 1.0 + 0.2 * np.minimum(
        np.arange(AIR_POINTS) / 3.0, 1.0
    )
    return gp


def _nav(altitude: float = 0.0, rate: float = 0.0) -> np.ndarray:
    nav = np.zeros(NAV_SIZE)
    nav[2], nav[6] = altitude, rate
    return nav


def test_the_rate_limit_is_the_cap_or_inside_the_spiral_boundary():
    """min(max_rate, 0.85 u·r / u), the airspeed floored at 1 m/s (a canopy hovering in a
    head wind as strong as it is still has a boundary)."""
    gp = _gp()
    assert rate_limit(gp, 20.0) == pytest.approx(SPIRAL_MARGIN * 4.0 / 20.0)
    assert rate_limit(gp, 5.0) == pytest.approx(0.6)  # the cap: 0.68 > 0.6
    gp[GP.MAX_RATE] = 10.0
    assert rate_limit(gp, 1.5) == pytest.approx(SPIRAL_MARGIN * 4.0 / 1.5)
    assert rate_limit(gp, 0.2) == pytest.approx(SPIRAL_MARGIN * 4.0 / 1.0)


def test_the_feedforward_is_scheduled_by_the_true_airspeed():
    """At one deflection the turn's rate goes as the true airspeed: at 3 km, 20 % faster
    here, the same rate asks a deflection 1/1.2 of the ground's (no lag, no line limit,
    no error, no integral)."""
    gp = _gp()
    low, high = np.zeros(GUIDANCE_STATE.size), np.zeros(GUIDANCE_STATE.size)
    fly_rate(_nav(0.0, 0.1), 0.2, 0.1, 20.0, 0.0, gp, low)
    fly_rate(_nav(gp[GP.GROUND] + 3000.0, 0.1), 0.2, 0.1, 20.0, 0.0, gp, high)
    assert air_ratio(gp, 3000.0) == pytest.approx(1.2)
    assert low[GS.BRAKE_R] == pytest.approx(0.1)
    assert high[GS.BRAKE_R] == pytest.approx(0.1 / 1.2)
    assert low[GS.BRAKE_L] == high[GS.BRAKE_L] == 0.0


def test_the_integral_is_held_at_the_limit_exactly_and_when_it_is_empty():
    """A rate asked at the limit exactly is saturated: an integral of the error's sign is
    held, and so is an empty one (nothing to unwind); below the limit it integrates."""
    gp = _gp()
    limit = rate_limit(gp, 20.0)
    gs = np.zeros(GUIDANCE_STATE.size)
    gs[GS.INTEGRAL] = 0.05
    fly_rate(_nav(rate=0.0), 0.2, limit, 20.0, 0.0, gp, gs)
    assert gs[GS.INTEGRAL] == 0.05
    gs[GS.INTEGRAL] = 0.0
    fly_rate(_nav(rate=0.0), 0.2, limit, 20.0, 0.0, gp, gs)
    assert gs[GS.INTEGRAL] == 0.0
    fly_rate(_nav(rate=0.0), 0.2, 0.5 * limit, 20.0, 0.0, gp, gs)
    assert gs[GS.INTEGRAL] == pytest.approx(0.5 * 0.5 * limit * 0.2)


def test_the_actuators_lag_and_their_line_speed():
    """Toward a deflection d the line moves d (1 − e^{−dt/τ}) in a period of a lag τ, all
    of d without one, and never faster than the line speed; the other side stays."""
    gs = np.zeros(GUIDANCE_STATE.size)
    actuate(0.2, 0.3, 0.0, _gp(lag=0.5), gs)
    assert gs[GS.BRAKE_R] == pytest.approx(0.3 * (1.0 - math.exp(-0.2 / 0.5)), rel=1e-12)
    assert gs[GS.BRAKE_L] == 0.0
    gs = np.zeros(GUIDANCE_STATE.size)
    actuate(0.2, -0.3, 0.1, _gp(lag=0.0), gs)
    assert (gs[GS.BRAKE_L], gs[GS.BRAKE_R]) == pytest.approx((0.4, 0.1), rel=1e-12)
    gs = np.zeros(GUIDANCE_STATE.size)
    actuate(0.2, 0.3, 0.0, _gp(lag=0.0, brake_rate=0.5), gs)
    assert gs[GS.BRAKE_R] == pytest.approx(0.1)  # 0.5 rad/s × 0.2 s
    gs[GS.BRAKE_R] = 0.3
    actuate(0.2, 0.0, 0.0, _gp(lag=0.0, brake_rate=0.5), gs)
    assert gs[GS.BRAKE_R] == pytest.approx(0.2)  # let go, at the line speed too


def test_no_brake_is_pulled_beyond_full_brakes():
    """The flare's full brakes and a turn on top: each side at most full brakes."""
    gs = np.zeros(GUIDANCE_STATE.size)
    actuate(0.2, 0.5, 1.4, _gp(lag=0.0), gs)
    assert (gs[GS.BRAKE_L], gs[GS.BRAKE_R]) == pytest.approx((1.4, 1.5))
