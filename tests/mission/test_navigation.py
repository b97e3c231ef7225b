"""GNSS navigation and the onboard wind estimator (`ramair.mission.gnc`), called from
Python on decisions a reader can check: the filter recovers a wind error and the heading
sensor's bias from fixes of known truth, holds still when the fixes say nothing (turns, the
flare, asymmetric brakes, the seconds after a turn), gates an outlier, forgets with height
as the forecast's error is modelled, and the guidance's wind never reads the true air; the
GNSS error's statistics, latency and the laser altimeter near the ground."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from ramair.dynamics.protocol import build_model
from ramair.environment import Environment
from ramair.environment.wind import WindProfile
from ramair.mission.flight import guidance_params
from ramair.mission.gnc.estimator import (
    EST_SETTLE,
    estimate_wind,
    forecast_at,
    guidance_wind,
    start_estimator,
)
from ramair.mission.gnc.glide import glide_airspeed
from ramair.mission.gnc.layout import FLARE, GP, GS, GUIDANCE_STATE, HOMING
from ramair.mission.gnc.navigation import navigate_by
from ramair.mission.settings import GuidanceSettings
from ramair.system import load_system

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
H = 3000.0  # m: where the fixes are taken
FORECAST = np.array([3.0, 4.0])  # m/s, north and east, at every height
ERROR = np.array([1.5, -1.0])  # m/s: the true wind less the forecast's


@pytest.fixture(scope="module")
def gp():
    system = load_system(EXAMPLES / "standard-300m2.toml")
    model = build_model(system, "6dof", H, environment=Environment(ground=0.0))
    v = [*FORECAST, 0.0]
    forecast = WindProfile(np.array([-100.0, 20_000.0]), np.array([v, v]))
    return guidance_params(model, GuidanceSettings(), 0.0, forecast=forecast)


def _state(gp, h=H):
    gs = np.zeros(GUIDANCE_STATE.size)
    gs[GS.PHASE] = HOMING
    start_estimator(h, gp, gs)
    return gs


def _fix(gp, gs, psi, bias=0.0, noise=0.0, h=H, rate=0.0, error=ERROR, rng=None):
    """One fix of a canopy gliding straight at heading ψ in the forecast's wind plus
    `error`; the heading sensor reads ψ + bias + noise·ξ."""
    v = glide_airspeed(gp, 0.0, h)
    vn = FORECAST[0] + error[0] + v * math.cos(psi)
    ve = FORECAST[1] + error[1] + v * math.sin(psi)
    xi = rng.standard_normal() if rng is not None else 0.0
    estimate_wind(vn, ve, h, psi + bias + noise * xi, rate, gp, gs)


def _error(gs):
    return np.array([gs[GS.EST], gs[GS.EST + 1]])


def test_the_forecast_is_the_prior(gp):
    """Before any fix the estimate is the forecast's wind, its error's σ est_sigma_wind."""
    gs = _state(gp)
    assert (gs[GS.WIND_N], gs[GS.WIND_E]) == pytest.approx(tuple(FORECAST))
    assert forecast_at(gp, 5000.0) == pytest.approx(tuple(FORECAST))
    p = gs[GS.EST_P : GS.EST_P + 9].reshape(3, 3)
    assert p[0, 0] == p[1, 1] == pytest.approx(gp[GP.EST_SIGMA_WIND] ** 2)


def test_a_wind_error_is_found_from_exact_fixes(gp):
    """Exact fixes on two headings, each flown past the settling time: the forecast's
    error (1.5, −1) m/s is recovered to 0.05 m/s, and the sensor bias stays 0."""
    gs = _state(gp)
    for k in range(600):
        _fix(gp, gs, 0.3 if (k // 150) % 2 == 0 else 1.9)
    assert _error(gs) == pytest.approx(ERROR, abs=0.05)
    assert abs(gs[GS.EST + 2]) < math.radians(0.1)
    assert gs[GS.WIND_N] == pytest.approx(FORECAST[0] + ERROR[0], abs=0.05)


def test_the_heading_bias_is_told_from_the_wind_by_turning(gp):
    """A 3° bias of the heading sensor: on one heading it cannot be told from a wind error
    across it; flown on legs 90° apart it is — bias to 0.3°, the wind to 0.2 m/s."""
    gs = _state(gp)
    bias = math.radians(3.0)
    for k in range(1200):
        _fix(gp, gs, 0.3 + (math.pi / 2) * ((k // 100) % 2), bias=bias)
    assert gs[GS.EST + 2] == pytest.approx(bias, abs=math.radians(0.3))
    assert _error(gs) == pytest.approx(ERROR, abs=0.2)


def test_heading_noise_on_a_straight_leg_does_not_drive_the_estimate_away(gp):
    """2,000 fixes on one heading with 1.5° of noise: the estimate stays within 0.3 m/s of
    the truth. (A filter that also estimated a factor on the airspeed went to no airspeed
    and all wind — it fits every noisy fix — and 16 m/s off.)"""
    gs = _state(gp)
    rng = np.random.default_rng(3)
    for _ in range(2000):
        _fix(gp, gs, 3.85, noise=math.radians(1.5), rng=rng)
    assert np.hypot(*(_error(gs) - ERROR)) < 0.3


@pytest.mark.parametrize(
    "condition", ["turning", "asymmetric brakes", "flare", "settling after a turn"]
)
def test_no_fix_is_taken_when_the_glide_table_does_not_hold(gp, condition):
    """In a turn, with the brakes uneven, in the flare, or in the settling seconds after a
    turn, the fix is not taken: the estimate and its covariance stay the prior's."""
    gs = _state(gp)
    rate = 0.0
    if condition == "turning":
        rate = math.radians(5.0)
    elif condition == "asymmetric brakes":
        gs[GS.BRAKE_R] = math.radians(10.0)
    elif condition == "flare":
        gs[GS.PHASE] = FLARE
    fixes = round(EST_SETTLE / gp[GP.GPS_PERIOD]) - 1  # just short of settled
    for _ in range(fixes if condition == "settling after a turn" else 200):
        _fix(gp, gs, 0.3, rate=rate)
    assert gs[GS.EST_UPDATES] == 0.0
    assert _error(gs) == pytest.approx((0.0, 0.0))
    if condition == "settling after a turn":
        _fix(gp, gs, 0.3)  # settled: taken
        assert gs[GS.EST_UPDATES] == 1.0


def test_an_outlier_fix_is_gated(gp):
    """A fix 30 m/s off what the filter expects (a GNSS velocity glitch) is refused."""
    gs = _state(gp)
    for _ in range(100):
        _fix(gp, gs, 0.3)
    before, updates = _error(gs), gs[GS.EST_UPDATES]
    _fix(gp, gs, 0.3, error=ERROR + np.array([30.0, 0.0]))
    assert gs[GS.EST_UPDATES] == updates
    assert _error(gs) == pytest.approx(before)


def test_the_error_is_forgotten_with_height(gp):
    """The forecast's error is a Gauss–Markov process in height: carried down one
    correlation length without a usable fix, the estimated error shrinks by 1/e and its
    variance grows back toward the prior's."""
    gs = _state(gp)
    for k in range(600):
        _fix(gp, gs, 0.3 if (k // 150) % 2 == 0 else 1.9)
    found = _error(gs)
    lower = H - gp[GP.EST_CORRELATION]
    _fix(gp, gs, 0.3, h=lower, rate=1.0)  # a turn: carried down, not taken
    assert _error(gs) == pytest.approx(found * math.exp(-1.0), rel=1e-9)
    p = gs[GS.EST_P : GS.EST_P + 9].reshape(3, 3)
    assert p[0, 0] > 0.8 * gp[GP.EST_SIGMA_WIND] ** 2 * (1 - math.exp(-2.0))
    # and the guidance's wind between fixes is the forecast plus the error carried there
    n, e = guidance_wind(lower - 500.0, np.nan, np.nan, gp, gs)
    carried = _error(gs) * math.exp(-500.0 / gp[GP.EST_CORRELATION])
    assert (n, e) == pytest.approx(tuple(FORECAST + carried), rel=1e-12)


def test_gnss_guidance_never_reads_the_true_wind(gp):
    """guidance_wind with GNSS navigation: the true wind given (NaN here) is not read; the
    oracle's returns it as it is."""
    gs = _state(gp)
    n, e = guidance_wind(H, np.nan, np.nan, gp, gs)
    assert np.isfinite(n) and np.isfinite(e)
    oracle = gp.copy()
    oracle[GP.NAVIGATION] = 0.0
    assert guidance_wind(H, 7.0, -2.0, oracle, gs) == (7.0, -2.0)


def test_the_gnss_error_is_a_gauss_markov_process_with_latency(gp):
    """Over 20,000 fixes (σ 2.1 m, 5 Hz, τ 10 s here — 400 correlation times, so that the
    sample's σ is good to some 5 %): the position error's σ is 2.1 m to 10 %, its
    correlation one fix apart exp(−0.2/10) to 0.003; a fix is the position `latency` s ago;
    below the laser altimeter's range the altitude is its own (σ 0.1 m)."""
    gp = gp.copy()
    gp[GP.GNSS_CORRELATION] = 10.0
    gs = np.zeros(GUIDANCE_STATE.size)
    nav = np.empty(7)
    period = gp[GP.GPS_PERIOD]
    errors = []
    vn = 20.0
    for k in range(20_000):
        t = k * period
        navigate_by(vn * t, 0.0, 8000.0, vn, 0.0, 5.0, 0.0, 0.0, t, gp, gs, nav)
        errors.append(gs[GS.FIX_N] - (vn * (t - gp[GP.LATENCY])))
    errors = np.array(errors)
    assert np.std(errors) == pytest.approx(gp[GP.SIGMA_POSITION], rel=0.1)
    rho = np.corrcoef(errors[:-1], errors[1:])[0, 1]
    assert rho == pytest.approx(math.exp(-period / gp[GP.GNSS_CORRELATION]), abs=3e-3)
    assert gs[GS.FIX_T] == pytest.approx(19_999 * period - gp[GP.LATENCY])
    # near the ground: the laser altimeter's height (the payload's, above the ground)
    low = gp[GP.GROUND] + gp[GP.REACH] + 50.0
    heights = []
    for k in range(200):
        t = (20_000 + k) * period
        navigate_by(0.0, 0.0, low, 0.0, 0.0, 0.0, 0.0, 0.0, t, gp, gs, nav)
        heights.append(nav[2] - low)
    assert np.std(heights) == pytest.approx(gp[GP.SIGMA_AGL], rel=0.25)
    assert abs(np.mean(heights)) < 0.05


def _kalman(x, p, vn, ve, fn, fe, heading, speed, gp):
    """One fix's update of the estimator's filter, written here with numpy's matrices from
    its docstring: v_g = F + e + V (cos(ψ_m − β), sin(ψ_m − β)), its noise along ψ and
    across it."""
    c, s = math.cos(heading - x[2]), math.sin(heading - x[2])
    h = np.array([[1.0, 0.0, speed * s], [0.0, 1.0, -speed * c]])
    y = np.array([vn - (fn + x[0] + speed * c), ve - (fe + x[1] + speed * s)])
    common = gp[GP.EST_NOISE] ** 2 + gp[GP.SIGMA_VELOCITY] ** 2
    along = common + (gp[GP.EST_SIGMA_SPEED] * speed) ** 2
    across = common + (speed * gp[GP.SIGMA_HEADING]) ** 2
    turn = np.array([[c, -s], [s, c]])
    r = turn @ np.diag([along, across]) @ turn.T
    gain = p @ h.T @ np.linalg.inv(h @ p @ h.T + r)
    return x + gain @ y, p - gain @ h @ p


def test_each_fix_is_the_kalman_update_of_its_docstring(gp):
    """Settled, three fixes on headings 30°, 75° and 120° with a wind error and a bias:
    each update of the state and covariance is the extended Kalman filter's, computed here
    with matrices (to 1e-9), the estimate the forecast plus the state."""
    gs = _state(gp)
    gs[GS.EST_STEADY] = EST_SETTLE  # settled: the next fix is taken
    bias = math.radians(2.0)
    for deg in (30.0, 75.0, 120.0):
        psi = math.radians(deg)
        x = gs[GS.EST : GS.EST + 3].copy()
        p = gs[GS.EST_P : GS.EST_P + 9].reshape(3, 3).copy()
        v = glide_airspeed(gp, 0.0, H)
        vn = FORECAST[0] + ERROR[0] + v * math.cos(psi)
        ve = FORECAST[1] + ERROR[1] + v * math.sin(psi)
        estimate_wind(vn, ve, H, psi + bias, 0.0, gp, gs)
        want_x, want_p = _kalman(x, p, vn, ve, *FORECAST, psi + bias, v, gp)
        assert gs[GS.EST : GS.EST + 3] == pytest.approx(want_x, abs=1e-9)
        assert gs[GS.EST_P : GS.EST_P + 9] == pytest.approx(want_p.ravel(), abs=1e-9)
        assert (gs[GS.WIND_N], gs[GS.WIND_E]) == pytest.approx(
            (FORECAST[0] + want_x[0], FORECAST[1] + want_x[1]), abs=1e-9
        )


def test_fixes_with_the_brakes_held_on_are_taken(gp):
    """Brakes held even at a fifth of the glide table's range are a steady glide: the fixes
    are taken (the airspeed is the table's at that brake), and the error found."""
    gs = _state(gp)
    brake = 0.2 * gp[GP.GLIDE_BRAKE]
    gs[GS.BRAKE_L] = gs[GS.BRAKE_R] = gs[GS.EST_BRAKE] = brake
    for k in range(600):
        psi = 0.3 if (k // 150) % 2 == 0 else 1.9
        v = glide_airspeed(gp, brake, H)
        vn = FORECAST[0] + ERROR[0] + v * math.cos(psi)
        ve = FORECAST[1] + ERROR[1] + v * math.sin(psi)
        estimate_wind(vn, ve, H, psi, 0.0, gp, gs)
    assert gs[GS.EST_UPDATES] > 500
    assert _error(gs) == pytest.approx(ERROR, abs=0.05)


def test_the_forecast_table_is_interpolated_and_held_beyond_its_ends(gp):
    """A forecast rising linearly with height (the table every FORECAST_STEP m): read
    between its points exactly, held at its top beyond the table and at its bottom below
    the ground; with no table at all (no forecast), calm."""
    from ramair.mission.gnc.layout import FORECAST_POINTS

    table = gp.copy()
    step = table[GP.FORECAST_STEP]
    heights = step * np.arange(FORECAST_POINTS)
    table[GP.FORECAST_N : GP.FORECAST_N + FORECAST_POINTS] = 0.001 * heights
    table[GP.FORECAST_E : GP.FORECAST_E + FORECAST_POINTS] = -0.002 * heights
    for h in (35.0, 1234.5, heights[-2] + 0.25 * step):
        assert forecast_at(table, table[GP.GROUND] + h) == pytest.approx((0.001 * h, -0.002 * h))
    top = heights[-1]
    assert forecast_at(table, table[GP.GROUND] + top + 500.0) == pytest.approx(
        (0.001 * top, -0.002 * top)
    )
    assert forecast_at(table, table[GP.GROUND] - 50.0) == pytest.approx((0.0, 0.0))
    table[GP.FORECAST_STEP] = 0.0
    assert forecast_at(table, 3000.0) == (0.0, 0.0)


def test_a_restarted_estimator_is_its_prior_whatever_it_held(gp):
    """start_estimator over a state full of an old drop's numbers: the state zero, the
    covariance exactly the prior's diagonal, no updates."""
    gs = np.full(GUIDANCE_STATE.size, 7.0)
    start_estimator(H, gp, gs)
    p = gs[GS.EST_P : GS.EST_P + 9].reshape(3, 3)
    prior = np.diag([gp[GP.EST_SIGMA_WIND] ** 2] * 2 + [max(gp[GP.HEADING_BIAS], 1e-4) ** 2])
    assert np.array_equal(p, prior)
    assert np.array_equal(gs[GS.EST : GS.EST + 3], np.zeros(3))
    assert gs[GS.EST_UPDATES] == 0.0 and gs[GS.EST_H] == H


def test_the_bias_is_not_forgotten_with_height(gp):
    """Carried down 800 m without a fix, the wind error decays as the forecast's error
    decorrelates (its variance back toward the prior's as a Gauss–Markov process in
    height), but the heading sensor's bias — the sensor's, not the air's — and its
    variance stay."""
    gs = _state(gp)
    gs[GS.EST], gs[GS.EST + 1], gs[GS.EST + 2] = 1.0, -1.0, 0.03
    gs[GS.EST_P + 8] = 0.01
    gs[GS.EST_P] = 0.5  # a wind error's variance already shrunk by fixes
    estimate_wind(0.0, 0.0, H - 800.0, 0.0, math.radians(10.0), gp, gs)  # turning: no fix
    rho = math.exp(-800.0 / gp[GP.EST_CORRELATION])
    assert (gs[GS.EST], gs[GS.EST + 1]) == pytest.approx((rho, -rho))
    # the Gauss–Markov process in height: ρ² of the old variance, and the prior's rest
    sigma2 = gp[GP.EST_SIGMA_WIND] ** 2
    assert gs[GS.EST_P] == pytest.approx(rho**2 * 0.5 + sigma2 * (1.0 - rho**2), rel=1e-12)
    assert gs[GS.EST + 2] == 0.03
    assert gs[GS.EST_P + 8] == 0.01
