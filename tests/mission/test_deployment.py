"""The deployment phase flown: free fall, the §9 opening and the 6-DOF settling; its height
loss and travel, and what the plan does with them."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from ramair.environment import Environment
from ramair.environment.wind import WindProfile
from ramair.errors import InputError
from ramair.inflation.opening import Deployment, inflate
from ramair.mission import deployment as dep
from ramair.mission import load_mission, plan
from ramair.mission.deployment import DeploymentInputs, deployment_phase, free_fall
from ramair.steady.trim import trim
from ramair.system import G0, load_system
from tests.conftest import run_cli
from tests.mission.test_plan import STANDARD, TARGET

RELEASE = 7620.0  # m MSL (25,000 ft)


@pytest.fixture(scope="module")
def system():
    return load_system(STANDARD)


def mission_text(deployment: str, wind: str = 'source = "none"') -> str:
    return (
        f'name = "deployment"\nsystem = "{STANDARD}"\n'
        f"[target]\nlat = {TARGET[0]}\nlon = {TARGET[1]}\nelevation_m = {TARGET[2]}\n"
        f"[release]\naltitude_m = {RELEASE}\n[deployment]\n{deployment}\n"
        f"[approach]\nheight_m = 100.0\n[wind]\n{wind}\n"
    )


def write(folder: Path, deployment: str, wind: str = 'source = "none"') -> Path:
    path = folder / "mission.toml"
    path.write_text(mission_text(deployment, wind))
    return path


def calm(ground: float = TARGET[2]) -> Environment:
    return Environment(ground=ground)


def uniform(north: float, east: float) -> Environment:
    return Environment(wind=WindProfile.uniform([north, east, 0.0]), ground=TARGET[2])


class ConstantDensity:
    def __init__(self, rho: float):
        self.rho = rho

    def density(self, altitude):
        return np.full(np.shape(altitude), self.rho) if np.ndim(altitude) else self.rho


def test_a_vertical_free_fall_is_the_analytic_one():
    """From rest in calm air of constant density: h(t) = (V_t²/g)·ln cosh(g t/V_t),
    V_t = √(2mg/(ρ·CDS)); so the time to fall H is V_t/g·arccosh(exp(gH/V_t²))."""
    system = load_system(STANDARD)
    rho, cds, fall = 0.6, 2.0, 1500.0
    env = Environment(atmosphere=ConstantDensity(rho), ground=0.0)
    t, moved, drift, va = free_fall(system, env, 5000.0, 5000.0 - fall, 0.0, 0.3, cds)
    vt = math.sqrt(2 * system.mass * G0 / (rho * cds))
    expected = vt / G0 * math.acosh(math.exp(G0 * fall / vt**2))
    assert t == pytest.approx(expected, rel=1e-6)
    assert va[2] == pytest.approx(vt * math.tanh(G0 * expected / vt), rel=1e-6)
    assert np.abs(moved).max() < 1e-9 and np.abs(drift).max() < 1e-12


def test_zero_wind_and_zero_aircraft_speed_give_zero_travel(system):
    spec = DeploymentInputs(speed=0.0, heading=1.0, opening_altitude=RELEASE - 1000.0)
    phase = deployment_phase(system, calm(), RELEASE, spec)
    assert np.abs(phase.throw).max() < 1e-9
    assert np.abs(phase.drift).max() < 1e-12
    assert np.abs(phase.travel).max() < 1e-9
    assert phase.snatch_angle == pytest.approx(math.pi / 2)
    # the free fall, the opening and the settling all took time and height
    assert phase.free_fall_time > 5 and phase.opening_time > 0 and phase.settling_time > 5
    assert phase.height_loss > 1000.0


def test_the_forward_throw_rises_with_the_aircraft_speed(system):
    """Static line: the opening carries the system farther the faster it starts; after a
    free fall the aircraft's speed is carried through the fall as well."""
    static = [
        deployment_phase(system, calm(), RELEASE, DeploymentInputs(speed=v, heading=0.0))
        for v in (30.0, 50.0, 70.0, 100.0)
    ]
    throws = [float(np.hypot(*p.throw)) for p in static]
    assert np.all(np.diff(throws) > 0), throws
    for p in static:  # thrown along the heading (north)
        assert p.throw[1] == pytest.approx(0.0, abs=1e-9) and p.throw[0] > 0
    fall = [
        deployment_phase(
            system,
            calm(),
            RELEASE,
            DeploymentInputs(speed=v, heading=math.pi / 2, opening_altitude=RELEASE - 1500.0),
        )
        for v in (0.0, 40.0, 80.0, 120.0)
    ]
    throws = [float(p.throw[1]) for p in fall]  # east
    assert throws[0] == pytest.approx(0.0, abs=1e-9)
    assert np.all(np.diff(throws) > 50.0), throws


def test_the_height_loss_includes_the_settling_to_steady_glide(system):
    env = calm()
    spec = DeploymentInputs(speed=65.0, heading=0.0)
    phase = deployment_phase(system, env, RELEASE, spec)
    opening = inflate(system, Deployment(65.0, RELEASE, 0.0), environment=env)
    settle = phase.height_loss - opening.height_lost
    assert settle > 50.0  # the settling's own height, on top of the opening's
    assert phase.duration == pytest.approx(opening.full_open_time + phase.settling_time)
    # the settling ends in the trimmed glide: flown on from there, it stays within the band
    s = dep.settling(
        system, env, RELEASE - opening.height_lost, opening.final_speed, opening.final_angle, 0.0
    )
    assert s.altitude == pytest.approx(RELEASE - phase.height_loss)
    # halving the 6-DOF step moves the end of the settling by under 0.5 % of its height
    fine = dep.settling(
        system,
        env,
        RELEASE - opening.height_lost,
        opening.final_speed,
        opening.final_angle,
        0.0,
        dt=dep.SETTLING_DT / 2,
    )
    assert RELEASE - opening.height_lost - fine.altitude == pytest.approx(settle, rel=0.005)


def test_the_settling_glide_is_close_to_the_trimmed_glide_over_its_height(system):
    """Once open, the canopy glides: over the settling's height it covers less than the
    trimmed L/D would (it starts slow and steep) but the same order."""
    env = calm()
    phase = deployment_phase(system, env, RELEASE, DeploymentInputs(speed=65.0, heading=0.0))
    opening = inflate(system, Deployment(65.0, RELEASE, 0.0), environment=env)
    settle = phase.height_loss - opening.height_lost
    t = trim(system, 0.0, RELEASE)
    glide = float(np.hypot(*phase.settling_glide))
    assert 0.5 * settle / math.tan(t.gamma) < glide < 1.2 * settle / math.tan(t.gamma)
    assert phase.settling_glide[1] == pytest.approx(0.0, abs=1e-6)  # along the heading


def test_in_a_uniform_wind_the_drift_is_the_wind_times_the_duration(system):
    calm_phase = deployment_phase(
        system,
        calm(),
        RELEASE,
        DeploymentInputs(speed=60.0, heading=0.0, opening_altitude=RELEASE - 800.0),
    )
    windy = deployment_phase(
        system,
        uniform(3.0, -8.0),
        RELEASE,
        DeploymentInputs(speed=60.0, heading=0.0, opening_altitude=RELEASE - 800.0),
    )
    assert windy.drift == pytest.approx(np.array([3.0, -8.0]) * windy.duration, rel=1e-9)
    # a uniform wind carries the air mass and all in it: the motion through the air is the same
    assert windy.throw == pytest.approx(calm_phase.throw, abs=1e-6)
    assert windy.height_loss == pytest.approx(calm_phase.height_loss, rel=1e-6)


def test_the_plan_moves_the_carp_by_the_deployment_shift(tmp_path):
    wind = 'source = "constant"\nspeed_m_s = 10.0\ndirection_from_deg = 250.0'
    flown = plan(load_mission(write(tmp_path, "speed_kt = 130.0\nheading_deg = 70.0", wind)))
    phase = flown.deployment
    assert phase.computed
    given = plan(load_mission(write(tmp_path, f"height_loss_m = {phase.height_loss!r}", wind)))
    assert np.abs(given.phase.travel).max() == 0.0 and given.phase.duration == 0.0
    assert flown.drift == pytest.approx(given.drift, abs=1e-6)
    assert flown.footprint_radius == pytest.approx(given.footprint_radius, rel=1e-9)
    # the CARP is the target less the drift, less the shift from release to steady glide
    assert flown.release_ned[:2] == pytest.approx(given.release_ned[:2] - phase.shift, abs=1e-6)
    assert flown.margin == pytest.approx(given.margin, abs=1e-6)
    # the drift during deployment is that of the 10 m/s wind from 250° over its duration
    from ramair.environment.wind import from_meteorological

    w = from_meteorological(10.0, 250.0)[:2]
    assert phase.drift == pytest.approx(w * phase.duration, rel=1e-3)


def test_the_json_reports_the_deployment(tmp_path):
    path = write(tmp_path, "speed_m_s = 65.0\nheading_deg = 0.0\nopening_altitude_m = 7000.0")
    result = run_cli("plan", path, "--json")
    assert result.exit_code == 0, result.stderr
    d = json.loads(result.stdout)["deployment"]
    assert {"height_loss_m", "travel_north_m", "travel_east_m", "duration_s"} <= set(d)
    assert d["computed"] and d["height_loss_m"] > 620.0 and d["duration_s"] > 10
    result = run_cli("plan", path)
    assert "deployment height loss h_d" in result.stdout


@pytest.mark.parametrize(
    ("deployment", "expected"),
    [
        ("height_loss_m = 300.0\nspeed_m_s = 60.0", "not both"),
        ("speed_m_s = 60.0", "deployment.heading_deg: required"),
        ("heading_deg = 60.0", "deployment.speed_m_s: required"),
        ("speed_m_s = 60.0\nheading_deg = 0\nopening_altitude_m = 8000.0", "below the release"),
        ("speed_m_s = 60.0\nheading_deg = 0\nopening_altitude_m = 400.0", "above the target"),
        ("speed_m_s = 60.0\nheading_deg = 0\nfall_drag_area_m2 = 2.0", "give opening_altitude_m"),
        ("speed_m_s = 5.0\nheading_deg = 0", "below 20 m/s"),
        ("speed_kt = 900.0\nheading_deg = 0", "deployment.speed_kt"),
        ("speed_m_s = 60.0\nheading_deg = 0\nthrow_m = 3", "deployment.throw_m"),
    ],
)
def test_bad_deployment_tables_are_refused(tmp_path, deployment, expected):
    result = run_cli("plan", write(tmp_path, deployment))
    assert result.exit_code == 2, result.stdout
    assert expected in result.stderr and len(result.stderr.strip().splitlines()) == 1


def test_a_free_fall_without_drag_says_so(tmp_path):
    system = load_system(STANDARD)
    bare = system.__class__(**{**system.__dict__, "payload": system.payload.__class__(mass=2000.0)})
    with pytest.raises(InputError, match="drag area > 0"):
        deployment_phase(
            bare,
            calm(),
            RELEASE,
            DeploymentInputs(speed=60.0, heading=0.0, opening_altitude=RELEASE - 500.0),
        )


def test_the_lar_moves_with_the_deployment_shift(tmp_path):
    """With the deployment flown, the CARP is still inside the LAR, and release points 1 km
    outside it (the shift included) fail to reach the target."""
    import pymap3d

    wind = 'source = "constant"\nspeed_m_s = 15.0\ndirection_from_deg = 300.0'
    path = write(
        tmp_path, "speed_kt = 130.0\nheading_deg = 300.0\nopening_altitude_m = 6500.0", wind
    )
    p = plan(load_mission(path))
    assert np.hypot(*p.phase.shift) > 500.0
    lar = np.array(pymap3d.geodetic2ned(p.lar[:, 0], p.lar[:, 1], TARGET[2], *TARGET)).T[:, :2]
    assert float(p.margins(*p.release_ned[:2])) > 0.0  # the CARP
    theta = p.envelope.theta
    for k in (0, 45, 90, 135):
        out = lar[k] - 1000.0 * np.array([math.cos(theta[k]), math.sin(theta[k])])
        assert float(p.margins(*out)) == pytest.approx(-1000.0, abs=20.0)
        lat, lon, _ = pymap3d.ned2geodetic(out[0], out[1], 0.0, *TARGET)
        text = path.read_text().replace(
            "[release]\n", f"[release]\nlat = {float(lat)!r}\nlon = {float(lon)!r}\n"
        )
        (tmp_path / "outside.toml").write_text(text)
        assert not plan(load_mission(tmp_path / "outside.toml")).reachable


def test_the_exports_place_the_carp_and_footprint_with_the_shift(tmp_path):
    from ramair.mission.export import geojson

    p = plan(load_mission(write(tmp_path, "speed_kt = 130.0\nheading_deg = 90.0")))
    assert np.hypot(*p.phase.shift) > 300.0
    features = {f["properties"]["kind"]: f for f in geojson(p)["features"]}
    lon, lat = features["carp"]["geometry"]["coordinates"][:2]
    assert (lat, lon) == pytest.approx((p.carp.lat, p.carp.lon), abs=1e-9)
    assert p.footprint_centre == pytest.approx(p.release_ned[:2] + p.phase.shift + p.drift)
    assert p.carp_ned[:2] == pytest.approx(p.release_ned[:2])  # released at the CARP


def test_a_free_fall_too_fast_for_the_opening_model_says_what_to_do(system):
    from ramair.errors import AnalysisError

    spec = DeploymentInputs(speed=60.0, heading=0.0, opening_altitude=1000.0, fall_drag_area=0.3)
    with pytest.raises(AnalysisError, match=r"reaches \d+ m/s .* open higher, or give a larger"):
        deployment_phase(system, Environment(), 14000.0, spec)


def test_settling_flown_in_pieces_ends_where_one_long_run_does(system, monkeypatch):
    """The settling stops once the glide has held the band for SETTLED_HOLD s; flown in
    pieces from each piece's last state it repeats one long run's steps, so the end of
    the settling is the same to the last bit as flying all of SETTLING_LIMIT at once."""
    env = Environment(wind=WindProfile(np.array([0.0, 9000.0]), np.array([[5, 2, 0], [30, -8, 0]])))
    args = (system, env, 6000.0, 50.0, math.radians(60.0), math.radians(30.0))
    import ramair.dynamics.integrate as integrate

    flown, simulate = [], integrate.simulate

    def counting(model, x, duration, **kw):
        flown.append(duration)
        return simulate(model, x, duration, **kw)

    monkeypatch.setattr(integrate, "simulate", counting)
    early = dep.settling(*args)
    # settled at 25.8 s, held for SETTLED_HOLD: three pieces of 30 s instead of 240 s
    assert sum(flown) == pytest.approx(90.0) and early.time == pytest.approx(25.8)
    monkeypatch.setattr(dep, "SETTLING_CHUNK", dep.SETTLING_LIMIT)
    monkeypatch.setattr(dep, "SETTLED_HOLD", math.inf)
    long = dep.settling(*args)
    assert early.time == long.time and early.altitude == long.altitude
    np.testing.assert_array_equal(early.drift, long.drift)
    np.testing.assert_array_equal(early.glide, long.glide)
