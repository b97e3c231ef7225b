"""Mission files (TOML) and the wind files they name — profile CSVs and Wyoming soundings —
mutated and corrupted, through `ramair plan`."""

from __future__ import annotations

import copy
import tempfile
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ramair.mission.dispersion import TURBULENCE_LEVELS, Dispersion
from ramair.mission.gnc.laws import law
from ramair.mission.mission import DEPLOYMENT_KEYS, TOP_KEYS
from ramair.mission.settings import CONTROL_KEYS, LAWS, GuidanceSettings
from tests.fuzz import strategies as s
from tests.fuzz.contract import EXAMPLES, check, examples

MISSIONS = EXAMPLES / "missions"
SOUNDING = MISSIONS / "norman-sounding.txt"
MISSION_SCHEMA: dict[tuple, list[str]] = {
    (): sorted(TOP_KEYS),
    ("target",): ["lat", "lon", "elevation_m", "elevation_ft"],
    ("release",): ["altitude_m", "altitude_ft", "lat", "lon"],
    ("deployment",): sorted(DEPLOYMENT_KEYS),
    ("approach",): ["height_m", "height_ft"],
    ("guidance",): [
        "law",
        *(key for _, key, *_ in GuidanceSettings.LIMITS if key not in CONTROL_KEYS),
        *(d.key for name in LAWS for d in law(name).settings),  # each law's own
    ],
    ("control",): sorted(CONTROL_KEYS),
    ("navigation",): ["source", *(key for _, key, *_ in GuidanceSettings.NAVIGATION)],
    ("dispersion",): ["turbulence", *(key for _, key, *_ in Dispersion.LIMITS)],
    ("wind",): [
        "source",
        "speed_m_s",
        "speed_kt",
        "direction_from_deg",
        "reference_height_m",
        "exponent",
        "roughness_m",
        "file",
        "format",
    ],
}
WINDS = [
    {"source": "none"},
    {"source": "constant", "speed_m_s": 12.0, "direction_from_deg": 250.0},
    {
        "source": "power-law",
        "speed_m_s": 6.0,
        "reference_height_m": 10.0,
        "exponent": 0.14,
        "direction_from_deg": 270.0,
    },
    {
        "source": "log-law",
        "speed_kt": 12.0,
        "reference_height_m": 10.0,
        "roughness_m": 0.03,
        "direction_from_deg": 300.0,
    },
    {"source": "profile", "file": "profile.csv"},
    {"source": "sounding", "format": "wyoming", "file": "sounding.txt"},
]
PROFILE = "altitude_m,speed_m_s,direction_from_deg\n0,5,200\n3000,20,250\n9000,40,270\n"


def _base(wind: dict, example: str = "standard-35000ft-20km.toml") -> dict:
    doc = s.example_doc(MISSIONS / example)
    doc["system"] = str(EXAMPLES / "standard-300m2.toml")
    doc["wind"] = copy.deepcopy(wind)
    return doc


def _plan(path: Path, folder: Path, data) -> list[str]:
    args = ["plan", str(path)]
    for option, name in (
        ("--json", None),
        ("--csv", "out.csv"),
        ("--geojson", "out.geojson"),
        ("--kml", "out.kml"),
    ):
        if data.draw(st.booleans(), label=option):
            args += [option] if name is None else [option, str(folder / name)]
    return args


@settings(max_examples=examples(25))
@given(
    wind=st.sampled_from(WINDS),
    example=st.sampled_from(["standard-35000ft-20km.toml", "standard-25000ft-flown.toml"]),
    data=st.data(),
)
def test_mutated_mission(wind, example, data):
    doc = data.draw(
        s.mutated(_base(wind, example), MISSION_SCHEMA, protected=frozenset({("system",)})),
        label="mission",
    )
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        (folder / "profile.csv").write_text(PROFILE)
        (folder / "sounding.txt").write_text(SOUNDING.read_text())
        path = folder / "mission.toml"
        path.write_text(s.dump_toml(doc), encoding="utf-8")
        check(_plan(path, folder, data), folder)


@settings(max_examples=examples(20))
@given(kind=st.sampled_from(["profile", "sounding"]), data=st.data())
def test_corrupted_wind_files(kind, data):
    valid = (PROFILE if kind == "profile" else SOUNDING.read_text()).encode()
    raw = data.draw(s.corrupted_bytes(valid), label="raw")
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        name = "profile.csv" if kind == "profile" else "sounding.txt"
        (folder / name).write_bytes(raw)
        path = folder / "mission.toml"
        wind = WINDS[4] if kind == "profile" else WINDS[5]
        path.write_text(s.dump_toml(_base(wind)), encoding="utf-8")
        check(_plan(path, folder, data), folder)


@settings(max_examples=examples(15))
@given(
    rows=st.lists(
        st.tuples(
            st.floats(-2000, 40000) | st.just(float("nan")),
            st.floats(-10, 300) | st.just(float("inf")),
            st.floats(-400, 800),
        ),
        min_size=0,
        max_size=6,
    ),
    data=st.data(),
)
def test_generated_profiles(rows, data):
    text = "altitude_m,speed_m_s,direction_from_deg\n" + "".join(
        f"{a!r},{b!r},{c!r}\n" for a, b, c in rows
    )
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        (folder / "profile.csv").write_text(text)
        path = folder / "mission.toml"
        path.write_text(s.dump_toml(_base(WINDS[4])), encoding="utf-8")
        check(_plan(path, folder, data), folder)


@pytest.mark.parametrize("suffix", ["nc", "grib2"])
@settings(max_examples=examples(10))
@given(data=st.data())
def test_corrupted_forecast_files(suffix, data):
    from tests.mission.test_forecast import write_forecast, write_forecast_grib

    if suffix == "grib2":
        pytest.importorskip("eccodes")
    writer = write_forecast if suffix == "nc" else write_forecast_grib
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        valid = writer(folder / f"valid.{suffix}").read_bytes()
        (folder / f"fc.{suffix}").write_bytes(data.draw(s.corrupted_bytes(valid), label="raw"))
        path = folder / "mission.toml"
        wind = {"source": "forecast", "file": f"fc.{suffix}", "time": "2026-12-15T12:00"}
        path.write_text(s.dump_toml(_base(wind)), encoding="utf-8")
        check(_plan(path, folder, data), folder)


#: Units a forecast file may give its fields and levels, sensible or not.
CF_UNITS = ["m/s", "m s-1", "knots", "km/h", "K", "degC", "degF", "m", "gpm", "m2 s-2",
            "Pa", "hPa", "mbar", "kg kg-1", "1", "%", "", "furlongs", "s"]  # fmt: skip


@settings(max_examples=examples(6, 60))
@given(data=st.data())
def test_forecast_files_with_any_units_and_values(data):
    """netCDF forecasts whose fields and levels carry any `units` (or none), scaled and
    shifted, with missing values (declared or not) and huge values put anywhere, a
    coordinate repeated or a calendar changed, through `ramair plan`: a plan or one line."""
    from tests.mission.test_forecast_cf import _dataset

    ds = _dataset()
    for name in data.draw(st.lists(st.sampled_from(["u", "v", "t", "gh", "q"]), max_size=3)):
        ds[name] = ds[name] * data.draw(st.sampled_from([1.0, 0.01, 100.0, -1.0]))
        ds[name] = ds[name] + data.draw(st.sampled_from([0.0, -273.15, 1e3]))
        if data.draw(st.booleans()):
            ds[name].attrs["units"] = data.draw(st.sampled_from(CF_UNITS))
        if data.draw(st.booleans()):
            fill = data.draw(st.sampled_from([9.999e20, -9999.0, float("nan"), 1e308]))
            k = data.draw(st.integers(0, ds[name].size - 1))
            flat = ds[name].values.reshape(-1).copy()
            flat[k] = fill
            ds[name] = (ds[name].dims, flat.reshape(ds[name].shape), ds[name].attrs)
    if data.draw(st.booleans()):
        ds["isobaricInhPa"] = ds["isobaricInhPa"] * data.draw(st.sampled_from([1.0, 100.0]))
        ds["isobaricInhPa"].attrs["units"] = data.draw(st.sampled_from(CF_UNITS))
    if data.draw(st.booleans()):
        ds["time"].encoding["calendar"] = data.draw(
            st.sampled_from(["noleap", "360_day", "julian", "all_leap"])
        )
        ds["time"].encoding["units"] = "hours since 2026-01-01"
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        ds.to_netcdf(folder / "fc.nc")
        path = folder / "mission.toml"
        wind = {"source": "forecast", "file": "fc.nc", "time": "2026-12-15T12:00"}
        path.write_text(s.dump_toml(_base(wind)), encoding="utf-8")
        check(_plan(path, folder, data), folder)


def _fly_guided(data, command, tables: dict, law=None) -> None:
    """Run `ramair COMMAND` on the small guided mission with `tables` in place of its own
    (and its guidance `law`), then all of it mutated (the system file kept), asserting the
    contract."""
    doc = s.example_doc(MISSIONS / "small-guided-light-wind.toml")
    doc["system"] = str(EXAMPLES / "small-36m2.toml")
    doc.update(copy.deepcopy(tables))
    if law is not None:
        doc["guidance"]["law"] = law
    doc = data.draw(
        s.mutated(doc, MISSION_SCHEMA, protected=frozenset({("system",)})), label="mission"
    )
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        path = folder / "mission.toml"
        path.write_text(s.dump_toml(doc), encoding="utf-8")
        check([command[0], str(path), *command[1:], "--out", str(folder / "out")], folder)


@settings(max_examples=examples(6, 40))
@given(wind=st.sampled_from(WINDS[:2]), json_out=st.booleans(), data=st.data())
def test_mutated_guided_mission(wind, json_out, data):
    """`ramair fly` on the small guided mission with its [guidance], [control],
    [navigation] and model mutated (a drop of about a second's computing)."""
    law = data.draw(st.sampled_from(LAWS), label="law")
    command = ["fly", "--json"] if json_out else ["fly"]
    _fly_guided(data, command, {"wind": wind}, law)


@settings(max_examples=examples(3, 20))
@given(turbulence=st.sampled_from(TURBULENCE_LEVELS), data=st.data())
def test_mutated_montecarlo_mission(turbulence, data):
    """`ramair montecarlo -n 2 [--plant P]` on the small guided mission with its
    [dispersion] (and the rest) mutated: two drops or one line naming the bad field."""
    dispersion = {"turbulence": turbulence, "release_sigma_m": 30.0}
    plants = [
        [],
        ["--plant", "reduced"],
        ["--plant", "6dof"],
        ["--plant", "rigid"],
        ["--plant", ""],
    ]
    plant = data.draw(st.sampled_from(plants), label="plant")
    _fly_guided(data, ["montecarlo", "-n", "2", "--json", *plant], {"dispersion": dispersion})
