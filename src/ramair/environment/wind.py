"""The air's own motion: steady wind profiles against altitude, and gusts.

Inside ramair a wind is the velocity of the air in earth axes (NED: north, east, down; m/s).
Files and users may give it meteorologically — a speed and the direction it blows *from*,
degrees clockwise from north; `from_meteorological` is the one place that converts.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ramair.errors import InputError

GUST_STEP, GUST_ONE_MINUS_COSINE = 0, 1
GUST_KINDS = {"step": GUST_STEP, "1-cosine": GUST_ONE_MINUS_COSINE}


def from_meteorological(
    speed: float | np.ndarray, direction_from_deg: float | np.ndarray
) -> np.ndarray:
    """Air velocity (…, 3) NED (m/s) of a wind of `speed` (m/s) blowing from
    `direction_from_deg` (degrees clockwise from north): a north wind (0°) moves the air south."""
    speed = np.asarray(speed, dtype=float)
    if np.any(speed < 0):
        raise InputError("wind.speed", speed.tolist(), "must be >= 0 m/s")
    towards = np.radians(np.asarray(direction_from_deg, dtype=float)) + np.pi
    return np.stack(
        [speed * np.cos(towards), speed * np.sin(towards), np.zeros_like(speed)], axis=-1
    )


@dataclass(frozen=True)
class Gust:
    """A gust of air velocity `velocity` (m/s, NED) from `start` for `duration` s.

    kind "step": rises over `rise` s, holds, and falls over `rise` s at the end;
    kind "1-cosine": ½·(1 − cos 2π(t − start)/duration) of the velocity.
    """

    start: float
    duration: float
    velocity: tuple[float, float, float]
    kind: str = "step"
    rise: float = 0.0

    def __post_init__(self) -> None:
        if self.kind not in GUST_KINDS:
            raise InputError("gusts.kind", self.kind, f"must be one of {', '.join(GUST_KINDS)}")
        if not self.duration > 0:
            raise InputError("gusts.duration", self.duration, "must be > 0 s")
        if not self.rise >= 0:
            raise InputError("gusts.rise", self.rise, "must be >= 0 s")

    def at(self, t: np.ndarray) -> np.ndarray:
        """The gust's air velocity (…, 3) NED at times `t` (s), as the integrator applies it."""
        s = np.asarray(t, dtype=float) - self.start
        inside = (s >= 0) & (s <= self.duration)
        if self.kind == "1-cosine":
            amp = 0.5 * (1 - np.cos(2 * np.pi * s / self.duration))
        elif self.rise > 0:
            amp = np.clip(np.minimum(s, self.duration - s) / self.rise, 0.0, 1.0)
        else:
            amp = np.ones_like(s)
        return np.where(inside, amp, 0.0)[..., None] * np.asarray(self.velocity, dtype=float)

    def row(self) -> np.ndarray:
        """The gust as the integrator's row: kind, start, duration, rise, vx, vy, vz."""
        return np.array(
            [GUST_KINDS[self.kind], self.start, self.duration, self.rise, *self.velocity],
            dtype=float,
        )


def gust_table(gusts: Sequence[Gust]) -> np.ndarray:
    """(G, 7) rows for the integrator (at least one row; an empty one does nothing)."""
    if not gusts:
        return np.array([[GUST_STEP, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0]])
    return np.array([g.row() for g in gusts])


@dataclass(frozen=True)
class WindProfile:
    """Steady air velocity (NED, m/s) against altitude (m), linear between the points.

    Every wind source answers `at(altitude, t=None, position=None)`: the air velocity at an
    altitude (m MSL), time (s) and NED position (m); the sources here depend on altitude
    only and ignore the rest (forecasts and turbulence will not)."""

    altitude: np.ndarray
    velocity: np.ndarray  # (n, 3)

    @classmethod
    def calm(cls) -> WindProfile:
        return cls(np.array([0.0, 1.0]), np.zeros((2, 3)))

    @classmethod
    def uniform(cls, velocity: Sequence[float]) -> WindProfile:
        v = np.asarray(velocity, dtype=float)
        return cls(np.array([0.0, 1.0]), np.vstack([v, v]))

    def __post_init__(self) -> None:
        h = np.asarray(self.altitude, dtype=float)
        v = np.asarray(self.velocity, dtype=float)
        if h.ndim != 1 or h.size < 2 or np.any(np.diff(h) <= 0):
            raise InputError("wind.altitude", h.tolist(), "needs two or more rising altitudes")
        if v.shape != (h.size, 3):
            raise InputError("wind.velocity", v.shape, "needs one (north, east, down) per altitude")

    def at(self, altitude: np.ndarray, t=None, position=None) -> np.ndarray:
        """Air velocity (…, 3) at `altitude` (m); constant beyond the ends."""
        h = np.asarray(altitude, dtype=float)
        return np.stack(
            [np.interp(h, self.altitude, self.velocity[:, k]) for k in range(3)], axis=-1
        )


def to_meteorological(velocity: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Speed (m/s) and the direction the wind blows *from* (degrees clockwise from north,
    in [0, 360)) of air velocities (…, 3) NED; the inverse of `from_meteorological`."""
    v = np.asarray(velocity, dtype=float)
    speed = np.hypot(v[..., 0], v[..., 1])
    direction = np.mod(np.degrees(np.arctan2(-v[..., 1], -v[..., 0])), 360.0)
    return speed, direction


#: Knots to metres per second, and feet to metres (exact).
KNOT = 1852.0 / 3600.0
FOOT = 0.3048


@dataclass(frozen=True)
class PowerLaw:
    """A wind growing with height above ground as (z/z_ref)^exponent, from one direction.

    speed: m/s at `reference_height` (m above ground); ground: the ground's elevation, m MSL.
    Below 1 m above ground the speed is that at 1 m (the law's zero at the ground is held).
    """

    speed: float
    reference_height: float
    exponent: float
    direction_from_deg: float
    ground: float = 0.0

    def at(self, altitude: np.ndarray, t=None, position=None) -> np.ndarray:
        """Air velocity (…, 3) NED at `altitude` (m MSL)."""
        z = np.maximum(np.asarray(altitude, dtype=float) - self.ground, 1.0)
        speed = self.speed * (z / self.reference_height) ** self.exponent
        return from_meteorological(speed, np.full_like(speed, self.direction_from_deg))


@dataclass(frozen=True)
class LogLaw:
    """The neutral-atmosphere logarithmic profile u ∝ ln(z/z0) from one direction.

    speed: m/s at `reference_height` (m above ground); roughness: z0, m; ground: m MSL.
    Below the roughness height the speed is zero.
    """

    speed: float
    reference_height: float
    roughness: float
    direction_from_deg: float
    ground: float = 0.0

    def at(self, altitude: np.ndarray, t=None, position=None) -> np.ndarray:
        """Air velocity (…, 3) NED at `altitude` (m MSL)."""
        z = np.asarray(altitude, dtype=float) - self.ground
        ratio = np.log(np.maximum(z, self.roughness) / self.roughness)
        speed = self.speed * ratio / np.log(self.reference_height / self.roughness)
        return from_meteorological(speed, np.full_like(speed, self.direction_from_deg))


def tabulated(wind, altitudes: np.ndarray) -> WindProfile:
    """Any wind source sampled at rising `altitudes` (m) as a WindProfile (what the
    compiled dynamics take)."""
    h = np.asarray(altitudes, dtype=float)
    return WindProfile(h, np.asarray(wind.at(h), dtype=float))


#: The Earth's radius of the geopotential convention (m): z = R·H/(R − H).
GEOPOTENTIAL_RADIUS = 6_356_766.0


def geometric_height(geopotential_height: np.ndarray) -> np.ndarray:
    """Geometric height (m) of a geopotential height H (m): z = R·H/(R − H)."""
    H = np.asarray(geopotential_height, dtype=float)
    return GEOPOTENTIAL_RADIUS * H / (GEOPOTENTIAL_RADIUS - H)


def read_profile_csv(path, field: str = "wind.file") -> WindProfile:
    """A wind profile from CSV: `altitude_m` strictly rising (m MSL) and either
    `speed_m_s, direction_from_deg` (meteorological) or `north_m_s, east_m_s`."""
    from ramair.files import read_csv_rows

    rows = read_csv_rows(path, field)
    shown = str(path)
    if len(rows) < 2:
        raise InputError(field, shown, "needs a header and at least two rows")
    columns = set(rows[0])
    if "altitude_m" not in columns:
        raise InputError(field, shown, "needs the column altitude_m")
    if {"speed_m_s", "direction_from_deg"} <= columns and {"north_m_s", "east_m_s"} & columns:
        raise InputError(
            field,
            shown,
            "give speed_m_s and direction_from_deg, or north_m_s and east_m_s, not both",
        )
    if {"speed_m_s", "direction_from_deg"} <= columns:
        kind = ("speed_m_s", "direction_from_deg")
    elif {"north_m_s", "east_m_s"} <= columns:
        kind = ("north_m_s", "east_m_s")
    else:
        raise InputError(
            field, shown, "needs speed_m_s and direction_from_deg, or north_m_s and east_m_s"
        )
    values = []
    for k, row in enumerate(rows, start=2):
        try:
            h, a, b = (float(row[c]) for c in ("altitude_m", *kind))
        except ValueError:
            raise InputError(field, shown, f"line {k}: every value must be a number") from None
        if not all(np.isfinite([h, a, b])):
            raise InputError(field, shown, f"line {k}: every value must be finite")
        if kind[0] == "speed_m_s" and not (0.0 <= a <= MAX_WIND and 0.0 <= b <= 360.0):
            raise InputError(
                field,
                shown,
                f"line {k}: speed must be 0 to {MAX_WIND:g} m/s and direction 0 to 360°",
            )
        if values and h <= values[-1][0]:
            raise InputError(
                field, shown, f"line {k}: altitude_m {h:g} must rise above {values[-1][0]:g}"
            )
        values.append((h, a, b))
    arr = np.array(values)
    if kind[0] == "speed_m_s":
        velocity = from_meteorological(arr[:, 1], arr[:, 2])
    else:
        velocity = np.column_stack([arr[:, 1], arr[:, 2], np.zeros(len(arr))])
    if np.any(np.hypot(velocity[:, 0], velocity[:, 1]) > MAX_WIND):
        raise InputError(field, shown, f"wind speeds must be at most {MAX_WIND:g} m/s")
    return WindProfile(arr[:, 0], velocity)


#: The fastest wind a file may give, m/s (jet streams reach about 100).
MAX_WIND = 150.0


@dataclass(frozen=True)
class Sounding:
    """A radiosonde sounding: pressure (Pa), geometric altitude (m MSL), temperature and
    dew point (K; NaN where not reported) at each level, and the wind profile."""

    station: str
    pressure: np.ndarray
    altitude: np.ndarray
    temperature: np.ndarray
    dew_point: np.ndarray
    wind: WindProfile

    def at(self, altitude: np.ndarray, t=None, position=None) -> np.ndarray:
        """The sounding's wind (…, 3) NED at `altitude` (m MSL)."""
        return self.wind.at(altitude)


_WYOMING = ("PRES", "HGHT", "TEMP", "DWPT", "RELH", "MIXR", "DRCT", "SKNT", "THTA", "THTE", "THTV")


def read_wyoming(path, field: str = "wind.file") -> Sounding:
    """A sounding in the University of Wyoming TEXT:LIST format: an optional station line,
    dashed rules, the header PRES HGHT TEMP DWPT RELH MIXR DRCT SKNT THTA THTE THTV (hPa, m
    geopotential, °C, °C, %, g/kg, degrees from, knots, K) and fixed columns 7 characters
    wide; levels with a value missing are skipped for what needs it."""
    from ramair.files import read_text

    shown = str(path)
    lines = read_text(path, field).splitlines()
    header = next((k for k, ln in enumerate(lines) if ln.split()[:2] == ["PRES", "HGHT"]), None)
    if header is None:
        raise InputError(field, shown, "no header line 'PRES HGHT TEMP …' (Wyoming TEXT:LIST)")
    names = lines[header].split()
    # Older listings give the speed in knots (SKNT), newer ones in m/s (SPED).
    speed_column = "SKNT" if "SKNT" in names else "SPED"
    if "DRCT" not in names or speed_column not in names:
        raise InputError(field, shown, "the sounding has no wind columns (DRCT and SKNT or SPED)")
    station = next((ln.strip() for ln in lines[:header] if ln.strip() and "---" not in ln), "")
    rows, line_of = [], []  # the values, and each row's line in the file
    body = lines[header + 1 :]
    started = False
    for k, line in enumerate(body, start=header + 2):
        text = line.rstrip()
        if text.startswith("---"):
            if started:
                break
            continue
        if not text.strip() or text.split()[0] == "hPa":
            continue
        if ":" in text or (not text.strip()[0].isdigit() and text.strip()[0] not in "-."):
            break  # the station information after the table
        started = True
        cells = [text[i : i + 7].strip() for i in range(0, 7 * len(names), 7)]
        try:
            rows.append([float(c) if c else np.nan for c in cells])
            line_of.append(k)
        except ValueError:
            raise InputError(
                field, shown, f"line {k}: expected numbers in 7-character columns"
            ) from None
    if not rows:
        raise InputError(field, shown, "has no data rows under its header")
    data = np.array(rows)
    col = {name: data[:, names.index(name)] for name in names if name in (*_WYOMING, "SPED")}
    keep = np.isfinite(col["PRES"]) & np.isfinite(col["HGHT"]) & np.isfinite(col["TEMP"])
    if keep.sum() < 2:
        raise InputError(field, shown, "needs at least two levels with pressure and temperature")
    h = geometric_height(col["HGHT"])
    for name, ok in (("HGHT", h[keep]), ("PRES", -col["PRES"][keep])):
        bad = np.flatnonzero(np.diff(ok) <= 0)
        if bad.size:
            raise InputError(
                field,
                shown,
                f"line {line_of[np.flatnonzero(keep)[bad[0] + 1]]}: {name} must rise (and "
                "pressure fall) from level to level",
            )
    speed = col[speed_column] * (KNOT if speed_column == "SKNT" else 1.0)
    windy = np.isfinite(col["DRCT"]) & np.isfinite(speed) & np.isfinite(h)
    if windy.sum() < 2:
        raise InputError(field, shown, "needs at least two levels with a wind (DRCT and SKNT)")
    direction, speed = col["DRCT"][windy], speed[windy]
    bad = np.flatnonzero((direction < 0) | (direction > 360) | (speed < 0) | (speed > MAX_WIND))
    if bad.size:
        raise InputError(
            field,
            shown,
            f"line {line_of[np.flatnonzero(windy)[bad[0]]]}: wind directions must be 0 to "
            f"360° and speeds 0 to {MAX_WIND:g} m/s",
        )
    hw = h[windy]
    if np.any(np.diff(hw) <= 0):
        raise InputError(field, shown, "the wind levels' heights must rise")
    dew = col.get("DWPT", np.full(len(data), np.nan))
    return Sounding(
        station=station,
        pressure=col["PRES"][keep] * 100.0,
        altitude=h[keep],
        temperature=col["TEMP"][keep] + 273.15,
        dew_point=dew[keep] + 273.15,
        wind=WindProfile(hw, from_meteorological(speed, direction)),
    )


#: Names a forecast file may give its coordinates and fields (netCDF; GRIB as read_cell).
_FORECAST_NAMES = {
    "lat": ("latitude", "lat"),
    "lon": ("longitude", "lon"),
    "level": ("isobaricInhPa", "level", "pressure_level", "plev", "isobaric"),
    "time": ("valid_time", "time"),
}


def dew_point_from_humidity(temperature, pressure, specific=None, relative=None) -> np.ndarray:
    """Dew point (K) from the specific humidity q (kg/kg) or the relative humidity (%), at
    temperature (K) and pressure (Pa): the vapour pressure e = q·p/(ε + (1 − ε)·q) or
    RH·e_s(T), then the inverse of Bolton's e = 611.2·exp(17.67·Td/(Td + 243.5))."""
    t = np.asarray(temperature, dtype=float)
    p = np.asarray(pressure, dtype=float)
    if specific is not None:
        q = np.clip(np.asarray(specific, dtype=float), 1e-12, None)
        e = q * p / (0.622 + 0.378 * q)
    else:
        tc = t - 273.15
        e = (
            np.clip(np.asarray(relative, dtype=float), 1e-6, None)
            / 100.0
            * 611.2
            * np.exp(17.67 * tc / (tc + 243.5))
        )
    x = np.log(e / 611.2)
    return 243.5 * x / (17.67 - x) + 273.15


GRIB_SUFFIXES = (".grib", ".grib2", ".grb", ".grb2")
#: A file with one time is used for a wind.time at most this far from it (h): a 3-hourly
#: forecast's own spacing.
SINGLE_TIME_TOLERANCE_H = 3.0


def _open_forecast(path, field: str):
    """A netCDF forecast file as an xarray dataset (through netCDF4)."""
    import xarray as xr

    shown = str(path)
    try:
        return xr.open_dataset(path)
    except FileNotFoundError:
        raise InputError(field, shown, "cannot be read: no such file") from None
    except Exception as exc:  # the readers raise many kinds for a file that is not theirs
        raise InputError(field, shown, f"is not a forecast file xarray can read ({exc})") from None


def _time_as_dimension(ds, name: str | None):
    """Files converted from GRIB by cfgrib give valid_time along `step` (or `time`): make it
    the dimension, so that the interpolation in time reads as for any other file."""
    if name is None or name in ds.dims:
        return ds
    coord = ds[name]
    if coord.ndim == 1 and coord.dims[0] in ds.dims:
        return ds.swap_dims({coord.dims[0]: name})
    return ds  # a single time (0-D): nothing to interpolate


def read_forecast(path, lat: float, lon: float, time=None, field: str = "wind.file") -> Sounding:
    """A forecast on pressure levels (netCDF, or GRIB through ecCodes) as a sounding at one
    place and time: u and v (m/s), temperature t (K), specific (q) or relative (r) humidity
    where given, and height as geopotential height gh (m) or geopotential z (m²/s², over
    g0); interpolated bilinearly to (lat, lon) and linearly in `time` (numpy datetime64 or
    ISO text; default the file's only time). Longitudes may run −180…180 or 0…360.

    GRIB files are read message by message with ecCodes (`ramair.environment.grib.read_cell`): only
    the isobaric u, v, t, gh or z, q or r messages, and of each only the four grid points
    around the drop zone — what a planner needs from a forecast of a continent."""
    if str(path).lower().endswith(GRIB_SUFFIXES) and os.path.isfile(path):
        from ramair.environment.grib import check_grib, decode_isolated, eccodes_or_error

        eccodes_or_error(path, field)
        check_grib(path, field)
        return decode_isolated(_read_grib, (path, lat, lon, time, field), path, field)
    return _read_forecast(path, lat, lon, time, field)


def _read_forecast(path, lat: float, lon: float, time, field: str) -> Sounding:
    with _open_forecast(path, field) as ds:
        return _sounding_from(ds, str(path), lat, lon, time, field)


def _read_grib(path, lat: float, lon: float, time, field: str) -> Sounding:
    from ramair.environment.grib import read_cell

    return _sounding_from(read_cell(path, lat, lon, field), str(path), lat, lon, time, field)


def _sounding_from(ds, shown: str, lat: float, lon: float, time, field: str) -> Sounding:
    """The sounding at (lat, lon, time) of a forecast dataset on pressure levels."""

    def name(kind):
        return next((n for n in _FORECAST_NAMES[kind] if n in ds.coords or n in ds.dims), None)

    coords = {k: name(k) for k in _FORECAST_NAMES}
    for kind in ("lat", "lon", "level"):
        if coords[kind] is None:
            raise InputError(
                field, shown, f"has no {kind} coordinate ({', '.join(_FORECAST_NAMES[kind])})"
            )
    missing = [v for v in ("u", "v", "t") if v not in ds]
    if missing:
        raise InputError(
            field, shown, f"has no {', '.join(missing)} field (wind u, v and temperature t)"
        )
    if "gh" not in ds and "z" not in ds:
        raise InputError(field, shown, "has no height: give gh (m) or z (m²/s²)")
    from ramair.environment import forecast_cf

    # by the file's own CF metadata: its units, a grid that can be read, its seam
    forecast_cf.check_grid(ds, coords, shown, field)
    ds = forecast_cf.normalised(ds, coords["level"], shown, field)
    ds = forecast_cf.real_time(ds, coords["time"], shown, field)
    ds = _time_as_dimension(ds, coords["time"])
    # interpolation wants ascending coordinates; GRIB lists latitudes north to south
    ds = ds.sortby([coords["lat"], coords["lon"]])
    ds, lon = forecast_cf.wrap_longitudes(ds, coords["lon"], lon)
    forecast_cf.check_values({"level": ds[coords["level"]].values}, shown, field)
    where = {}
    for kind, value in (("lat", lat), ("lon", lon)):
        c = ds[coords[kind]].values
        if not (c.min() <= value <= c.max()):
            raise InputError(
                field,
                shown,
                f"the drop zone's {kind} {value:g} lies outside the grid "
                f"({c.min():g} to {c.max():g})",
            )
        where[coords[kind]] = value
    if coords["time"] is not None and ds[coords["time"]].size > 1:
        times = ds[coords["time"]].values
        if time is None:
            raise InputError(field, shown, "holds several times: give the mission's wind.time")
        t = np.datetime64(time)
        if not (times.min() <= t <= times.max()):
            raise InputError(
                field,
                shown,
                f"time {time} lies outside the file ({times.min()} to {times.max()})",
            )
        where[coords["time"]] = t
    elif coords["time"] is not None and time is not None:
        only = np.ravel(ds[coords["time"]].values)[0]
        gap = abs((np.datetime64(time) - only) / np.timedelta64(1, "h"))
        if gap > SINGLE_TIME_TOLERANCE_H:
            raise InputError(
                field,
                shown,
                f"holds one time, {only}, and the mission's wind.time {time} is {gap:.0f} h "
                f"from it (at most {SINGLE_TIME_TOLERANCE_H:g} h)",
            )
    at = ds.interp(where)
    for dim in [d for d in at.dims if d != coords["level"]]:
        if at.sizes[dim] != 1:  # an ensemble's members, say: not ours to choose
            raise InputError(
                field,
                shown,
                f"has a dimension {dim!r} of {at.sizes[dim]} values to choose from",
            )
        at = at.isel({dim: 0})
    level_hpa = at[coords["level"]].values.astype(float)
    height = at["gh"].values if "gh" in at else at["z"].values / 9.80665
    order = np.argsort(-level_hpa)  # the ground first
    p = level_hpa[order] * 100.0
    h = geometric_height(np.asarray(height, dtype=float)[order])
    temperature = np.asarray(at["t"].values, dtype=float)[order]
    if "q" in at:
        dew = dew_point_from_humidity(temperature, p, specific=at["q"].values[order])
    elif "r" in at:
        dew = dew_point_from_humidity(temperature, p, relative=at["r"].values[order])
    else:
        dew = np.full(p.size, np.nan)
    u = np.asarray(at["u"].values, dtype=float)[order]
    v = np.asarray(at["v"].values, dtype=float)[order]
    forecast_cf.check_values(
        {
            "u": u,
            "v": v,
            "t": temperature,
            "gh": np.asarray(height, dtype=float),
            "q": at["q"].values if "q" in at else None,
            "r": at["r"].values if "r" in at else None,
        },
        shown,
        field,
    )
    values = np.column_stack([h, p, temperature, u, v])
    if not np.all(np.isfinite(values)):
        raise InputError(field, shown, "has missing values at the drop zone")
    if np.any(np.diff(h) <= 0):
        raise InputError(field, shown, "its heights do not rise as the pressure falls")
    # u is the eastward and v the northward wind: the air's velocity, north, east, down
    wind = WindProfile(h, np.column_stack([v, u, np.zeros_like(u)]))
    return Sounding("forecast", p, h, temperature, dew, wind)
