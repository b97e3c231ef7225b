"""Mission files (TOML): the system, the target, the release, the deployment's height loss,
the approach reserve, and the wind and air — the inputs of `ramair plan`.

    name = "Standard system over Norman, 25,000 ft"
    system = "standard-300m2.toml"       # paths relative to this file
    atmosphere = "isa"                    # optional: isa (default unless the wind is a
    temperature_offset_k = 0.0            #   sounding) or sounding; ISA + ΔT
    [target]
    lat = 35.18
    lon = -97.44
    elevation_m = 345.0                   # or elevation_ft
    [release]
    altitude_m = 7620.0                   # MSL, or altitude_ft
    # lat, lon: optional — check this point instead of choosing one
    [deployment]
    height_loss_m = 300.0                 # h_d, or height_loss_ft; or fly the deployment:
    # speed_kt = 130.0                    #   the aircraft's true airspeed (or speed_m_s),
    # heading_deg = 270.0                 #   its true heading,
    # opening_altitude_m = 6000.0         #   where the canopy opens after a free fall
    # fall_drag_area_m2 = 1.8             #   (C_D·S of payload or drogue; default payload)
    [approach]
    height_m = 100.0                      # h_a, or height_ft
    [wind]
    source = "sounding"                   # none | constant | power-law | log-law | profile
    format = "wyoming"                    #   | sounding | forecast
    file = "sounding.txt"

A `[dispersion]` table (`ramair montecarlo`, `ramair.mission.dispersion`) gives the 1σ of
each uncertainty a study draws; `[guidance]`, `[control]`, `[navigation]` and `model`
tune `ramair fly` (`ramair.mission.settings`).

Wind tables by source: constant — `speed_m_s` (or `speed_kt`), `direction_from_deg`;
power-law — those at `reference_height_m` above ground, and `exponent`; log-law — those at
`reference_height_m`, and `roughness_m`; profile — `file`, a CSV (`ramair.environment.wind`);
sounding — `file`, Wyoming TEXT:LIST; forecast — `file` on pressure levels (netCDF, or GRIB
if ecCodes is installed) and `time` (read at the target,
`ramair.environment.wind.read_forecast`). Feet and knots are converted once, here.
"""

from __future__ import annotations

import datetime
import hashlib
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ramair.environment import Environment, GeodeticPoint
from ramair.environment.atmosphere import SoundingAtmosphere, StandardAtmosphere
from ramair.environment.wind import (
    FOOT,
    KNOT,
    MAX_WIND,
    LogLaw,
    PowerLaw,
    WindProfile,
    from_meteorological,
    read_forecast,
    read_profile_csv,
    read_wyoming,
)
from ramair.errors import InputError, check_keys
from ramair.files import load_toml, read_text
from ramair.mission.deployment import DeploymentInputs
from ramair.mission.dispersion import Dispersion
from ramair.mission.settings import GuidanceSettings
from ramair.system import System, load_system

TOP_KEYS = {
    "name",
    "system",
    "atmosphere",
    "temperature_offset_k",
    "target",
    "release",
    "deployment",
    "approach",
    "wind",
    "plan",
    "guidance",
    "navigation",
    "control",
    "model",
    "dispersion",
}
WIND_SOURCES = ("none", "constant", "power-law", "log-law", "profile", "sounding", "forecast")


@dataclass(frozen=True)
class Mission:
    """A drop to plan: altitudes in m MSL, heights in m; the environment built from the
    file's wind and air, with its origin at the target."""

    name: str
    system: System
    target: GeodeticPoint
    release_altitude: float
    release_point: tuple[float, float] | None  # (lat, lon) to check, or None to choose
    deployment: DeploymentInputs
    approach_height: float
    environment: Environment
    wind_knots: tuple[float, ...]  # the wind data's own altitudes, m MSL
    lar_margin: float  # m: the LAR's release points reach the target with at least this
    inputs_hash: str  # sha256 of the texts of every file read
    files: tuple[Path, ...]
    warnings: tuple[str, ...] = ()
    guidance: GuidanceSettings = field(default_factory=GuidanceSettings)  # fly's [guidance]
    model: str = "6dof"  # the dynamics `ramair fly` flies: "6dof" or "9dof"
    dispersion: Dispersion = field(default_factory=Dispersion)  # montecarlo's [dispersion]


def _table(data: dict, key: str, required: bool = True) -> dict:
    value = data.get(key)
    if value is None:
        if required:
            raise InputError(key, None, f"required: a [{key}] table")
        return {}
    if not isinstance(value, dict):
        raise InputError(key, value, f"must be a table ([{key}])")
    return value


def _number(
    table: dict,
    where: str,
    names: dict[str, float],
    low: float,
    high: float,
    default: float | None = None,
) -> float:
    """The value of the first of `names` (key → factor to SI) present, within [low, high]."""

    def at(key: str) -> str:
        return f"{where}.{key}" if where else key

    given = [k for k in names if k in table]
    if len(given) > 1:
        raise InputError(at(given[1]), table[given[1]], f"give one of {', '.join(names)}")
    if not given:
        if default is None:
            raise InputError(at(next(iter(names))), None, "required field is missing")
        return default
    key = given[0]
    v = table[key]
    if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
        raise InputError(at(key), v, "must be a finite number")
    si = float(v) * names[key]
    if not low <= si <= high:
        lo, hi = low / names[key], high / names[key]
        raise InputError(at(key), v, f"must be between {lo:.6g} and {hi:.6g}{_unit(key)}")
    return si


def _unit(key: str) -> str:
    """The unit a key's name carries, for messages (`altitude_ft` → ' ft')."""
    for suffix, unit in (
        ("_m_s", " m/s"),
        ("_kt", " kt"),
        ("_ft", " ft"),
        ("_deg", "°"),
        ("_k", " K"),
        ("_m", " m"),
    ):
        if key.endswith(suffix):
            return unit
    return "°" if key in ("lat", "lon") else ""


DEPLOYMENT_KEYS = {
    "height_loss_m",
    "height_loss_ft",
    "speed_m_s",
    "speed_kt",
    "heading_deg",
    "opening_altitude_m",
    "opening_altitude_ft",
    "fall_drag_area_m2",
}


def _deployment(table: dict, h0: float) -> DeploymentInputs:
    """`[deployment]`: the height loss, or the aircraft's speed and heading (and a free
    fall to an opening altitude) from which the phase is flown."""
    check_keys(table, DEPLOYMENT_KEYS, "deployment")
    speeds = {"speed_m_s": 1.0, "speed_kt": KNOT}
    flown = [k for k in (*speeds, "heading_deg", "opening_altitude_m", "opening_altitude_ft",
                         "fall_drag_area_m2") if k in table]  # fmt: skip
    losses = {"height_loss_m": 1.0, "height_loss_ft": FOOT}
    if any(k in table for k in losses):
        if flown:
            raise InputError(
                f"deployment.{flown[0]}",
                table[flown[0]],
                "give height_loss_m, or the aircraft's speed and heading to fly the "
                "deployment, not both",
            )
        return DeploymentInputs(height_loss=_number(table, "deployment", losses, 0.0, 5000.0))
    if not flown:
        return DeploymentInputs(height_loss=0.0)
    from ramair.inflation.opening import MAX_SNATCH_SPEED

    speed = _number(table, "deployment", speeds, 0.0, MAX_SNATCH_SPEED)
    heading = _number(table, "deployment", {"heading_deg": 1.0}, -360.0, 360.0)
    opening = None
    if "opening_altitude_m" in table or "opening_altitude_ft" in table:
        opening = _number(
            table,
            "deployment",
            {"opening_altitude_m": 1.0, "opening_altitude_ft": FOOT},
            0.0,  # the opening model's floor (ramair.inflation.Deployment)
            15_000.0,
        )
        if opening >= h0:
            key = "opening_altitude_m" if "opening_altitude_m" in table else "opening_altitude_ft"
            raise InputError(
                f"deployment.{key}", table[key], f"must be below the release altitude {h0:g} m"
            )
    area = None
    if "fall_drag_area_m2" in table:
        if opening is None:
            raise InputError(
                "deployment.fall_drag_area_m2",
                table["fall_drag_area_m2"],
                "applies to a free fall: give opening_altitude_m too",
            )
        area = _number(table, "deployment", {"fall_drag_area_m2": 1.0}, 1e-3, 10_000.0)
    return DeploymentInputs(
        speed=speed,
        heading=math.radians(heading),
        opening_altitude=opening,
        fall_drag_area=area,
        speed_key="speed_kt" if "speed_kt" in table else "speed_m_s",
    )


def load_mission(path: str | Path) -> Mission:
    """Read and validate a mission file."""
    path = Path(path)
    data = load_toml(path)
    check_keys(data, TOP_KEYS, "")
    texts = [read_text(path)]
    files = [path]
    if not isinstance(data.get("system"), str):
        raise InputError("system", data.get("system"), "required: the path of a system file")
    system_file = (path.parent / data["system"]).resolve()
    system = load_system(system_file)
    texts.append(read_text(system_file))
    files.append(system_file)
    name = data.get("name", path.stem)
    if not isinstance(name, str):
        raise InputError("name", name, "must be a string")

    target = _table(data, "target")
    check_keys(target, {"lat", "lon", "elevation_m", "elevation_ft"}, "target")
    elevation = _number(
        target, "target", {"elevation_m": 1.0, "elevation_ft": FOOT}, -500.0, 6000.0, 0.0
    )
    for key in ("lat", "lon"):
        if key not in target:
            raise InputError(f"target.{key}", None, "required field is missing")
    target_point = GeodeticPoint(
        _number(target, "target", {"lat": 1.0}, -90.0, 90.0),
        _number(target, "target", {"lon": 1.0}, -180.0, 180.0),
        elevation,
    )

    release = _table(data, "release")
    check_keys(release, {"altitude_m", "altitude_ft", "lat", "lon"}, "release")
    h0 = _number(release, "release", {"altitude_m": 1.0, "altitude_ft": FOOT}, -500.0, 15_000.0)
    point = None
    if ("lat" in release) != ("lon" in release):
        raise InputError("release.lat", release.get("lat"), "give lat and lon together")
    if "lat" in release:
        point = (
            _number(release, "release", {"lat": 1.0}, -90.0, 90.0),
            _number(release, "release", {"lon": 1.0}, -180.0, 180.0),
        )
    deployment = _deployment(_table(data, "deployment", required=False), h0)
    approach = _table(data, "approach", required=False)
    check_keys(approach, {"height_m", "height_ft"}, "approach")
    h_a = _number(approach, "approach", {"height_m": 1.0, "height_ft": FOOT}, 0.0, 2000.0, 0.0)
    planning = _table(data, "plan", required=False)
    check_keys(planning, {"lar_margin_m"}, "plan")
    lar_margin = _number(planning, "plan", {"lar_margin_m": 1.0}, 0.0, 50_000.0, 0.0)
    h_d = deployment.height_loss or 0.0
    if h0 - h_d - h_a <= elevation:
        raise InputError(
            "release.altitude_m",
            h0,
            f"leaves no height to manoeuvre: it must be above the target's {elevation:g} m "
            f"+ deployment {h_d:g} m + approach {h_a:g} m",
        )
    if deployment.opening_altitude is not None and deployment.opening_altitude <= elevation + h_a:
        raise InputError(
            "deployment.opening_altitude_m",
            deployment.opening_altitude,
            f"must be above the target's {elevation:g} m + approach {h_a:g} m",
        )

    wind, knots, sounding, warnings = _wind(
        _table(data, "wind", required=False),
        path,
        elevation,
        texts,
        files,
        (target_point.lat, target_point.lon),
    )
    choice = data.get("atmosphere", "sounding" if sounding is not None else "isa")
    if choice not in ("isa", "sounding"):
        raise InputError("atmosphere", choice, "must be isa or sounding")
    offset = _number(data, "", {"temperature_offset_k": 1.0}, -60.0, 60.0, 0.0)
    if choice == "sounding":
        if sounding is None:
            raise InputError("atmosphere", choice, 'needs [wind] source = "sounding" or "forecast"')
        if "temperature_offset_k" in data:
            raise InputError("temperature_offset_k", offset, "applies only to atmosphere = isa")
        atmosphere = SoundingAtmosphere.from_levels(
            sounding.altitude, sounding.pressure, sounding.temperature, sounding.dew_point
        )
    else:
        atmosphere = StandardAtmosphere(offset)
    if sounding is not None and choice == "sounding" and h0 > sounding.altitude[-1] + 1.0:
        warnings.append(
            f"the sounding's temperatures stop at {sounding.altitude[-1]:.0f} m; above them the "
            "air is ISA's shape, matched to the top level"
        )
    if knots and (h0 > max(knots) + 1.0 or elevation < min(knots) - 1.0):
        warnings.append(
            f"the wind data span {min(knots):.0f}–{max(knots):.0f} m; beyond them the wind "
            "is held at its last value"
        )
    guidance = GuidanceSettings.from_tables(
        _table(data, "guidance", required=False),
        _table(data, "control", required=False),
        _table(data, "navigation", required=False),
    )
    model = data.get("model", "6dof")
    if model not in ("6dof", "9dof"):
        raise InputError("model", model, "must be 6dof or 9dof")
    dispersion = Dispersion.from_table(_table(data, "dispersion", required=False))
    return Mission(
        name=name,
        system=system,
        target=target_point,
        release_altitude=h0,
        release_point=point,
        deployment=deployment,
        approach_height=h_a,
        environment=Environment(atmosphere, wind, elevation, target_point),
        wind_knots=tuple(knots),
        lar_margin=lar_margin,
        inputs_hash=hashlib.sha256("\0".join(texts).encode()).hexdigest(),
        files=tuple(files),
        warnings=tuple(warnings),
        guidance=guidance,
        model=model,
        dispersion=dispersion,
    )


def _wind(table: dict, path: Path, ground: float, texts: list, files: list, place=(0.0, 0.0)):
    """The wind source of a mission's [wind] table: (source, knots, sounding, warnings)."""
    source = table.get("source", "none")
    if source not in WIND_SOURCES:
        raise InputError("wind.source", source, f"must be one of {', '.join(WIND_SOURCES)}")
    speed_keys = {"speed_m_s": 1.0, "speed_kt": KNOT}
    direction = {"direction_from_deg": 1.0}
    allowed = {
        "none": {"source"},
        "constant": {"source", *speed_keys, *direction},
        "power-law": {"source", *speed_keys, *direction, "reference_height_m", "exponent"},
        "log-law": {"source", *speed_keys, *direction, "reference_height_m", "roughness_m"},
        "profile": {"source", "file"},
        "sounding": {"source", "file", "format"},
        "forecast": {"source", "file", "time"},
    }[source]
    check_keys(table, allowed, "wind")
    if source == "none":
        return WindProfile.calm(), [], None, []
    if source in ("profile", "sounding", "forecast"):
        if not isinstance(table.get("file"), str):
            raise InputError("wind.file", table.get("file"), "required: the path of a file")
        file = (path.parent / table["file"]).resolve()
    if source == "forecast":
        time = table.get("time")
        if time is not None:
            if not isinstance(time, str | datetime.datetime):
                raise InputError(
                    "wind.time", time, "must be a date and time, e.g. 2026-12-15T12:00"
                )
            try:
                time = np.datetime64(str(time).replace("Z", "").replace(" ", "T"))
            except ValueError:
                raise InputError(
                    "wind.time", time, "must be a date and time, e.g. 2026-12-15T12:00"
                ) from None
        try:
            texts.append(hashlib.sha256(file.read_bytes()).hexdigest())
        except OSError:
            raise InputError("wind.file", str(file), "cannot be read") from None
        files.append(file)
        forecast = read_forecast(file, place[0], place[1], time)
        return forecast, list(forecast.wind.altitude), forecast, []
    if source in ("profile", "sounding"):
        texts.append(read_text(file, "wind.file"))
        files.append(file)
        if source == "profile":
            profile = read_profile_csv(file)
            return profile, list(profile.altitude), None, []
        fmt = table.get("format", "wyoming")
        if fmt != "wyoming":
            raise InputError(
                "wind.format", fmt, "must be wyoming (University of Wyoming TEXT:LIST)"
            )
        sounding = read_wyoming(file)
        return sounding, list(sounding.wind.altitude), sounding, []
    speed = _number(table, "wind", speed_keys, 0.0, MAX_WIND)
    heading = _number(table, "wind", direction, 0.0, 360.0)
    if source == "constant":
        return WindProfile.uniform(from_meteorological(speed, heading)), [], None, []
    ref = _number(table, "wind", {"reference_height_m": 1.0}, 1.0, 1000.0)
    if source == "power-law":
        exponent = _number(table, "wind", {"exponent": 1.0}, 0.0, 1.0)
        return PowerLaw(speed, ref, exponent, heading, ground), [], None, []
    roughness = _number(table, "wind", {"roughness_m": 1.0}, 1e-5, 10.0)
    if roughness >= ref:
        raise InputError("wind.roughness_m", roughness, "must be below reference_height_m")
    return LogLaw(speed, ref, roughness, heading, ground), [], None, []
