"""Forecast files as the world writes them (`ramair.environment.forecast_cf`): read by their
CF units, refused in one line where they cannot be read or say what the air cannot be, and global
grids read across their seam. Each case is the analytic field of test_forecast written
another way; the sounding at the drop zone is the field's, or the file is refused naming
the field."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from ramair.environment.wind import read_forecast
from ramair.errors import InputError
from tests.mission.test_forecast import LATS, LEVELS, LONS, TIMES, field

TARGET = (35.18, -97.44)
WHEN = "2026-12-15T15:00"


def _dataset():
    p, la, lo = np.meshgrid(LEVELS, LATS, LONS, indexing="ij")
    data = {k: [] for k in ("t", "gh", "u", "v", "q")}
    for hours in (0.0, 6.0):
        for k, arr in zip(data, field(p, la, lo, hours), strict=True):
            data[k].append(arr)
    dims = ("time", "isobaricInhPa", "latitude", "longitude")
    return xr.Dataset(
        {k: (dims, np.stack(vals)) for k, vals in data.items()},
        coords={"time": TIMES, "isobaricInhPa": LEVELS, "latitude": LATS, "longitude": LONS},
    )


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    path = tmp_path_factory.mktemp("fc") / "plain.nc"
    _dataset().to_netcdf(path)
    return read_forecast(path, *TARGET, WHEN)


def _read(tmp_path, ds, name="fc.nc"):
    path = tmp_path / name
    ds.to_netcdf(path)
    return read_forecast(path, *TARGET, WHEN)


def test_units_are_read_from_the_file(tmp_path, reference):
    """Levels in Pa (as NCEP's THREDDS gives them), winds in knots, temperatures in °C and
    geopotential height stored as `z` in metres read as the same sounding as the plain
    file (it gave a ground density of 116 kg/m³, heights over g twice, knots as m/s)."""
    ds = _dataset()
    ds = ds.assign_coords(isobaricInhPa=LEVELS * 100.0)
    ds["isobaricInhPa"].attrs["units"] = "Pa"
    ds["u"] = ds["u"] / 0.514444
    ds["u"].attrs["units"] = "knots"
    ds["v"] = ds["v"] / 0.514444
    ds["v"].attrs["units"] = "kt"
    ds["t"] = ds["t"] - 273.15
    ds["t"].attrs["units"] = "degC"
    ds = ds.rename({"gh": "z"})
    ds["z"].attrs["units"] = "m"
    s = _read(tmp_path, ds)
    assert s.pressure == pytest.approx(reference.pressure)
    assert s.altitude == pytest.approx(reference.altitude, rel=1e-9)
    assert s.temperature == pytest.approx(reference.temperature, rel=1e-9)
    assert s.wind.velocity == pytest.approx(reference.wind.velocity, rel=1e-5, abs=1e-6)


def test_geopotential_in_m2_s2_is_divided_by_g_once(tmp_path, reference):
    ds = _dataset()
    ds = ds.rename({"gh": "z"})
    ds["z"] = ds["z"] * 9.80665
    ds["z"].attrs["units"] = "m**2 s**-2"
    assert _read(tmp_path, ds).altitude == pytest.approx(reference.altitude, rel=1e-9)


@pytest.mark.parametrize(
    ("change", "field_name"),
    [
        (lambda ds: ds.assign(u=ds["u"].where(ds["latitude"] < 35.0, 9.999e20)), "u"),
        (lambda ds: ds.assign(v=ds["v"] * 0 + 400.0), "v"),
        (lambda ds: ds.assign(t=ds["t"] * 0.0), "t"),
        (lambda ds: ds.assign(t=ds["t"] - 273.15), "t"),  # °C with no units said
    ],
    ids=["undeclared fill value", "wind 400 m/s", "0 K", "°C unsaid"],
)
def test_what_the_air_cannot_be_is_refused_naming_the_field(tmp_path, change, field_name):
    """GFS's missing value 9.999e20 with no _FillValue declared (it gave a drift of
    1.5e23 m, "reachable"), a wind of 400 m/s, 0 K, °C taken as K: one line naming the
    field and the value."""
    with pytest.raises(InputError) as err:
        _read(tmp_path, change(_dataset()))
    assert f" {field_name}" in err.value.field and "fc.nc" in str(err.value)


@pytest.mark.parametrize(
    ("change", "words"),
    [
        (lambda ds: ds.assign_coords(time=[TIMES[0], TIMES[0]]), "repeats"),
        (lambda ds: ds.assign_coords(latitude=[34.0, 34.5, 34.5, 35.5, 36.0]), "repeats"),
        (lambda ds: ds.isel(isobaricInhPa=0), "one pressure level"),
        (lambda ds: ds.assign(u=ds["u"].assign_attrs(units="furlongs")), "units"),
    ],
    ids=["duplicate times", "duplicate latitudes", "scalar level", "unknown units"],
)
def test_grids_ramair_cannot_read_are_refused_in_one_line(tmp_path, change, words):
    """Exit 3 (an internal error) before: duplicate times or latitudes, a scalar level."""
    with pytest.raises(InputError, match=words):
        _read(tmp_path, change(_dataset()))


def test_a_curvilinear_grid_is_refused_in_one_line(tmp_path):
    ds = _dataset()
    la, lo = np.meshgrid(LATS, LONS, indexing="ij")
    ds = ds.rename({"latitude": "y", "longitude": "x"})
    ds = ds.assign_coords(latitude=(("y", "x"), la), longitude=(("y", "x"), lo))
    with pytest.raises(InputError, match="curvilinear"):
        _read(tmp_path, ds)


def _global(lons):
    """A global grid (levels, 3 latitudes about 51.5°N) whose wind east is the longitude
    wrapped to −180…180 (so that the seam is where it jumps), north 0."""
    lats = np.array([51.0, 51.5, 52.0])
    p, la, lo = np.meshgrid(LEVELS, lats, lons, indexing="ij")
    t, gh, _, _, q = field(p, la, np.full_like(lo, -97.5), 0.0)
    east = ((lo + 180.0) % 360.0) - 180.0
    dims = ("isobaricInhPa", "latitude", "longitude")
    return xr.Dataset(
        {
            "t": (dims, t),
            "gh": (dims, gh),
            "u": (dims, 0.01 * east + 0 * lo),
            "v": (dims, 0.0 * lo),
            "q": (dims, q),
        },
        coords={"isobaricInhPa": LEVELS, "latitude": lats, "longitude": lons},
    )


@pytest.mark.parametrize(
    ("lons", "lon"),
    [
        (np.arange(0.0, 360.0, 0.25), -0.1),  # ERA5 0–360°, just west of Greenwich
        (np.arange(0.0, 360.0, 1.0), -0.4),  # GFS 1°
        (np.arange(-180.0, 180.0, 0.5), 179.8),  # −180–180°, by the antimeridian
        (np.arange(-180.0, 180.0, 0.5), -180.0),  # … at −180 exactly
    ],
    ids=["ERA5 0-360 west of Greenwich", "GFS 1deg", "antimeridian", "lon -180"],
)
def test_global_grids_are_read_across_their_seam(tmp_path, lons, lon):
    """The drop zone in a global grid's last cell, between its last longitude and its
    first one turn on ("lies outside" before): the wind there is the cell's interpolation
    across the seam."""
    path = tmp_path / "global.nc"
    _global(lons).to_netcdf(path)
    s = read_forecast(path, 51.5, lon, None)
    step = lons[1] - lons[0]
    last, first = lons[-1], lons[0] + 360.0
    x = lons[0] + (lon - lons[0]) % 360.0
    f = (x - last) / step
    east = (1 - f) * (0.01 * (((last + 180.0) % 360.0) - 180.0)) + f * (
        0.01 * (((first + 180.0) % 360.0) - 180.0)
    )
    if x <= last:  # inside the grid: plain interpolation
        east = 0.01 * (((lon + 180.0) % 360.0) - 180.0)
    assert s.wind.velocity[:, 1] == pytest.approx(east, abs=1e-9)


@pytest.mark.parametrize("calendar", ["noleap", "all_leap", "360_day"])
def test_model_calendars(tmp_path, reference, calendar):
    """A climate model's calendar (exit 3 before): no-leap and all-leap times are read as
    the real dates they name; a 360-day calendar, or a date it has that the world does
    not, is read where its dates are real (these are)."""
    ds = _dataset()
    ds["time"].encoding["calendar"] = calendar
    ds["time"].encoding["units"] = "hours since 2026-01-01"
    s = _read(tmp_path, ds)
    assert s.wind.velocity == pytest.approx(reference.wind.velocity, rel=1e-9)
