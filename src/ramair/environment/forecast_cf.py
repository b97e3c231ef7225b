"""A forecast file read by its CF metadata: each field's `units` converted to what the
planner computes in (through cf-xarray's UDUNITS registry for pint), the grid checked for
what ramair can interpolate (one-dimensional, strictly ordered coordinates, several pressure
levels), a global grid wrapped at its seam, and the values at the drop zone held to what
the atmosphere can be — so that a missing value nobody declared (GFS's 9.999e20), levels in
Pa, geopotential height stored as `z`, winds in knots or temperatures in °C end in the
right numbers or one line naming the file and the field, never in a plan.

Kept apart from `ramair.environment.wind` (whose text every compiled kernel's cache is keyed by) so
that the readers can change without recompiling the flight.
"""

from __future__ import annotations

import numpy as np

from ramair.errors import InputError

#: The unit each field is computed in, by its name in the file.
FIELD_UNITS = {"u": "m/s", "v": "m/s", "t": "K", "gh": "m", "q": "1", "r": "percent"}
#: What the atmosphere can be at a drop zone (SI as FIELD_UNITS): a value beyond is a
#: missing value or a wrong unit, and the file is refused naming it.
LIMITS = {
    "u": (-150.0, 150.0),
    "v": (-150.0, 150.0),
    "t": (150.0, 350.0),
    "gh": (-1000.0, 80_000.0),
    "q": (0.0, 0.1),
    "r": (0.0, 110.0),
    "level": (0.1, 1100.0),
}
#: Fields a level may lack: the humidity (GFS gives r at 25 of its 26 levels), whose dew
#: point the planner then goes without.
OPTIONAL = frozenset({"q", "r"})
#: Standard gravity (m/s²): geopotential z over it is geopotential height.
G0 = 9.80665


def _registry():
    from cf_xarray.units import units

    return units


def _factor(units, text: str, target: str, name: str, field: str):
    """(scale, offset) taking values in `text` units to `target`; an InputError if the
    units are not units, or not of the target's kind."""
    try:
        one = units.Quantity(1.0, text).to(target).magnitude
        zero = units.Quantity(0.0, text).to(target).magnitude
    except Exception as exc:  # pint's errors: undefined units, dimensionality
        raise InputError(
            f"{field} {name}.units", text, f"must be units of {target} ({type(exc).__name__})"
        ) from None
    return one - zero, zero


def normalised(ds, level: str, shown: str, field: str):
    """`ds` with its fields in FIELD_UNITS and its `level` coordinate in hPa, by their
    `units` attributes (none: taken as already so); `z` stored as a height (its units a
    length) becomes `gh`, `z` as geopotential is kept in m²/s²."""
    units = _registry()
    if "z" in ds and "gh" not in ds:
        text = ds["z"].attrs.get("units")
        if text is not None and units.Quantity(1.0, text).check("[length]"):
            ds = ds.rename({"z": "gh"})
    conversions = dict(FIELD_UNITS)
    conversions["z"] = "m**2/s**2"
    for name, target in conversions.items():
        if name not in ds:
            continue
        text = ds[name].attrs.get("units")
        if text is None:
            continue
        if target == "percent" and text.strip() in ("%", "percent"):
            continue
        if target == "percent" and text.strip() in ("1", "fraction", ""):
            ds = ds.assign({name: ds[name] * 100.0})
            continue
        scale, offset = _factor(units, text, target, name, field)
        if (scale, offset) != (1.0, 0.0):
            ds = ds.assign({name: ds[name] * scale + offset})
    text = ds[level].attrs.get("units")
    if text is not None:
        scale, offset = _factor(units, text, "hPa", level, field)
        if (scale, offset) != (1.0, 0.0):
            ds = ds.assign_coords({level: ds[level] * scale + offset})
    return ds


def check_grid(ds, coords: dict, shown: str, field: str) -> None:
    """Refuse, in one line, a grid ramair cannot interpolate on: coordinates that are not
    one-dimensional (a curvilinear grid), repeated, or a single pressure level."""
    for kind in ("lat", "lon", "level", "time"):
        name = coords.get(kind)
        if name is None:
            continue
        c = ds[name]
        if kind == "level" and c.ndim == 0:
            raise InputError(field, shown, f"has one pressure level ({name}); give several")
        if kind == "time" and c.ndim == 0:
            continue
        if c.ndim != 1:
            raise InputError(
                field,
                shown,
                f"its {name} is {c.ndim}-dimensional (a curvilinear grid); ramair reads "
                "regular latitude-longitude grids",
            )
        values = c.values
        if np.unique(values).size != values.size:
            raise InputError(field, shown, f"repeats a value of its {name} coordinate")
    if ds[coords["level"]].size < 2:
        raise InputError(field, shown, "has one pressure level; give several")


def wrap_longitudes(ds, lon_name: str, lon: float):
    """`ds` (longitudes ascending) and the drop zone's longitude in the grid's own turn; a
    global grid gets its first column again one turn on, so that a drop zone in the last
    cell — west of Greenwich on a 0…360° grid, east of the antimeridian on a −180…180° one
    — lies inside it."""
    import xarray as xr

    c = ds[lon_name].values.astype(float)
    first = c[0]
    x = first + (lon - first) % 360.0
    if c.size >= 2:
        step = float(np.median(np.diff(c)))
        if abs(c[-1] + step - (first + 360.0)) < 1e-6 * 360.0 and x > c[-1]:
            seam = ds.isel({lon_name: [0]}).assign_coords({lon_name: [first + 360.0]})
            ds = xr.concat([ds, seam], dim=lon_name)
    return ds, x


def check_values(values: dict, shown: str, field: str) -> None:
    """Refuse the drop zone's profile where a field lies beyond LIMITS (a missing value not
    declared as one, or units not the file's), naming the field and the worst value."""
    for name, data in values.items():
        if name not in LIMITS or data is None:
            continue
        a = np.asarray(data, dtype=float)
        low, high = LIMITS[name]
        bad = (a < low) | (a > high)
        if name not in OPTIONAL:
            bad |= ~np.isfinite(a)
        if np.any(bad):
            worst = a[bad][0]
            raise InputError(
                f"{field} {name}",
                float(worst),
                f"at the drop zone in {shown}: must be {low:g} to {high:g} "
                f"{'hPa' if name == 'level' else FIELD_UNITS[name]} (a missing value, or the "
                "wrong units?)",
            )


def real_time(ds, time: str | None, shown: str, field: str):
    """`ds` with its times as real (proleptic Gregorian) instants: a model's no-leap,
    all-leap or 360-day calendar converted date for date (it failed comparing calendars
    before); one that cannot be is refused in one line."""
    if time is None or time not in ds.coords:
        return ds
    values = np.ravel(ds[time].values)
    if values.size == 0 or np.issubdtype(values.dtype, np.datetime64):
        return ds
    calendar = getattr(values[0], "calendar", None)
    if calendar is None:
        return ds
    try:
        if ds[time].ndim == 0 or time not in ds.dims:
            import pandas as pd

            real = [pd.Timestamp(v.isoformat()).to_datetime64() for v in values]
            return ds.assign_coords({time: (ds[time].dims, np.reshape(real, ds[time].shape))})
        # a 360-day calendar's days are matched date for date: the dates the world does
        # not have (30 February) are dropped
        align = "date" if calendar == "360_day" else None
        return ds.convert_calendar("standard", dim=time, use_cftime=False, align_on=align)
    except (ValueError, TypeError, OverflowError) as exc:
        raise InputError(
            f"{field} {time}",
            calendar,
            f"in {shown}: a calendar ramair cannot place in real time ({exc})",
        ) from None
