"""§9.3 opening loads: the force-coefficient and added-mass methods, reefing, the examples.

Reference values beside ramair's; where the text gives no number (Figs 56–57 are lost) the
tests check the analytic limits and the physics trends the issue names.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from ramair.environment.atmosphere import density
from ramair.inflation import (
    Deployment,
    Reefing,
    inflate,
    inflation_sweep,
    load_reefing,
)
from ramair.system import G0, load_system
from tests.conftest import EXAMPLES

LBF = 4.4482216152605  # N
MC4 = EXAMPLES / "mc4-370ft2.toml"
ARS = EXAMPLES / "ars-334m2.toml"
ARS_REEFING = EXAMPLES / "inflation" / "ars-drop-test-10.toml"
#: Deployment assumed for ARS drop test 10 (examples/inflation/ars-drop-test-10.toml).
ARS_DEPLOYMENT = Deployment(78.0, 3000.0, 0.0)


def q_s0(system, deployment):
    return 0.5 * density(deployment.altitude) * deployment.speed**2 * system.canopy.area


def momentum_balance(opening):
    """∫(F − m g cos θ) dt from the recorded history, and the momentum lost m(Vs − V)."""
    h = opening.history
    theta = math.pi / 2 - h.angle  # Fig 55's θ, from the vertical
    impulse = np.trapezoid(h.force - opening.mass * G0 * np.cos(theta), h.t)
    return impulse, opening.mass * (h.speed[0] - h.speed[-1])


def test_infinite_mass_limit_cf_peak_is_one_and_a_half_q_s0():
    # §9.3: CF = 1.5 (t/ti)³ up to ti: with the speed held, the peak is 1.5·q·S0 at ti.
    system = load_system(MC4)
    d = Deployment(72.0, 1000.0)
    o = inflate(system, d, method="cf", constant_speed=True)
    assert o.peak.force_N == pytest.approx(1.5 * q_s0(system, d), rel=1e-3)
    D0 = system.canopy.nominal_diameter
    assert o.peak.time_s == pytest.approx(14.0 * D0 / 72.0, rel=1e-9)  # ti = 14·D0/Vs
    assert o.inflation_factor == pytest.approx(1.5, rel=1e-3)


@pytest.mark.parametrize(("slider", "tau0"), [(True, 14.0), (False, 3.5)])
def test_infinite_mass_limit_added_mass_peak(slider, tau0):
    # At constant V: F = ½ρV²·CD·S′ + V·d(a11)/dt, a11 = ρD³/3, D = D0 (t/ti)^1.5; at t = ti
    # F = q·S0·(CD + 12/(π τ0)): 1.273 q·S0 with a slider, 2.091 free. This checks the
    # d(a11 V)/dt term.
    system = load_system(MC4)
    d = Deployment(72.0, 1000.0)
    o = inflate(system, d, "added-mass", Reefing.unreefed(slider=slider), constant_speed=True)
    assert o.peak.force_N == pytest.approx(
        q_s0(system, d) * (1.0 + 12 / (math.pi * tau0)), rel=1e-3
    )


@pytest.mark.parametrize("method", ["cf", "added-mass"])
@pytest.mark.parametrize("case", ["mc4", "ars"])
def test_momentum_lost_equals_the_impulse(method, case):
    # ∫(F − m g cos θ) dt along the path = m (Vs − V), within 0.5 % (the recorded history,
    # integrated by the trapezoid rule, both sides of every jump of the force law kept).
    if case == "mc4":
        o = inflate(load_system(MC4), Deployment(72.0, 1000.0), method)
    else:
        o = inflate(load_system(ARS), ARS_DEPLOYMENT, method, load_reefing(ARS_REEFING))
    impulse, lost = momentum_balance(o)
    assert impulse == pytest.approx(lost, rel=5e-3)
    assert abs(impulse / lost - 1.0) < 1e-4  # ramair: well inside


@pytest.mark.parametrize("method", ["cf", "added-mass"])
def test_inflation_factor_rises_toward_the_infinite_mass_value_with_mass_ratio(method):
    system = load_system(MC4)
    D0, S0 = system.canopy.nominal_diameter, system.canopy.area
    mass = np.array([50.0, 163.0, 500.0, 2000.0, 10000.0, 1e9])
    heavier = inflation_sweep(system, 72.0, 1000.0, mass, method=method)
    factor = heavier.inflation_factor
    ratio = mass / (density(1000.0) * D0**3)
    assert np.all(np.diff(ratio) > 0) and np.all(np.diff(factor) > 0)
    # An infinitely heavy load falls freely while the canopy opens: level at 72 m/s, at ti it
    # has V² = Vs² + (g·ti)², and the peak is the constant-speed one at that speed
    # (CF: 1.5·q·S0; added mass: ½ρV²·S0 + V·1.5ρD0³/ti, and a11·dV/dt as the falling load
    # drags the canopy's added mass along, dV/dt = g·sin γ = g²ti/V).
    ti = 14.0 * D0 / 72.0
    V = math.hypot(72.0, G0 * ti)
    rho = density(1000.0 - 0.5 * G0 * ti**2)
    snatch = 0.5 * density(1000.0) * 72.0**2 * S0
    if method == "cf":
        limit = 1.5 * 0.5 * rho * V**2 * S0 / snatch
    else:
        a11 = rho * D0**3 / 3.0
        limit = 0.5 * rho * V**2 * S0 + V * 1.5 * rho * D0**3 / ti + a11 * G0**2 * ti / V
        limit /= snatch
    assert factor[-1] == pytest.approx(limit, rel=1e-3)
    assert factor[0] < 0.2 * limit
    # higher altitude: thinner air, larger mass ratio, larger factor
    higher = inflation_sweep(system, 72.0, [200.0, 3000.0, 6000.0, 10000.0], method=method)
    assert np.all(np.diff(higher.inflation_factor) > 0)


@pytest.mark.parametrize("method", ["cf", "added-mass"])
@pytest.mark.parametrize("mass", [163.0, 1000.0])
def test_slider_lowers_the_peak_against_free_inflation(method, mass):
    system = load_system(MC4).with_changes(payload={"mass": mass})
    d = Deployment(72.0, 1000.0)
    slider = inflate(system, d, method, Reefing.unreefed(slider=True))
    free = inflate(system, d, method, Reefing.unreefed(slider=False))
    assert slider.peak.force_N < free.peak.force_N
    assert slider.peak.time_s > free.peak.time_s


def test_ars_drop_test_10_three_peaks_the_first_largest():
    # Test (reference 9 via §9.3): 47,000, 38,000 and 27,000 lb. ramair, added-mass method
    # with the assumed deployment (78 m/s at 3,000 m, level; disreef at 4 s and 8 s):
    # 91,500, 20,300 and 20,200 lb. The first stage's peak is about twice the test's and
    # the later two about half: with the assumed 4 s and 8 s reefing delays the load has
    # slowed to 36 and 29 m/s when the stages open. The comparison is in docs/inflation.md.
    o = inflate(load_system(ARS), ARS_DEPLOYMENT, "added-mass", load_reefing(ARS_REEFING))
    forces = [p.force_N / LBF for p in o.peaks]
    assert len(forces) == 3
    assert forces[0] > forces[1] and forces[0] > forces[2]
    assert forces == pytest.approx([91_500, 20_300, 20_200], rel=0.01)
    assert [p.area_fraction for p in o.peaks] == [0.259, 0.481, 1.0]
    # each later stage peaks after its disreef
    assert 4.0 < o.peaks[1].time_s < 8.0 < o.peaks[2].time_s


@pytest.mark.parametrize("method", ["cf", "added-mass"])
def test_halving_the_step_changes_the_peaks_by_less_than_half_a_percent(method):
    system, reefing = load_system(ARS), load_reefing(ARS_REEFING)
    coarse = inflate(system, ARS_DEPLOYMENT, method, reefing, steps=100)
    fine = inflate(system, ARS_DEPLOYMENT, method, reefing, steps=200)
    for a, b in zip(coarse.peaks, fine.peaks, strict=True):
        assert a.force_N == pytest.approx(b.force_N, rel=5e-3)
        assert abs(a.force_N / b.force_N - 1) < 1e-4  # ramair: converged well inside
    assert coarse.final_speed == pytest.approx(fine.final_speed, rel=1e-4)


@pytest.mark.parametrize("method", ["cf", "added-mass"])
def test_a_long_vertical_descent_reaches_terminal_speed(method):
    # Straight down, fully open and steady: m g = ½ρV²·CF·S0 at the (nearly constant) density.
    system = load_system(MC4)
    o = inflate(system, Deployment(40.0, 3000.0, math.pi / 2), method, after=40.0)
    rho = density(o.history.altitude[-1])
    v_terminal = math.sqrt(2 * system.mass * G0 / (rho * 1.0 * system.canopy.area))
    assert o.history.speed[-1] == pytest.approx(v_terminal, rel=1e-3)
    assert np.allclose(o.history.angle, math.pi / 2)  # the path stays vertical


def test_path_turns_toward_the_vertical_by_fig_55():
    # dθ/dt = −g sin θ / V: a level deployment ends on a steeper path, and the turn rate at
    # line stretch (no force yet) is g/V.
    o = inflate(load_system(MC4), Deployment(72.0, 1000.0), "cf")
    h = o.history
    assert 0.0 < o.final_angle < math.pi / 2
    rate = (h.angle[1] - h.angle[0]) / (h.t[1] - h.t[0])
    assert rate == pytest.approx(G0 / 72.0, rel=1e-3)
    assert o.height_lost == pytest.approx(
        h.altitude[0] - np.interp(o.full_open_time, h.t, h.altitude)
    )


def test_mc4_example():
    # §9.3, Fig 56 (lost): MC-4, 163 kg at 72 m/s, slider. ramair (added mass, 1,000 m
    # assumed): peak 13.6 kN (3,050 lbf, 8.5 g) at 0.85 s, fully open at 1.29 s (ti = 14·D0/Vs),
    # inflation factor 0.137: a light load decelerates hard during a slider opening.
    o = inflate(load_system(MC4), Deployment(72.0, 1000.0), "added-mass", load_reefing(
        EXAMPLES / "inflation" / "mc4-slider.toml"))  # fmt: skip
    D0 = load_system(MC4).canopy.nominal_diameter
    assert o.full_open_time == pytest.approx(14.0 * D0 / 72.0, rel=1e-9)
    assert o.peak.force_N == pytest.approx(13_570, rel=0.01)
    assert o.peak.g_load == pytest.approx(o.peak.force_N / (163.0 * G0))
