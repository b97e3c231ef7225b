"""A real NCEP forecast (tests/data/ncep: GFS, u and v two fields of one GRIB2 message):
ramair plans and flies in it, and the profile it reads at the target is ecCodes' own
decode of the four surrounding grid points, bilinearly interpolated."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np
import pytest

from tests.conftest import run_cli

eccodes = pytest.importorskip("eccodes")

ROOT = Path(__file__).resolve().parents[2]
GFS = ROOT / "tests" / "data" / "ncep" / "gfs.t12z.pgrbf120.2p5deg.isobaric.grib2"
MISSION = ROOT / "examples" / "missions" / "standard-25000ft-gfs.toml"
LAT, LON = 35.18, -97.44  # the mission's target (Norman, Oklahoma)


def _eccodes_profile():
    """(geometric height, u, v) at each isobaric level: ecCodes decodes every field whole
    (its multi-field support on), the four grid points around the target are bilinearly
    interpolated — written here independently of ramair's reader."""
    fields = {}
    eccodes.codes_grib_multi_support_on()
    try:
        with open(GFS, "rb") as f:
            while (h := eccodes.codes_grib_new_from_file(f)) is not None:
                name = eccodes.codes_get(h, "shortName")
                if name in ("u", "v", "gh"):
                    lats = eccodes.codes_get_array(h, "latitudes")
                    lons = eccodes.codes_get_array(h, "longitudes")
                    grid = eccodes.codes_get_values(h)
                    fields[name, eccodes.codes_get(h, "level")] = (lats, lons, grid)
                eccodes.codes_release(h)
    finally:
        eccodes.codes_grib_multi_support_off()
    levels = sorted({level for _, level in fields}, reverse=True)
    x = LON % 360.0
    rows = []
    for level in levels:
        values = {}
        for name in ("u", "v", "gh"):
            lats, lons, grid = fields[name, level]
            la = np.unique(lats)
            lo = np.unique(lons)
            la0, la1 = la[la <= LAT].max(), la[la > LAT].min()
            lo0, lo1 = lo[lo <= x].max(), lo[lo > x].min()

            def at(a, o, lats=lats, lons=lons, grid=grid):
                (k,) = np.flatnonzero((lats == a) & (lons == o))
                return grid[k]

            fy, fx = (LAT - la0) / (la1 - la0), (x - lo0) / (lo1 - lo0)
            values[name] = (1 - fy) * ((1 - fx) * at(la0, lo0) + fx * at(la0, lo1)) + fy * (
                (1 - fx) * at(la1, lo0) + fx * at(la1, lo1)
            )
        radius = 6_356_766.0  # the geopotential radius: z = R·H/(R − H)
        z = radius * values["gh"] / (radius - values["gh"])
        rows.append((z, values["u"], values["v"]))
    return np.array(rows)


def test_the_file_is_ncep_multi_field():
    """The vendored file is what NCEP writes: read whole, message by message, its wind
    messages carry u first and v second, so a reader of first fields sees no v."""
    firsts, fields = [], 0
    with open(GFS, "rb") as f:
        while (h := eccodes.codes_grib_new_from_file(f)) is not None:
            firsts.append(eccodes.codes_get(h, "shortName"))
            eccodes.codes_release(h)
    eccodes.codes_grib_multi_support_on()
    try:
        with open(GFS, "rb") as f:
            while (h := eccodes.codes_grib_new_from_file(f)) is not None:
                fields += eccodes.codes_get(h, "shortName") == "v"
                eccodes.codes_release(h)
    finally:
        eccodes.codes_grib_multi_support_off()
    assert "v" not in firsts and firsts.count("u") == 26
    assert fields == 26


def test_plan_reads_the_wind_ecCodes_decodes(tmp_path):
    """`ramair plan --csv`'s wind at the target matches ecCodes' own decode of u and v at
    the four surrounding grid points, bilinearly interpolated, to 0.05 m/s at every height
    between the pressure levels (the profile is linear in height between them)."""
    out = tmp_path / "plan.csv"
    result = run_cli("plan", MISSION, "--csv", out)
    assert result.exit_code == 0, result.output
    with open(out, newline="") as f:
        rows = list(csv.DictReader(f))
    h = np.array([float(r["altitude_m"]) for r in rows])
    north = np.array([float(r["wind_north_m_s"]) for r in rows])
    east = np.array([float(r["wind_east_m_s"]) for r in rows])
    ref = _eccodes_profile()
    inside = (h >= ref[0, 0]) & (h <= ref[-1, 0])
    assert inside.sum() > 100
    assert np.max(np.abs(east[inside] - np.interp(h[inside], ref[:, 0], ref[:, 1]))) < 0.05
    assert np.max(np.abs(north[inside] - np.interp(h[inside], ref[:, 0], ref[:, 2]))) < 0.05
    # and at each level's own height within the plan's column, exactly that level's wind
    for z, u, v in ref[(ref[:, 0] >= h[0]) & (ref[:, 0] <= h[-1])]:
        assert np.interp(z, h, east) == pytest.approx(u, abs=0.05)
        assert np.interp(z, h, north) == pytest.approx(v, abs=0.05)


def test_fly_in_the_gfs_forecast(tmp_path):
    """`ramair fly` flies the standard system's guided drop in the real forecast and lands."""
    result = run_cli("fly", MISSION, "--out", tmp_path, "--json")
    assert result.exit_code == 0, result.output
    report = json.loads(result.stdout)
    assert report["status"] == "landed"
    assert report["miss_m"] < 100.0
