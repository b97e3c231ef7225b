"""§1 release planning: footprint, drift, CARP and margin against independent integrals;
the wind and frame conventions; out-of-reach and no-penetration; malformed wind files."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pymap3d
import pytest
from ambiance import Atmosphere
from scipy.integrate import quad

from ramair.environment import GeodeticPoint
from ramair.environment.wind import KNOT, from_meteorological, to_meteorological
from ramair.frames import geodetic_to_ned, ned_to_geodetic
from ramair.mission import load_mission, plan
from ramair.mission.export import geojson
from ramair.steady.trim import trim
from ramair.system import load_system
from tests.conftest import EXAMPLES, example, run_cli

STANDARD = example("standard-300m2")
TARGET = (35.18, -97.44, 345.0)
FT = 0.3048


def mission_file(folder: Path, wind: str = 'source = "none"', release: str = "", **extra) -> Path:
    """A mission for the standard system over TARGET released at 35,000 ft."""
    text = (
        f'name = "test"\nsystem = "{STANDARD}"\n'
        + "".join(f"{k} = {v}\n" for k, v in extra.items())
        + f"[target]\nlat = {TARGET[0]}\nlon = {TARGET[1]}\nelevation_m = {TARGET[2]}\n"
        + f"[release]\naltitude_ft = 35000.0\n{release}\n"
        + "[deployment]\nheight_loss_m = 300.0\n[approach]\nheight_m = 100.0\n"
        + f"[wind]\n{wind}\n"
    )
    path = folder / "mission.toml"
    path.write_text(text)
    return path


def independent_w(altitude: float) -> float:
    """w of the standard system's zero-brake trim at `altitude` from ambiance's density
    directly: w ∝ 1/√ρ (eq 13), the trim at sea level giving the constant."""
    t = trim(load_system(STANDARD), 0.0, 0.0)
    return t.w * math.sqrt(t.density / float(Atmosphere(altitude).density[0]))


# --- calm air -------------------------------------------------------------------------------
def test_calm_35000_ft_20_km_offset_footprint_is_h_m_times_L_over_D(tmp_path):
    origin = GeodeticPoint(*TARGET)
    lat, lon, _ = pymap3d.ned2geodetic(20_000.0, 0.0, 0.0, *TARGET)
    p = plan(
        load_mission(mission_file(tmp_path, release=f"lat = {float(lat)!r}\nlon = {float(lon)!r}"))
    )
    h_m = 35000 * FT - TARGET[2] - 300.0 - 100.0
    L_D = trim(load_system(STANDARD), 0.0, 0.0).L_D
    assert p.manoeuvre_height == pytest.approx(h_m, abs=1e-6)
    assert p.footprint_radius == pytest.approx(h_m * L_D, rel=0.01)
    assert np.hypot(*geodetic_to_ned(lat, lon, TARGET[2], origin)[:2]) == pytest.approx(
        20_000, abs=1
    )
    assert p.reachable and p.margin == pytest.approx(p.footprint_radius - 20_000.0, abs=2.0)
    assert np.allclose(p.drift, 0.0)


# --- uniform wind ---------------------------------------------------------------------------
@pytest.mark.parametrize(("direction", "sign_n", "sign_e"), [(270.0, 0, 1), (0.0, -1, 0)])
def test_uniform_wind_drift_is_the_integral_of_v_over_w(tmp_path, direction, sign_n, sign_e):
    speed = 10.0
    wind = f'source = "constant"\nspeed_m_s = {speed}\ndirection_from_deg = {direction}'
    p = plan(load_mission(mission_file(tmp_path, wind)))
    bottom, top = TARGET[2], 35000 * FT - 300.0
    expected, _ = quad(lambda h: speed / independent_w(h), bottom, top, limit=200)
    assert np.hypot(*p.drift) == pytest.approx(expected, rel=0.005)
    # a west wind (from 270°) drifts east and moves the CARP west; a north wind drifts south
    assert np.sign(np.round(p.drift, 6)).tolist() == [sign_n, sign_e]
    carp_ned = geodetic_to_ned(p.carp.lat, p.carp.lon, TARGET[2], GeodeticPoint(*TARGET))
    assert carp_ned[:2] == pytest.approx(-p.drift, abs=0.05)


# --- sheared profile, power law, sounding ---------------------------------------------------
def test_a_sheared_profile_drifts_as_its_numerical_integral(tmp_path):
    (tmp_path / "shear.csv").write_text(
        "altitude_m,speed_m_s,direction_from_deg\n0,5,180\n3000,20,240\n8000,40,270\n12000,30,280\n"
    )
    p = plan(load_mission(mission_file(tmp_path, 'source = "profile"\nfile = "shear.csv"')))
    h = [0.0, 3000.0, 8000.0, 12000.0]

    # the components are interpolated linearly in altitude (not speed and direction)
    comps = from_meteorological([5.0, 20.0, 40.0, 30.0], [180.0, 240.0, 270.0, 280.0])

    def v(alt, k):
        return np.interp(alt, h, comps[:, k])

    top = 35000 * FT - 300.0
    for k in (0, 1):
        expected, _ = quad(
            lambda a, k=k: v(a, k) / independent_w(a),
            TARGET[2],
            top,
            points=[3000.0, 8000.0],
            limit=200,
        )
        assert p.drift[k] == pytest.approx(expected, rel=0.005)


def test_a_power_law_drifts_as_its_numerical_integral(tmp_path):
    wind = (
        'source = "power-law"\nspeed_m_s = 6.0\nreference_height_m = 10.0\nexponent = 0.143\n'
        "direction_from_deg = 270.0"
    )
    p = plan(load_mission(mission_file(tmp_path, wind)))
    top = 35000 * FT - 300.0

    def speed(alt):
        z = max(alt - TARGET[2], 1.0)
        return 6.0 * (z / 10.0) ** 0.143

    expected, _ = quad(lambda a: speed(a) / independent_w(a), TARGET[2], top, limit=400)
    assert p.drift[1] == pytest.approx(expected, rel=0.005)
    assert abs(p.drift[0]) < 1e-6 * abs(p.drift[1])


SOUNDING = EXAMPLES / "missions" / "norman-sounding.txt"


def _sounding_columns() -> np.ndarray:
    """PRES, HGHT, TEMP, DWPT, DRCT, SKNT of the shipped sounding, read here by hand."""
    rows = []
    for line in SOUNDING.read_text().splitlines():
        cells = [line[i : i + 7].strip() for i in range(0, 77, 7)]
        if len(cells) == 11 and all(cells[j] for j in (0, 1, 2, 3, 6, 7)):
            try:
                rows.append([float(cells[j]) for j in (0, 1, 2, 3, 6, 7)])
            except ValueError:
                continue
    return np.array(rows)


def test_a_sounding_gives_its_wind_and_its_density(tmp_path):
    mission = load_mission(EXAMPLES / "missions" / "standard-25000ft.toml")
    p = plan(mission)
    cols = _sounding_columns()
    R = 6_356_766.0
    z = R * cols[:, 1] / (R - cols[:, 1])
    top = 25000 * FT - 300.0
    # the wind: components interpolated linearly in geometric height
    vel = from_meteorological(cols[:, 5] * KNOT, cols[:, 4])
    rho_s = mission.environment.density

    def w(alt):  # w scales with the sounding's density
        t = trim(mission.system, 0.0, 0.0)
        return t.w * math.sqrt(t.density / float(rho_s(alt)))

    for k in (0, 1):
        expected, _ = quad(
            lambda a, k=k: np.interp(a, z, vel[:, k]) / w(a),
            TARGET[2],
            top,
            points=list(z[(z > TARGET[2]) & (z < top)]),
            limit=400,
        )
        assert p.drift[k] == pytest.approx(expected, rel=0.005)
    # the density: p/(R·T_v) at a level, computed here from the file's own numbers
    level = 5
    t_c, td_c, pres = cols[level, 2], cols[level, 3], cols[level, 0] * 100
    e = 611.2 * math.exp(17.67 * td_c / (td_c + 243.5))
    r = 0.622 * e / (pres - e)
    tv = (t_c + 273.15) * (1 + r / 0.622) / (1 + r)
    assert rho_s(z[level]) == pytest.approx(pres / (287.05287 * tv), rel=1e-6)
    # a hot, humid day (ISA + 10 K at the ground): lighter than ISA by the ratio of p/T_v
    t0, td0, p0 = cols[0, 2], cols[0, 3], cols[0, 0] * 100
    e0 = 611.2 * math.exp(17.67 * td0 / (td0 + 243.5))
    r0 = 0.622 * e0 / (p0 - e0)
    tv0 = (t0 + 273.15) * (1 + r0 / 0.622) / (1 + r0)
    isa = Atmosphere(z[0])
    expected = (p0 / float(isa.pressure[0])) * (float(isa.temperature[0]) / tv0)
    assert rho_s(z[0]) / float(isa.density[0]) == pytest.approx(expected, rel=1e-3)
    assert 0.95 < expected < 0.975  # about 4 % lighter: +10 K and the moisture


# --- conventions ----------------------------------------------------------------------------
def test_meteorological_and_components_round_trip():
    rng = np.random.default_rng(1)
    speed, direction = rng.uniform(0.1, 60, 200), rng.uniform(0, 360, 200)
    s, d = to_meteorological(from_meteorological(speed, direction))
    assert s == pytest.approx(speed, rel=1e-12)
    assert np.abs((d - direction + 180) % 360 - 180).max() < 1e-9
    assert from_meteorological(10.0, 270.0)[1] == pytest.approx(10.0)  # a west wind blows east


def test_ned_and_geodetic_round_trip_to_a_millimetre_over_50_km():
    origin = GeodeticPoint(*TARGET)
    rng = np.random.default_rng(2)
    ned = rng.uniform(-50_000, 50_000, (50, 3)) * [1, 1, 0.2]
    lat, lon, alt = ned_to_geodetic(ned, origin)
    back = geodetic_to_ned(lat, lon, alt, origin)
    assert np.abs(back - ned).max() < 1e-3


def test_geojson_points_land_at_lon_lat(tmp_path):
    p = plan(
        load_mission(
            mission_file(tmp_path, 'source = "constant"\nspeed_m_s = 10\ndirection_from_deg = 270')
        )
    )
    features = {f["properties"]["kind"]: f for f in geojson(p)["features"]}
    lon, lat, _ = features["target"]["geometry"]["coordinates"]
    assert (lat, lon) == pytest.approx(TARGET[:2], abs=1e-9)
    lon, lat, _ = features["carp"]["geometry"]["coordinates"]
    assert (lat, lon) == pytest.approx((p.carp.lat, p.carp.lon), abs=1e-9)
    assert lon < TARGET[1]  # west of the target, upwind of a west wind
    ring = features["footprint"]["geometry"]["coordinates"][0]
    assert ring[0] == ring[-1] and all(-180 <= x <= 180 and -90 <= y <= 90 for x, y in ring)


# --- out of reach, no penetration -----------------------------------------------------------
def test_a_target_out_of_reach_says_so_with_the_shortfall(tmp_path):
    lat, lon, _ = pymap3d.ned2geodetic(50_000.0, 0.0, 0.0, *TARGET)
    path = mission_file(tmp_path, release=f"lat = {float(lat)!r}\nlon = {float(lon)!r}")
    p = plan(load_mission(path))
    assert not p.reachable and p.margin == pytest.approx(p.footprint_radius - 50_000, abs=2.0)
    result = run_cli("plan", path)
    assert result.exit_code == 0
    assert f"out of reach: {-p.margin:.0f} m short" in result.stderr


def test_a_jet_faster_than_the_canopy_is_a_no_penetration_band(tmp_path):
    (tmp_path / "jet.csv").write_text(
        "altitude_m,speed_m_s,direction_from_deg\n0,5,270\n7000,10,270\n8000,70,270\n"
        "9000,70,270\n10000,10,270\n"
    )
    p = plan(load_mission(mission_file(tmp_path, 'source = "profile"\nfile = "jet.csv"')))
    ((bottom, top),) = p.no_penetration
    u = p.table.u
    h = p.table.altitude
    assert np.interp(bottom, h, u) == pytest.approx(
        np.interp(bottom, h, p.table.wind_speed), rel=1e-3
    )
    assert 7000 < bottom < 8000 and 9000 < top < 10000
    data = json.loads(run_cli("plan", tmp_path / "mission.toml", "--json").stdout)
    assert data["no_penetration"] == [
        {"bottom_m": pytest.approx(bottom), "top_m": pytest.approx(top)}
    ]


# --- malformed files ------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("csv", "expected"),
    [
        ("altitude_m,speed_m_s,direction_from_deg\n0,5,270\n1000,x,270\n", "line 3"),
        ("altitude_m,speed_m_s,direction_from_deg\n0,5,270\n0,6,270\n", "line 3"),
        ("altitude_m,speed_m_s,direction_from_deg\n1000,5,270\n0,6,270\n", "must rise"),
        ("altitude_m,speed_m_s,direction_from_deg\n0,5,270\n1000,6,400\n", "direction"),
        ("altitude_m,speed\n0,5\n1000,6\n", "needs speed_m_s"),
    ],
)
def test_malformed_profiles_name_the_file_and_row(tmp_path, csv, expected):
    (tmp_path / "bad.csv").write_text(csv)
    result = run_cli("plan", mission_file(tmp_path, 'source = "profile"\nfile = "bad.csv"'))
    assert result.exit_code == 2
    line = result.stderr.strip().splitlines()[-1]
    assert line.startswith("ramair: error: wind.file") and "bad.csv" in line and expected in line


def test_a_sounding_without_wind_is_refused(tmp_path):
    text = SOUNDING.read_text().replace("DRCT", "XXXX")
    (tmp_path / "s.txt").write_text(text)
    wind = 'source = "sounding"\nfile = "s.txt"'
    result = run_cli("plan", mission_file(tmp_path, wind))
    assert result.exit_code == 2 and "no wind columns" in result.stderr and "s.txt" in result.stderr


def test_plan_writes_its_files_and_the_plot(tmp_path):
    m = EXAMPLES / "missions" / "standard-25000ft.toml"
    files = {k: tmp_path / f"plan.{k}" for k in ("geojson", "kml", "csv", "png")}
    result = run_cli(
        "plan",
        m,
        "--geojson",
        files["geojson"],
        "--kml",
        files["kml"],
        "--csv",
        files["csv"],
        "--plot",
        files["png"],
    )
    assert result.exit_code == 0, result.stderr
    assert json.loads(files["geojson"].read_text())["type"] == "FeatureCollection"
    assert "<kml" in files["kml"].read_text()
    assert files["csv"].read_text().startswith("altitude_m,density")
    assert files["png"].stat().st_size > 20_000


def test_the_log_law_and_power_law_meet_their_reference_speeds():
    from ramair.environment.wind import LogLaw, PowerLaw

    log = LogLaw(8.0, 10.0, 0.03, 270.0, ground=300.0)
    assert np.hypot(*log.at(310.0)[:2]) == pytest.approx(8.0, rel=1e-12)
    expected = 8.0 * math.log(1000.0 / 0.03) / math.log(10.0 / 0.03)
    assert np.hypot(*log.at(1300.0)[:2]) == pytest.approx(expected, rel=1e-12)
    power = PowerLaw(6.0, 10.0, 1 / 7, 0.0, ground=0.0)
    assert power.at(640.0)[0] == pytest.approx(-6.0 * 64 ** (1 / 7), rel=1e-12)  # from the north


def test_a_hot_isa_day_is_in_hydrostatic_balance():
    from scipy.integrate import solve_ivp

    from ramair.environment.atmosphere import StandardAtmosphere

    dT, R = 20.0, 287.05287

    def dp(z, p):  # dp/dz = −p·g(z)/(R·T), T = T_ISA + ΔT, g falling with height
        g = 9.80665 * (6_356_766.0 / (6_356_766.0 + z)) ** 2
        return -p * g / (R * (float(Atmosphere(z).temperature[0]) + dT))

    sol = solve_ivp(dp, [0.0, 10_668.0], [101_325.0], rtol=1e-10, atol=1e-6, dense_output=True)
    hot = StandardAtmosphere(dT)
    for z in (0.0, 3000.0, 10_668.0):
        expected = sol.sol(z)[0] / (R * (float(Atmosphere(z).temperature[0]) + dT))
        assert hot.density(z) == pytest.approx(expected, rel=1e-6)
    # at sea level the pressure is ISA's, so the density falls as T: 288.15/308.15
    assert hot.density(0.0) / float(Atmosphere(0.0).density[0]) == pytest.approx(
        288.15 / 308.15, rel=1e-9
    )
    # aloft the warm column holds more air above each height: denser than ISA at 35,000 ft
    assert hot.density(10_668.0) > float(Atmosphere(10_668.0).density[0])


def test_profile_and_sounding_details(tmp_path):
    (tmp_path / "both.csv").write_text(
        "altitude_m,speed_m_s,direction_from_deg,north_m_s,east_m_s\n0,5,270,0,5\n9000,6,270,0,6\n"
    )
    result = run_cli("plan", mission_file(tmp_path, 'source = "profile"\nfile = "both.csv"'))
    assert result.exit_code == 2 and "not both" in result.stderr
    # a newer listing gives the speed in m/s (SPED): the same wind as the knots of SKNT
    text = SOUNDING.read_text()
    lines = text.splitlines()
    header = next(k for k, ln in enumerate(lines) if ln.split()[:2] == ["PRES", "HGHT"])
    out = []
    for k, ln in enumerate(lines):
        if k == header:
            ln = ln.replace("SKNT", "SPED")
        elif k > header + 2 and len(ln) >= 56 and ln[49:56].strip():
            try:
                ln = ln[:49] + f"{float(ln[49:56]) * KNOT:7.2f}" + ln[56:]
            except ValueError:
                pass
        out.append(ln)
    (tmp_path / "sped.txt").write_text("\n".join(out) + "\n")
    from ramair.environment.wind import read_wyoming

    a, b = read_wyoming(SOUNDING), read_wyoming(tmp_path / "sped.txt")
    assert b.wind.velocity == pytest.approx(a.wind.velocity, abs=0.01)
    lines = text.splitlines()
    row = next(
        k
        for k, ln in enumerate(lines)
        if ln[42:49].strip() and ln[:7].strip()[:1].isdigit() and k > header + 2
    )
    lines[row] = lines[row][:42] + "    450" + lines[row][49:]
    (tmp_path / "bad.txt").write_text("\n".join(lines) + "\n")
    result = run_cli("plan", mission_file(tmp_path, 'source = "sounding"\nfile = "bad.txt"'))
    assert result.exit_code == 2 and f"line {row + 1}" in result.stderr, result.stderr


def test_a_release_point_far_beyond_any_glide_is_refused(tmp_path):
    result = run_cli("plan", mission_file(tmp_path, release="lat = -35.18\nlon = 82.56"))
    assert result.exit_code == 2 and "km from the target" in result.stderr


def test_the_cone_rings_move_upwind_with_height_and_the_geometry_is_well_formed(tmp_path):
    from ramair.mission.export import kml_text, rings

    wind = 'source = "constant"\nspeed_m_s = 10\ndirection_from_deg = 270'
    p = plan(load_mission(mission_file(tmp_path, wind)))
    cone = rings(p)
    east = [r["centre"][1] for r in cone]
    assert east[0] < east[1] < east[2] < 0  # upwind (west) of the target, more so higher up
    top = cone[0]
    expected = -p.table.drift(TARGET[2], top["height_m"])[1]
    assert top["centre"][1] == pytest.approx(expected)
    ring = next(f for f in geojson(p)["features"] if f["properties"]["kind"] == "footprint")
    xy = np.array(ring["geometry"]["coordinates"][0])
    signed = 0.5 * np.sum(xy[:-1, 0] * xy[1:, 1] - xy[1:, 0] * xy[:-1, 1])
    assert signed > 0  # anticlockwise, RFC 7946 §3.1.6
    assert "<altitudeMode>absolute</altitudeMode>" in kml_text(p)


def test_a_lar_margin_beyond_the_reach_gives_no_lar_and_says_so(tmp_path):
    """`[plan] lar_margin_m` larger than the reachable set is deep: no LAR (a 180-vertex
    ring of crossed points was given before), and a warning saying why; a margin inside
    it gives a ring whose every point has the margin to spare."""
    from ramair.mission.release import LAR_TOLERANCE

    far = plan(load_mission(mission_file(tmp_path, extra_plan(45_000.0))))
    assert far.lar is None
    assert any("no launch acceptability region" in w for w in far.warnings)
    near = plan(load_mission(mission_file(tmp_path, extra_plan(1000.0))))
    assert near.lar is not None and len(near.lar) > 10
    inner = near.envelope.boundary(1000.0)
    assert np.min(near.envelope.margin_at(inner)) >= 1000.0 - LAR_TOLERANCE


def extra_plan(margin: float) -> str:
    return f'source = "none"\n[plan]\nlar_margin_m = {margin}'


def test_a_carp_beyond_the_tangent_plane_is_refused(tmp_path):
    """A wind that drifts the canopy over 200 km (the small system from 35,000 ft in
    100 m/s): the CARP
    would lie beyond the plane the plan is drawn on — refused with the distance, not
    placed there."""
    from ramair.errors import AnalysisError

    wind = 'source = "constant"\nspeed_m_s = 100.0\ndirection_from_deg = 270.0'
    path = mission_file(tmp_path, wind)
    small = STANDARD.parent / "small-36m2.toml"  # it sinks slowly: 2,000 s and more
    path.write_text(path.read_text().replace(str(STANDARD), str(small)))
    with pytest.raises(AnalysisError, match="beyond the 200 km"):
        plan(load_mission(path))


def test_a_deployment_speed_in_knots_is_named_as_written(tmp_path):
    """An error on the aircraft's speed names the key and the value the file gave
    (`speed_kt = 20`), not its conversion (`speed_m_s = 10.2888888889`)."""
    from ramair.errors import InputError

    path = mission_file(tmp_path)
    text = path.read_text().replace(
        "[deployment]\nheight_loss_m = 300.0", "[deployment]\nspeed_kt = 20.0\nheading_deg = 90.0"
    )
    path.write_text(text)
    with pytest.raises(InputError) as err:
        plan(load_mission(path))
    assert err.value.field == "deployment.speed_kt" and err.value.value == 20.0
    assert "kt" in str(err.value)
