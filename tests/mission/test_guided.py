"""Guided flight (`ramair.mission.flight`, `ramair.mission.gnc`): the compiled closed loop
against the same guidance called from Python, guided drops in calm air and in a light wind,
the final leg into the wind, the flare, the spiral boundary, and `ramair fly`."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from ramair.dynamics.eom import S6
from ramair.dynamics.protocol import build_model
from ramair.environment import Environment
from ramair.environment.wind import WindProfile
from ramair.mission.flight import fly, guidance_params, law_params
from ramair.mission.gnc.estimator import guidance_wind
from ramair.mission.gnc.laws import law
from ramair.mission.gnc.layout import GP, GS, GUIDANCE_STATE, NAV_GPS, NAV_SIZE
from ramair.mission.gnc.navigation import heading_rate, navigate
from ramair.mission.gnc.start import start_guidance
from ramair.mission.settings import GuidanceSettings
from ramair.system import load_system
from tests.conftest import run_cli

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
H0, OFFSET = 3000.0, 4000.0  # m: the small system's drop, 4 km north of the target


def _wind(speed: float, towards_deg: float) -> WindProfile:
    a = math.radians(towards_deg)
    v = [speed * math.cos(a), speed * math.sin(a), 0.0]
    return WindProfile(np.array([-100.0, 20_000.0]), np.array([v, v]))


#: The guidance law's own tests fly the oracle (the true state and wind): what they check
#: is the law's decisions, not the navigation's errors (GNSS navigation, the default, has
#: tests of its own below).
ORACLE = GuidanceSettings(navigation="true")


@pytest.fixture(scope="module")
def small():
    system = load_system(EXAMPLES / "small-36m2.toml")
    model = build_model(system, "6dof", H0, environment=Environment(ground=0.0))
    return model, guidance_params(model, ORACLE, 0.0)


def _start(model):
    x0, _ = model.equilibrium(0.0, H0, heading=math.pi)
    x0 = x0.copy()
    x0[S6.X] = OFFSET
    return x0


@pytest.mark.parametrize("gps", [False, True], ids=["true state", "gps"])
def test_the_compiled_loop_is_the_guidance_called_from_python(small, gps):
    """The same guidance (the phased law's `steer`, called from a Python controller every
    control period through `simulate`) flies the same track as the closed loop compiled
    into the batch kernel: to 10⁻⁶ m over a whole drop."""
    from ramair.dynamics.integrate import simulate

    model, gp = small
    gp = _with_gps(gp) if gps else gp
    x0 = _start(model)
    wind = _wind(3.0, 45.0)
    gs = np.zeros(GUIDANCE_STATE.size)
    nav = np.empty(NAV_SIZE)
    phased = law("phased")
    lp = law_params(phased, ORACLE, gp)

    def controller(t, states):
        # GNSS navigation is given NaN for the true wind: were any guidance, navigation or
        # control code to read the drop's true air, the brakes would be NaN and the tracks
        # would part
        w = wind.at(np.array([-states[0, S6.Z]]))[0] if not gps else np.full(3, np.nan)
        if t == 0.0:
            start_guidance(states[0], gp, gs)
        navigate(states[0], t, gp, gs, nav)
        wn, we = guidance_wind(nav[2], w[0], w[1], gp, gs)
        phased.steer(nav, 0.2, wn, we, lp, gp, gs)
        return np.array([[gs[GS.BRAKE_L], gs[GS.BRAKE_R]]])

    python = simulate(
        model, x0, 900.0, dt=0.02, wind=wind, controller=controller, control_period=0.2,
        record_every=10,
    )  # fmt: skip
    compiled = fly(model, x0, gp, wind=wind, duration=900.0, record_every=10)
    assert compiled.status[0] == python.status[0] == 1  # both landed
    n = int(np.sum(compiled.valid[0]))
    assert n == int(np.sum(python.valid[0]))
    diff = np.abs(compiled.states[0][:n, S6.X : S6.Z + 1] - python.states[0][:n, S6.X : S6.Z + 1])
    assert np.max(diff) < 1e-6


@pytest.mark.parametrize("wind", [None, (3.0, 45.0), (4.0, 270.0)], ids=["calm", "ne", "w"])
def test_a_guided_drop_lands_on_the_target(small, wind):
    """From 3,000 m and 4 km: within 50 m, in calm air and in light steady winds (3–4 m/s);
    in wind the last leg flies into it; the flare brings the touchdown's rate of descent
    below the steady glide's; no turn is flown beyond §8.3's spiral boundary u·r = 4 m/s²
    for more than 10 s."""
    model, gp = small
    profile = _wind(*wind) if wind else None
    f = fly(model, _start(model), gp, wind=profile, duration=1200.0, record_every=5)
    td = f.touchdown()
    assert td.miss < 50.0
    assert td.w < 0.8 * gp[GP.SINK]  # the flare: measured 1.8 m/s against 3.6
    if wind:
        into = math.radians(wind[1]) + math.pi  # the air comes from the opposite way
        assert abs((td.heading - into + math.pi) % (2 * math.pi) - math.pi) < math.radians(30)
    s = f.states[0][f.valid[0]]
    rate = np.array([heading_rate(x) for x in s])
    # §8.3's u·r: the horizontal airspeed times the turn rate
    air = np.array([_ground_velocity(x) for x in s])[:, :2] - f.wind[0][f.valid[0]][:, :2]
    beyond = np.abs(rate) * np.hypot(*air.T) > 4.0 + 1e-9
    assert np.sum(beyond) * (f.t[1] - f.t[0]) <= 10.0
    # the kernel's own count, sampled every control period, is the same to a few samples
    assert f.spiral_total[0] == pytest.approx(np.sum(beyond) * (f.t[1] - f.t[0]), abs=1.0)
    assert f.spiral_longest[0] <= f.spiral_total[0] <= 10.0


def test_the_touchdown_heading_is_the_canopys_and_the_course_the_payloads(small):
    """A hands-off drop heading south across a 4 m/s wind to the west: `heading` is the
    canopy's ψ at touchdown, `course` the payload's track over the ground, some 16° apart
    — the drift triangle: the ground velocity is the air velocity along ψ plus the wind (to
    1°: the sideslip and the payload's swing)."""
    model, gp = small
    wind = _wind(4.0, 270.0)
    f = fly(
        model, _start(model), gp, wind=wind, duration=1200.0, touchdown_only=True,
        guidance_law="none",
    )  # fmt: skip
    td = f.touchdown()
    x = f.landing[0]
    assert td.heading == x[S6.PSI]
    drift = (td.course - td.heading + math.pi) % (2 * math.pi) - math.pi
    assert abs(drift) > math.radians(10)
    w = wind.at(np.array([-x[S6.Z]]))[0]
    air = td.u * np.array([math.cos(td.course), math.sin(td.course)]) - w[:2]
    along_psi = math.atan2(air[1], air[0])
    assert abs((along_psi - td.heading + math.pi) % (2 * math.pi) - math.pi) < math.radians(1)


def _with_gps(gp, sigma_position=3.0, sigma_velocity=0.1, seed=7):
    gp = gp.copy()
    gp[GP.NAVIGATION], gp[GP.GPS_PERIOD] = NAV_GPS, 0.2
    gp[GP.SIGMA_POSITION], gp[GP.SIGMA_VELOCITY], gp[GP.SEED] = (
        sigma_position,
        sigma_velocity,
        seed,
    )
    return gp


def test_gps_navigation_and_the_wind_estimate(small):
    """With GNSS fixes (σ 3 m and 0.1 m/s, 5 Hz), an exact heading sensor and no forecast
    (calm air, σ 10 m/s about it), the estimator recovers a steady 4 m/s wind within
    0.5 m/s by the touchdown, and the drop still lands within 50 m; each drop's noise is
    its own."""
    model, gp = small
    wind = _wind(4.0, 300.0)
    truth = wind.at(np.array([1000.0]))[0][:2]
    starts = np.repeat(_start(model)[None], 2, axis=0)
    gp = _with_gps(gp)
    gp[GP.SIGMA_HEADING] = gp[GP.HEADING_BIAS] = 0.0
    f = fly(model, starts, gp, wind=wind, duration=1200.0, record_every=5)
    for k in range(2):
        gs = f.guidance_state[k]
        assert gs[GS.WIND_OK] == 1.0
        assert np.hypot(gs[GS.WIND_N] - truth[0], gs[GS.WIND_E] - truth[1]) < 0.5
        assert f.touchdown(k).miss < 50.0
    assert f.touchdown(0).north != f.touchdown(1).north  # seeds 7 and 8


def _ground_velocity(x):
    from ramair.mission.gnc.navigation import ground_velocity

    return ground_velocity(x)


def test_fly_writes_the_track_and_the_touchdown(tmp_path):
    """`ramair fly` on the shipped light-wind mission: the CSV, GeoJSON and plot, and the
    JSON's miss distance and touchdown."""
    out = tmp_path / "out"
    mission = EXAMPLES / "missions" / "small-guided-light-wind.toml"
    result = run_cli("fly", mission, "--out", out, "--json")
    assert result.exit_code == 0, result.stdout + result.stderr
    data = json.loads(result.stdout)
    assert data["status"] == "landed" and data["miss_m"] < 50.0
    assert set(data["touchdown"]) >= {"lat", "lon", "w", "u", "heading_deg", "time_s"}
    for ext in ("csv", "geojson", "png"):
        assert Path(data[ext]).is_file()
    geo = json.loads(Path(data["geojson"]).read_text())
    assert [f["properties"]["kind"] for f in geo["features"]] == [
        "target",
        "release",
        "track",
        "touchdown",
    ]


@pytest.mark.parametrize(
    ("table", "text", "field"),
    [
        ("guidance", "final_leg_m = -5.0", "guidance.final_leg_m"),
        ("guidance", "dead_band_deg = 90.0", "guidance.dead_band_deg"),
        ("guidance", "surprise = 1", "guidance"),
        ("control", "period_s = 0.03", "control.period_s"),
        ("control", 'kp = "high"', "control.kp"),
        ("navigation", 'source = "radar"', "navigation.source"),
        ("navigation", "sigma_position_m = -1.0", "navigation.sigma_position_m"),
        ("navigation", "seed = 1.5", "navigation.seed"),
    ],
)
def test_bad_guidance_values_are_refused(tmp_path, table, text, field):
    """A bad value in [guidance], [control] or [navigation]: one line naming the field,
    exit 2, nothing written."""
    mission = (EXAMPLES / "missions" / "small-guided-light-wind.toml").read_text()
    mission = mission.replace('system = "../', f'system = "{EXAMPLES}/')
    mission = mission[: mission.index("\n[guidance]")]  # the optional tables, as the test asks
    mission += f"\n[{table}]\n{text}\n"
    path = tmp_path / "m.toml"
    path.write_text(mission)
    result = run_cli("fly", path, "--out", tmp_path / "out")
    assert result.exit_code == 2, result.stdout + result.stderr
    assert field in result.stderr
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize(
    ("mission", "navigation", "within"),
    [
        ("standard-35000ft-20km.toml", "true", 50.0),
        ("standard-25000ft.toml", "true", 100.0),
        ("standard-35000ft-20km.toml", "gps", 100.0),
        ("standard-25000ft.toml", "gps", 100.0),
        ("heavy-25000ft.toml", "gps", 100.0),
    ],
    ids=[
        "oracle: calm, 35,000 ft, 20 km",
        "oracle: the shipped sounding, 25,000 ft, at the CARP",
        "gnss: calm, 35,000 ft, 20 km",
        "gnss: the shipped sounding, 25,000 ft, at the CARP",
        "gnss: the heavy system over the sounding",
    ],
)
def test_the_standard_system_lands_the_shipped_missions(mission, navigation, within):
    """§1's drops: from 35,000 ft with a 20 km offset in calm air, within 50 m with the
    oracle (measured 39.4 m; 12.6 m before the loiter's leash to L) and within 100 m with
    GNSS navigation and the wind estimator (measured 40.5 m); over the shipped sounding
    from 25,000 ft released at the CARP (its shear: the jet aloft from 260°, the surface
    wind from 200°), within 100 m (oracle 8.8 m, GNSS 36.9 m, the heavy system with GNSS
    38.4 m), landing into the surface wind (the final is planned by the forecast's wind
    near the ground); the flare's touchdown descends slower than the glide."""
    from dataclasses import replace

    from ramair.mission import load_mission
    from ramair.mission.flight import fly_mission

    loaded = load_mission(EXAMPLES / "missions" / mission)
    loaded = replace(loaded, guidance=replace(loaded.guidance, navigation=navigation))
    result = fly_mission(loaded, record_every=200)
    assert result.to_dict()["navigation"] == navigation
    data = result.to_dict()
    assert data["status"] == "landed"
    assert data["miss_m"] < within
    assert data["touchdown"]["w"] < 0.8 * result.gp[GP.SINK]
    env = loaded.environment
    surface = env.wind_at(np.array([env.ground]))[0]
    if np.hypot(surface[0], surface[1]) > 2.0:
        into = math.degrees(math.atan2(-surface[1], -surface[0]))
        off = (data["touchdown"]["heading_deg"] - into + 180.0) % 360.0 - 180.0
        assert abs(off) < 30.0


def test_the_approach_is_flown_steady_and_unbraked(small):
    """The last turn margin above the flare: the glide brakes let go (within the 1.5 s their
    lines take to run out), no weave and no sharp intercept — the payload's course within
    15° of the final's line and the canopy's turn rate under 2°/s as it flares; the flare
    from that unbraked glide touches down under 0.6 of the glide's sink (1.8 m/s against
    3.6; 2.9 m/s, 0.8 of it, when the flare started from the glide brakes)."""
    model, gp = small
    f = fly(model, _start(model), gp, wind=_wind(3.0, 45.0), duration=1200.0, record_every=5)
    s, t = f.states[0][f.valid[0]], f.t[f.valid[0]]
    brakes, phases = f.brakes[0][f.valid[0]], f.phases[0][f.valid[0]]
    reach = model.payload_offset[2]
    height = -s[:, S6.Z] - reach
    top = gp[GP.FLARE_HEIGHT] + gp[GP.SINK] * GuidanceSettings().law_setting("turn_margin")
    final = phases == 2
    approach = final & (height <= top)
    start = t[np.argmax(approach)]
    # the brakes are let go at the first control period (0.2 s) in the approach, which the
    # records (every 0.1 s) may see up to a period before the guidance does
    settled = approach & (t >= start + 1.5 + 0.2)
    assert np.sum(settled) > 20  # some 6 s of it, every 0.1 s
    # no symmetric part: the lines' first-order lag (0.2 s) leaves under 0.5° after 1.5 s.
    # The lesser brake is the symmetric part but in a reversal of the small turn
    # corrections, where one line lags in as the other lags out (both 0.5° for a 0.2 s
    # record at 23 m): the median holds none, and no moment 1°
    lesser = np.min(brakes[settled], axis=1)
    assert np.median(lesser) < math.radians(0.05)
    assert np.max(lesser) < math.radians(1.0)
    line = math.radians(45.0) + math.pi  # into the wind: the final's direction
    course = np.array([math.atan2(v[1], v[0]) for v in map(_ground_velocity, s[settled])])
    off = (course - line + math.pi) % (2 * math.pi) - math.pi
    assert np.max(np.abs(off)) < math.radians(15.0)
    flare = np.argmax(phases == 3)
    assert abs(heading_rate(s[flare])) < math.radians(2.0)
    assert f.touchdown().w < 0.6 * gp[GP.SINK]


def test_the_turn_gain_is_scheduled_by_the_true_airspeed():
    """AIR_RATIO holds the glide's true airspeed aloft over its airspeed near the ground,
    √(ρ_low/ρ) in the drop's own air; read between its 1,000 m steps it is that ratio to
    0.1 % up to 10 km above the ground (the hot day's sounding; measured 0.09 %) and to
    0.4 % across the tropopause's kink (0.38 % at 11 km); and over the sounding's nominal drop
    (the oracle's navigation) the turns keep to §8.3's spiral boundary: under 3 s past it
    in all and never 1 % past it (measured 2.6 s at u·r = 4.01 m/s², in the loiter's turn
    to face the wind; 0.6 s before that turn was flown; 44 s with the gain fixed at the
    ground's and the integral let wind up, 31 s with the gain scheduled alone — the Python
    controller's run, every control period)."""
    from dataclasses import replace

    from ramair.mission import load_mission
    from ramair.mission.flight import fly_mission
    from ramair.mission.gnc.glide import air_ratio

    mission = load_mission(EXAMPLES / "missions" / "standard-25000ft.toml")
    mission = replace(mission, guidance=replace(mission.guidance, navigation="true"))
    result = fly_mission(mission, record_every=200)
    gp, env = result.gp, mission.environment
    low = env.ground + 200.0
    rho = env.density
    for altitude in np.linspace(env.ground, env.ground + 16_000.0, 161):
        exact = math.sqrt(rho(np.array([low]))[0] / rho(np.array([altitude]))[0])
        within = 1e-3 if altitude < env.ground + 10_000.0 else 4e-3
        assert air_ratio(gp, altitude) == pytest.approx(exact, rel=within)
    f = result.flight
    assert f.spiral_total[0] < 3.0
    s = f.states[0][f.valid[0]]
    air = np.array([_ground_velocity(x) for x in s])[:, :2] - f.wind[0][f.valid[0]][:, :2]
    rate = np.array([heading_rate(x) for x in s])
    assert np.max(np.abs(rate) * np.hypot(*air.T)) < 1.01 * gp[GP.SPIRAL_ACCEL]


def test_the_standard_system_in_a_light_wind(small):
    """From 35,000 ft and 20 km in a steady 4 m/s wind from the west, over sea-level
    ground, with the oracle's wind: within 50 m (measured 15 m), the last leg into the
    wind."""
    system = load_system(EXAMPLES / "standard-300m2.toml")
    h0 = 10_668.0
    model = build_model(system, "6dof", h0, environment=Environment(ground=0.0))
    gp = guidance_params(model, ORACLE, 0.0)
    x0, _ = model.equilibrium(0.0, h0, heading=math.pi)
    x0 = x0.copy()
    x0[S6.X] = 20_000.0
    f = fly(model, x0, gp, wind=_wind(4.0, 90.0), duration=3000.0, record_every=100)
    td = f.touchdown()
    assert td.miss < 50.0
    into = math.radians(270.0)
    assert abs((td.heading - into + math.pi) % (2 * math.pi) - math.pi) < math.radians(30)


def test_a_batch_of_different_drops_flies_each_as_alone(small):
    """One compiled call with each drop's own payload mass, rigging angle, aerodynamic
    factors, guidance parameters and wind profile: every drop lands where it lands flown
    alone — alone it flies the serial kernel (`run_serial`, its body called where the
    batch's is inlined: rounding differs by the fused multiply-adds), to 1e-7 m after 20
    minutes; in the touchdown-only mode the touchdowns are the same and a drop's records
    are one row. (A longer line changes the canopy's arc, whose tables a batch shares:
    refused.)"""
    import dataclasses

    from ramair.errors import InputError

    model, gp = small
    system = model.system
    ground = Environment(ground=0.0)
    heavier = dataclasses.replace(
        system, payload=dataclasses.replace(system.payload, mass=1.4 * system.payload.mass)
    )
    other = build_model(heavier, "6dof", H0, environment=ground)
    rigged = dataclasses.replace(
        system, rigging=dataclasses.replace(system.rigging, angle=system.rigging.angle + 0.03)
    )
    rerigged = build_model(rigged, "6dof", H0, environment=ground)
    factored = model.with_aero_factors(0.94, 1.08)
    models = [model, other, rerigged, factored]
    gps = np.stack([gp, guidance_params(other, ORACLE, 0.0), gp, gp])
    starts = np.stack([_start(m) for m in models])
    starts[1:, S6.Y] = [800.0, -600.0, 300.0]
    winds = [_wind(3.0, 45.0), _wind(5.0, 200.0), _wind(2.0, 100.0), _wind(4.0, 300.0)]
    batch = fly(models, starts, gps, wind=winds, duration=1200.0)
    alone = [
        fly(m, starts[k], gps[k], wind=winds[k], duration=1200.0) for k, m in enumerate(models)
    ]
    for k in range(4):
        np.testing.assert_allclose(batch.landing[k], alone[k].landing[0], rtol=0, atol=1e-7)
        assert batch.stopped_at[k] == pytest.approx(alone[k].stopped_at[0], abs=1e-7)
    assert len({(batch.touchdown(k).north, batch.touchdown(k).east) for k in range(4)}) == 4
    # the rigging and the factors are flown: the same drop, nominal, glides otherwise
    nominal = fly([model] * 4, starts, gp, wind=winds, duration=1200.0)
    for k in (2, 3):
        assert abs(batch.stopped_at[k] - nominal.stopped_at[k]) > 1.0
    # asked for, one drop flies the parallel kernel too: then to the last bit
    assert np.array_equal(
        fly(model, starts[0], gps[0], wind=winds[0], duration=1200.0, parallel=True).landing[0],
        batch.landing[0],
    )
    quick = fly(models, starts, gps, wind=winds, duration=1200.0, touchdown_only=True)
    assert quick.states.shape[1] == 1
    assert np.array_equal(quick.landing, batch.landing)

    longer = dataclasses.replace(
        system,
        lines=dataclasses.replace(system.lines, length=1.2 * system.line_length, length_ratio=None),
    )
    long_lines = build_model(longer, "6dof", H0, environment=ground)
    with pytest.raises(InputError, match="arc"):
        fly([model, long_lines], np.stack([starts[0], starts[0]]), gp)


def test_an_unguided_drop_is_the_plain_batch(small):
    """law = "none": the guided kernel with the guidance left out flies the track the
    plain batch integrator (`simulate`, no controls) flies, to rounding — the same
    dynamics, stepped alike; its brakes stay at zero and its phase is "unguided"."""
    from ramair.dynamics.integrate import simulate

    model, gp = small
    x0 = _start(model)
    wind = _wind(3.0, 45.0)
    f = fly(model, x0, gp, wind=wind, duration=1200.0, record_every=10, guidance_law="none")
    h = simulate(model, x0, 1200.0, dt=0.02, wind=wind, record_every=10)
    assert f.status[0] == h.status[0] == 1
    n = int(np.sum(f.valid[0]))
    assert n == int(np.sum(h.valid[0]))
    # the same steps, in two kernels compiled apart: equal to rounding (fused multiply-adds)
    np.testing.assert_allclose(f.states[0][:n], h.states[0][:n], rtol=1e-9, atol=1e-9)
    assert np.all(f.brakes[0] == 0.0)
    assert set(f.phase_names(0)) == {"unguided"}
    # it glides straight on, downwind of the start: far off the target
    assert f.touchdown().miss > 2000.0


def test_the_homing_baseline_circles_the_target_at_its_turn_radius(small):
    """law = "homing" (§1's baseline, Li & Lin's non-proportional homing: outside a dead
    band a fixed deflection toward the target): once over the target it loops back through
    it, a loop of a few turn radii u/r (measured 3.1 r), and lands somewhere on it (79 m);
    it keeps inside §8.3's spiral boundary, and the flare still softens the touchdown."""
    model, gp = small
    f = fly(model, _start(model), gp, duration=1500.0, record_every=5, guidance_law="homing")
    td = f.touchdown()
    s = f.states[0][f.valid[0]]
    distance = np.hypot(s[:, S6.X], s[:, S6.Y])
    first = int(np.argmax(distance < 20.0))  # over the target
    assert first > 0
    radius = gp[GP.AIRSPEED] / gp[GP.MAX_RATE]  # m, the asked turn's radius in calm air
    loop = np.max(distance[first:])
    assert 2.0 * radius < loop < 4.0 * radius
    assert td.miss < loop
    assert td.w < 0.8 * gp[GP.SINK]
    assert set(f.phase_names(0)) == {"homing", "flare"}
    rate = np.array([heading_rate(x) for x in s])
    v = np.hypot(*(np.array([_ground_velocity(x) for x in s]).T[:2]))
    assert np.max(np.abs(rate) * v) < 4.0  # measured 3.6 m/s²


def test_turbulent_drops_are_each_their_own_seed(small):
    """Dryden turbulence inside the guided kernel: each drop's gusts come from its own seed,
    so a drop lands where it lands alone and other seeds land elsewhere;
    at zero intensity the drop is the smooth air's to the last bit."""
    from ramair.environment.turbulence import Dryden

    model, gp = small
    x0 = _start(model)
    starts = np.repeat(x0[None], 3, axis=0)
    wind = _wind(3.0, 45.0)
    moderate = Dryden("moderate")
    batch = fly(model, starts, gp, wind=wind, duration=1200.0, turbulence=moderate,
                turbulence_seed=[1.0, 2.0, 3.0], touchdown_only=True)  # fmt: skip
    alone = fly(model, x0, gp, wind=wind, duration=1200.0, turbulence=moderate,
                turbulence_seed=[2.0], touchdown_only=True)  # fmt: skip
    # to the last bit when the kernels come from numba's cache; just after numba compiled
    # them in this process the two calls have differed in the eleventh digit (an open
    # question, docs/montecarlo.md), hence to 1e-9 here
    np.testing.assert_allclose(batch.landing[1], alone.landing[0], rtol=1e-9, atol=1e-9)
    points = {(batch.touchdown(k).north, batch.touchdown(k).east) for k in range(3)}
    assert len(points) == 3
    assert np.all(batch.status == 1)  # all landed (how near is the Monte Carlo's to say)
    smooth = fly(model, x0, gp, wind=wind, duration=1200.0, touchdown_only=True)
    none = fly(model, x0, gp, wind=wind, duration=1200.0, turbulence=moderate,
               turbulence_scale=0.0, touchdown_only=True)  # fmt: skip
    assert np.array_equal(smooth.landing, none.landing)
    assert not np.array_equal(smooth.landing[0], batch.landing[0])


def test_the_integral_wound_the_other_way_unwinds_in_a_saturated_reversal(small):
    """Anti-windup judged by the integral's sign: a right turn wound the integral up (+);
    a reversal then asks the largest left rate (saturated) while the canopy still turns
    right, as in a reversal into a strong head wind. The integral must unwind toward 0 —
    judged by the sign of the rate asked (err·rate > 0 here) it was frozen at +0.2 rad,
    holding the brakes right and the canopy straight downwind — and an integral wound the
    same way as the error must stay held."""
    from ramair.mission.gnc.control import fly_rate

    _, gp = small
    dt = 0.2
    airspeed = gp[GP.AIRSPEED]
    limit = min(gp[GP.MAX_RATE], 0.85 * gp[GP.SPIRAL_ACCEL] / airspeed)
    nav = np.zeros(7)
    nav[2] = 1000.0
    nav[6] = 0.05  # still turning right, rad/s
    gs = np.zeros(GUIDANCE_STATE.size)
    gs[GS.INTEGRAL] = 0.2  # wound up by the right turn
    before = gs[GS.INTEGRAL]
    for _ in range(5):
        fly_rate(nav, dt, -2.0 * limit, airspeed, 0.0, gp, gs)  # asks beyond the limit
    err = -limit - nav[6]
    assert gs[GS.RATE_CMD] == pytest.approx(-limit)
    # unwound by ki·err·dt each period: exactly five periods' worth
    assert gs[GS.INTEGRAL] == pytest.approx(before + 5 * gp[GP.KI] * err * dt, rel=1e-12)
    assert gs[GS.INTEGRAL] < before - 0.01
    # wound the same way as the error (−, asked left, turning right): held while saturated
    gs[GS.INTEGRAL] = -0.1
    fly_rate(nav, dt, -2.0 * limit, airspeed, 0.0, gp, gs)
    assert gs[GS.INTEGRAL] == -0.1
    # not saturated: integrates whatever its sign
    gs[GS.INTEGRAL] = -0.1
    fly_rate(nav, dt, 0.5 * limit, airspeed, 0.0, gp, gs)
    assert gs[GS.INTEGRAL] == pytest.approx(-0.1 + gp[GP.KI] * (0.5 * limit - 0.05) * dt)


def _low_level_jet(system_file, navigation="gps", forecast_right=False):
    """A drop from 3,000 m, 3 km south of the target, in a nocturnal low-level jet: 14 m/s
    from the south at 400 m over a 3 m/s surface wind and a 6 m/s westerly from 1,500 m
    up; the forecast a steady 6 m/s westerly (it misses the jet) unless `forecast_right`."""
    system = load_system(EXAMPLES / system_file)
    h0 = 3000.0
    model = build_model(system, "6dof", h0, environment=Environment(ground=0.0))
    heights = np.array([-100.0, 0.0, 150.0, 400.0, 800.0, 1500.0, 20_000.0])
    north = np.array([3.0, 3.0, 9.0, 14.0, 8.0, 0.0, 0.0])  # from the south: toward north
    east = np.array([0.0, 0.0, 1.0, 2.0, 4.0, 6.0, 6.0])
    truth = WindProfile(heights, np.column_stack([north, east, 0 * north]))
    westerly = np.array([[0.0, 6.0, 0.0], [0.0, 6.0, 0.0]])
    forecast = truth if forecast_right else WindProfile(np.array([-100.0, 20_000.0]), westerly)
    settings = GuidanceSettings(navigation=navigation)
    gp = guidance_params(model, settings, 0.0, forecast=forecast)
    lp = law_params("phased", settings, gp, forecast=forecast)  # the final planned by it
    x0, _ = model.equilibrium(0.0, h0, heading=0.0)
    x0 = x0.copy()
    x0[S6.X] = -3000.0
    f = fly(model, x0, gp, wind=truth, duration=3000.0, touchdown_only=True, lp=lp)
    return f, truth, gp


def test_gnss_navigation_in_a_low_level_jet_the_forecast_missed():
    """The standard system, GNSS navigation and the wind estimator (the default), in a
    low-level jet its forecast missed: within 100 m (measured 9.4 m; the oracle 93.7 m),
    into the surface wind within 30°, and the estimate's error at touchdown below the
    forecast's there."""
    f, truth, gp = _low_level_jet("standard-300m2.toml")
    assert gp[GP.NAVIGATION] == NAV_GPS
    td = f.touchdown()
    assert td.miss < 100.0
    into = math.pi  # the surface wind blows toward the north: into it is south
    assert abs((td.heading - into + math.pi) % (2 * math.pi) - math.pi) < math.radians(30)
    gs = f.guidance_state[0]
    true_here = truth.at(np.array([gs[GS.EST_H]]))[0]
    est_error = math.hypot(gs[GS.WIND_N] - true_here[0], gs[GS.WIND_E] - true_here[1])
    assert est_error < math.hypot(0.0 - true_here[0], 6.0 - true_here[1])


def test_the_heavy_system_in_a_low_level_jet():
    """The heavy system (19,000 kg under 1,000 m²) with GNSS navigation in the jet: within
    100 m when the forecast has it (measured 10 m); when the forecast missed it, its miss
    (283 m) is no worse than the oracle's (326 m) — the final is planned by the forecast's
    low-level wind, and this slow-turning canopy has too little height left to correct it:
    the law's to mend (issue 28), not the navigation's."""
    right, _, _ = _low_level_jet("heavy-1000m2.toml", forecast_right=True)
    assert right.touchdown().miss < 100.0
    missed, _, _ = _low_level_jet("heavy-1000m2.toml")
    oracle, _, _ = _low_level_jet("heavy-1000m2.toml", navigation="true")
    assert missed.touchdown().miss <= 1.1 * oracle.touchdown().miss
