"""Forecast files (netCDF on pressure levels) as a wind source: written here from a known
analytic field, read back at the drop zone, and planned on."""

from __future__ import annotations

import math
import os
import re
import signal
import sys
import time

import numpy as np
import pytest
import xarray as xr
from scipy.integrate import quad

from ramair.environment.wind import geometric_height, read_forecast
from ramair.errors import InputError
from ramair.mission import load_mission, plan
from ramair.steady.trim import trim
from tests.conftest import run_cli
from tests.mission.test_plan import STANDARD, TARGET, mission_file

LEVELS = np.array([1000.0, 925.0, 850.0, 700.0, 500.0, 400.0, 300.0, 250.0, 200.0])  # hPa
LATS = np.array([34.0, 34.5, 35.0, 35.5, 36.0])
LONS = np.array([-98.0, -97.5, -97.0])
TIMES = np.array(["2026-12-15T12:00", "2026-12-15T18:00"], dtype="datetime64[ns]")


def field(level_hpa, lat, lon, hours):
    """The analytic field: a warm column (ISA + 8 K), geopotential height from it, a wind
    that grows with height and varies linearly in latitude, longitude and time."""
    p = level_hpa * 100.0
    t = 288.15 + 8.0 - 0.0065 * 44330.8 * (1 - (p / 101325.0) ** 0.190263)
    t = np.maximum(t, 216.65 + 8.0)
    gh = 44330.8 * (1 - (p / 101325.0) ** 0.190263) * (t / (t - 8.0)) ** 0.5
    u = 5.0 + 0.003 * gh + 2.0 * (lat - 35.0) + 0.5 * hours / 6.0
    v = 2.0 - 0.001 * gh + 1.0 * (lon + 97.5)
    q = 0.008 * (p / 101325.0) ** 3
    return t, gh, u, v, q


def write_forecast(path, drop=()):
    p, la, lo = np.meshgrid(LEVELS, LATS, LONS, indexing="ij")
    data = {k: [] for k in ("t", "gh", "u", "v", "q")}
    for hours in (0.0, 6.0):
        t, gh, u, v, q = field(p, la, lo, hours)
        for k, arr in zip(data, (t, gh, u, v, q), strict=True):
            data[k].append(arr)
    dims = ("time", "isobaricInhPa", "latitude", "longitude")
    ds = xr.Dataset(
        {k: (dims, np.stack(vals)) for k, vals in data.items() if k not in drop},
        coords={"time": TIMES, "isobaricInhPa": LEVELS, "latitude": LATS, "longitude": LONS},
    )
    ds.to_netcdf(path)
    return path


def write_forecast_grib(path):
    """The same field as GRIB2 messages written with eccodes: one message per field, level
    and step, on a 0…360 longitude grid listed north to south as GRIB files are."""
    eccodes = pytest.importorskip("eccodes")
    la, lo = np.meshgrid(LATS[::-1], LONS, indexing="ij")
    with open(path, "wb") as f:
        for step, hours in ((0, 0.0), (6, 6.0)):
            for level in LEVELS:
                values = field(level, la, lo, hours)
                for short_name, grid in zip(("t", "gh", "u", "v", "q"), values, strict=True):
                    keys = {
                        "stepUnits": 1,
                        "forecastTime": step,
                        "typeOfLevel": "isobaricInhPa",
                        "level": int(level),
                        "shortName": short_name,
                        "bitsPerValue": 24,
                    }
                    f.write(_one_message(eccodes, keys, np.broadcast_to(grid, la.shape)))
    return path


def test_the_forecast_at_the_drop_zone_is_the_field_there(tmp_path):
    path = write_forecast(tmp_path / "fc.nc")
    s = read_forecast(path, TARGET[0], TARGET[1], "2026-12-15T15:00")
    t, gh, u, v, q = field(LEVELS, TARGET[0], TARGET[1], 3.0)
    assert s.pressure == pytest.approx(LEVELS * 100.0)
    assert s.altitude == pytest.approx(geometric_height(gh), rel=1e-9)
    assert s.temperature == pytest.approx(t, rel=1e-9)
    assert s.wind.velocity[:, 1] == pytest.approx(u, rel=1e-6)  # east
    assert s.wind.velocity[:, 0] == pytest.approx(v, rel=1e-6, abs=1e-9)  # north
    # the density of the forecast's air: p/(R·T_v) with T_v from q
    from ramair.environment.atmosphere import SoundingAtmosphere

    air = SoundingAtmosphere.from_levels(s.altitude, s.pressure, s.temperature, s.dew_point)
    r = q / (1 - q)
    tv = t * (1 + r / 0.622) / (1 + r)
    expected = LEVELS * 100.0 / (287.05287 * tv)
    assert air.density(s.altitude) == pytest.approx(expected, rel=0.005)


def test_a_plan_in_the_forecast_drifts_as_its_integral(tmp_path):
    write_forecast(tmp_path / "fc.nc")
    wind = 'source = "forecast"\nfile = "fc.nc"\ntime = "2026-12-15T12:00"'
    mission = load_mission(mission_file(tmp_path, wind))
    p = plan(mission)
    _, gh, u, v, _ = field(LEVELS, TARGET[0], TARGET[1], 0.0)
    z = geometric_height(gh)
    sys_trim = trim(mission.system, 0.0, 0.0)

    def w(a):
        return sys_trim.w * math.sqrt(sys_trim.density / float(mission.environment.density(a)))

    top = 35000 * 0.3048 - 300.0
    for k, comp in ((0, v), (1, u)):
        expected, _ = quad(
            lambda a, c=comp: np.interp(a, z, c) / w(a),
            TARGET[2],
            top,
            points=list(z[(z > TARGET[2]) & (z < top)]),
            limit=400,
        )
        assert p.drift[k] == pytest.approx(expected, rel=0.005)
    assert STANDARD.exists()


@pytest.mark.parametrize(
    ("drop", "extra", "expected"),
    [
        (("u",), 'time = "2026-12-15T12:00"', "no u field"),
        ((), 'time = "2026-12-16T12:00"', "outside the file"),
        ((), "", "several times"),
    ],
)
def test_bad_forecasts_say_what_is_missing(tmp_path, drop, extra, expected):
    write_forecast(tmp_path / "fc.nc", drop)
    wind = f'source = "forecast"\nfile = "fc.nc"\n{extra}'
    result = run_cli("plan", mission_file(tmp_path, wind))
    assert result.exit_code == 2, result.stderr
    assert expected in result.stderr and "fc.nc" in result.stderr


def test_a_drop_zone_outside_the_grid_is_refused(tmp_path):
    path = write_forecast(tmp_path / "fc.nc")
    result = run_cli(
        "plan",
        mission_file(tmp_path, 'source = "forecast"\nfile = "fc.nc"\ntime = "2026-12-15T12:00"'),
    )
    assert result.exit_code == 0, result.stderr  # the target itself lies inside
    with pytest.raises(InputError, match="outside the grid"):
        read_forecast(path, 40.0, -97.44, "2026-12-15T12:00")


def test_grib_and_netcdf_give_the_same_plan(tmp_path):
    pytest.importorskip("eccodes")
    write_forecast(tmp_path / "fc.nc")
    write_forecast_grib(tmp_path / "fc.grib2")
    plans = {}
    for name in ("fc.nc", "fc.grib2"):
        wind = f'source = "forecast"\nfile = "{name}"\ntime = "2026-12-15T15:00"'
        plans[name] = plan(load_mission(mission_file(tmp_path, wind)))
    nc, grib = plans["fc.nc"], plans["fc.grib2"]
    # 24-bit packing of the GRIB values: a few mm of drift over the whole descent
    assert grib.drift == pytest.approx(nc.drift, abs=0.05)
    assert grib.release_ned == pytest.approx(nc.release_ned, abs=0.05)
    assert grib.margin == pytest.approx(nc.margin, abs=0.05)
    assert not list(tmp_path.glob("*.idx"))  # no index file left beside the user's data


def _crash():
    os.kill(os.getpid(), signal.SIGSEGV)


def _hang():
    time.sleep(60)


def test_a_decoder_that_crashes_or_hangs_ends_in_an_input_error(tmp_path, monkeypatch):
    from ramair.environment import grib

    path = tmp_path / "fc.grib2"
    path.write_bytes(b"GRIB")
    with pytest.raises(InputError, match="crashed on it"):
        grib.decode_isolated(_crash, (), path, "wind.file")
    monkeypatch.setattr(grib, "DECODE_SECONDS", 0.5)
    start = time.perf_counter()
    with pytest.raises(InputError, match="took over"):
        grib.decode_isolated(_hang, (), path, "wind.file")
    assert time.perf_counter() - start < 10


@pytest.mark.parametrize(
    ("damage", "expected"),
    [
        (lambda b: b[: len(b) // 2 + 20], "GRIB message 46: says it is 179 bytes long"),
        (lambda b: b[:-4] + b"7776", "GRIB message 90: does not end with 7777"),
        (lambda b: b"junk" + b, "byte 0 should begin a GRIB message"),
        (lambda b: b"", "is empty"),
        (lambda b: b[:16] + bytes(4) + b[20:], "GRIB message 1: section 1 at byte 16"),
        (lambda b: b[:67] + (9).to_bytes(4, "big") + b[71:], "grid is 9 × 5 points"),
    ],
)
def test_damaged_grib_files_are_refused_before_decoding(tmp_path, damage, expected):
    pytest.importorskip("eccodes")
    valid = write_forecast_grib(tmp_path / "valid.grib2").read_bytes()
    (tmp_path / "fc.grib2").write_bytes(damage(valid))
    wind = 'source = "forecast"\nfile = "fc.grib2"\ntime = "2026-12-15T12:00"'
    result = run_cli("plan", mission_file(tmp_path, wind))
    assert result.exit_code == 2, result.stderr
    assert re.search(expected, result.stderr) and "fc.grib2" in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1


def test_grib_without_eccodes_says_how_to_get_it(tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "eccodes", None)
    path = tmp_path / "fc.grib2"
    path.write_bytes(b"GRIB")
    with pytest.raises(InputError, match=r"pip install 'ramair\[grib\]'"):
        read_forecast(path, 35.0, -97.4)


def _one_message(eccodes, keys: dict, values) -> bytes:
    h = eccodes.codes_grib_new_from_samples("regular_ll_pl_grib2")
    base = {
        "Ni": LONS.size,
        "Nj": LATS.size,
        "latitudeOfFirstGridPointInDegrees": LATS[-1],
        "latitudeOfLastGridPointInDegrees": LATS[0],
        "longitudeOfFirstGridPointInDegrees": LONS[0] + 360.0,
        "longitudeOfLastGridPointInDegrees": LONS[-1] + 360.0,
        "iDirectionIncrementInDegrees": 0.5,
        "jDirectionIncrementInDegrees": 0.5,
        "dataDate": 20261215,
        "dataTime": 1200,
    }
    eccodes.codes_set_key_vals(h, {**base, **keys})
    grid = np.broadcast_to(np.asarray(values, dtype=float), (LATS.size, LONS.size))
    eccodes.codes_set_values(h, np.ravel(grid))
    try:
        return eccodes.codes_get_message(h)
    finally:
        eccodes.codes_release(h)


def test_grib_messages_the_plan_does_not_need_are_passed_over(tmp_path):
    eccodes = pytest.importorskip("eccodes")
    path = write_forecast_grib(tmp_path / "fc.grib2")
    before = read_forecast(path, TARGET[0], TARGET[1], "2026-12-15T15:00")
    surface = _one_message(eccodes, {"typeOfLevel": "surface", "shortName": "t"}, 999.0)
    other = _one_message(eccodes, {"typeOfLevel": "isobaricInhPa", "level": 500,
                                   "shortName": "w"}, 5.0)  # fmt: skip
    path.write_bytes(surface + path.read_bytes() + other)
    after = read_forecast(path, TARGET[0], TARGET[1], "2026-12-15T15:00")
    assert after.temperature == pytest.approx(before.temperature, rel=1e-12)
    assert after.wind.velocity == pytest.approx(before.wind.velocity, rel=1e-12)
    twice = _one_message(
        eccodes, {"typeOfLevel": "isobaricInhPa", "level": 500, "shortName": "u"}, 1.0
    )
    path.write_bytes(path.read_bytes() + twice)
    with pytest.raises(InputError, match=r"holds u at 500 hPa for 2026-12-15T12:00.* twice"):
        read_forecast(path, TARGET[0], TARGET[1], "2026-12-15T15:00")
    with pytest.raises(
        InputError, match=r"the drop zone's lat 40 lies outside the grid \(34 to 36\)"
    ):
        read_forecast(write_forecast_grib(tmp_path / "b.grib2"), 40.0, -97.44, "2026-12-15T15:00")


def _global_grib(path, eccodes, lons_first=0.0, ni=360, grids=None):
    """A 1° global (or partial) grid at 50–52° N: u = 10 + cos(lon), the rest uniform."""
    lo = lons_first + np.arange(ni) * 1.0
    with open(path, "wb") as f:
        for level, gh in ((1000.0, 100.0), (500.0, 5500.0)):
            for name, value in (("t", 280.0), ("gh", gh), ("v", 0.0), ("u", None)):
                n_i = ni if grids is None else grids.get(name, ni)
                h = eccodes.codes_grib_new_from_samples("regular_ll_pl_grib2")
                eccodes.codes_set_key_vals(h, {
                    "Ni": n_i, "Nj": 3,
                    "latitudeOfFirstGridPointInDegrees": 52.0,
                    "latitudeOfLastGridPointInDegrees": 50.0,
                    "longitudeOfFirstGridPointInDegrees": lons_first,
                    "longitudeOfLastGridPointInDegrees": (lons_first + n_i - 1) % 360.0,
                    "iDirectionIncrementInDegrees": 1.0, "jDirectionIncrementInDegrees": 1.0,
                    "dataDate": 20261215, "dataTime": 1200, "typeOfLevel": "isobaricInhPa",
                    "level": int(level), "shortName": name, "bitsPerValue": 24,
                })  # fmt: skip
                grid = (
                    np.broadcast_to(10.0 + np.cos(np.radians(lo[:n_i])), (3, n_i))
                    if value is None
                    else np.full((3, n_i), value)
                )
                eccodes.codes_set_values(h, np.ravel(grid))
                f.write(eccodes.codes_get_message(h))
                eccodes.codes_release(h)
    return path


def test_grib_longitudes_wrap_round_the_globe(tmp_path):
    eccodes = pytest.importorskip("eccodes")
    path = _global_grib(tmp_path / "global.grib2", eccodes)
    # London, −0.13°: between the grid's last column (359°) and its first (0° = 360°)
    s = read_forecast(path, 51.5, -0.13)
    f = (359.87 - 359.0) / 1.0
    expected = 10.0 + (1 - f) * np.cos(np.radians(359.0)) + f * np.cos(np.radians(0.0))
    assert s.wind.velocity[:, 1] == pytest.approx(expected, rel=1e-6)
    # a grid from 350° across 0° to 10°: a drop zone at 0.3° lies inside it
    part = _global_grib(tmp_path / "part.grib2", eccodes, lons_first=350.0, ni=21)
    s = read_forecast(part, 51.5, 0.3)
    expected = 10.0 + 0.7 * np.cos(np.radians(0.0)) + 0.3 * np.cos(np.radians(1.0))
    assert s.wind.velocity[:, 1] == pytest.approx(expected, rel=1e-6)


def test_grib_fields_on_different_grids_are_refused(tmp_path):
    eccodes = pytest.importorskip("eccodes")
    path = _global_grib(tmp_path / "mixed.grib2", eccodes, lons_first=350.0, ni=21,
                        grids={"u": 11})  # fmt: skip
    with pytest.raises(InputError, match="on another grid"):
        read_forecast(path, 51.5, 0.3)


def test_a_single_time_file_is_not_used_for_another_day(tmp_path):
    eccodes = pytest.importorskip("eccodes")
    path = _global_grib(tmp_path / "one.grib2", eccodes)  # valid 2026-12-15 12:00
    assert read_forecast(path, 51.5, -0.13, "2026-12-15T14:00").altitude.size == 2
    with pytest.raises(InputError, match=r"holds one time, 2026-12-15T12:00.* 24 h from it"):
        read_forecast(path, 51.5, -0.13, "2026-12-16T12:00")
