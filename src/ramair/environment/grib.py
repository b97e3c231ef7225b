"""Reading GRIB forecasts with ecCodes, guarded against damaged files.

`read_cell` takes from a GRIB file only what a drop-zone sounding needs: the isobaric wind,
temperature, height and humidity messages, and of each the four grid points around the drop
zone — one pass, decoding four values a message, so that a forecast of a continent reads in
a fraction of a second. (cfgrib, which builds the whole dataset, costs about 4 ms a message
here: 2 s for a 465-message regional file against 0.2 s this way.)

ecCodes is C: a truncated download or a flipped byte can make it crash the process or loop
for ever rather than raise. So a GRIB file is first walked here — every message's length,
its end marker, the sections' chain and, for the common templates, that the grid's point
count and the packed data's length agree — and then decoded in a child process with a time
limit, so that what slips past the walk still ends in one line naming the file.
"""

from __future__ import annotations

import faulthandler
import mmap
import multiprocessing
import os
import sys

import numpy as np

from ramair.errors import InputError

#: Seconds allowed to decode a GRIB file: a base plus a share per megabyte.
DECODE_SECONDS, DECODE_SECONDS_PER_MB = 30.0, 0.5


def _u(data, at: int, size: int) -> int:
    return int.from_bytes(data[at : at + size], "big")


def _grib2_sections(data, start: int, end: int, problem) -> None:
    """Walk a GRIB2 message's sections 1…7 between start (after section 0) and end (before
    '7777'); check the grid's point count (template 3.0) and the packed length (5.0)."""
    at, points, packed, bits = start, None, None, None
    while at < end:
        if at + 5 > end:
            problem("a section runs past the end of its message")
        length, number = _u(data, at, 4), data[at + 4]
        if length < 5 or at + length > end or not 1 <= number <= 7:
            problem(f"section {number} at byte {at} has an impossible length {length}")
        if number == 3 and length >= 38 and _u(data, at + 12, 2) == 0:
            points = _u(data, at + 6, 4)
            ni, nj = _u(data, at + 30, 4), _u(data, at + 34, 4)
            if ni * nj != points:
                problem(f"its grid is {ni} × {nj} points but says it holds {points}")
        if number == 5 and length >= 20:
            packed = _u(data, at + 5, 4)
            bits = data[at + 19] if _u(data, at + 9, 2) == 0 else None
        if number == 7 and packed is not None and bits is not None:
            if (length - 5) * 8 < packed * bits:
                problem(f"its data section holds {length - 5} bytes, too few for {packed} values")
        at += length
    if at != end:
        problem("its sections do not fill the message")


def check_grib(path, field: str) -> int:
    """Walk the GRIB file at `path` message by message; return the number of messages.

    Raises InputError naming the message and byte where the file stops making sense."""
    shown = str(path)
    try:
        f = open(path, "rb")
    except OSError as exc:
        raise InputError(field, shown, f"cannot be read ({exc.strerror})") from None
    with f:
        if os.fstat(f.fileno()).st_size == 0:
            raise InputError(field, shown, "is empty")
        with mmap.mmap(f.fileno(), 0, access=mmap.ACCESS_READ) as data:
            at, count = 0, 0
            size = len(data)
            while at < size:
                if data[at : at + 4] != b"GRIB":
                    if not data[at:].strip(b"\0 \r\n\t"):
                        break  # padding after the last message
                    raise InputError(
                        field, shown, f"byte {at} should begin a GRIB message but does not"
                    )

                def problem(text, count=count):
                    raise InputError(field, shown, f"GRIB message {count + 1}: {text}")

                if at + 16 > size:
                    problem("is cut short")
                edition = data[at + 7]
                if edition == 2:
                    total = _u(data, at + 8, 8)
                elif edition == 1:
                    total = _u(data, at + 4, 3)
                else:
                    problem(f"has edition {edition}, not 1 or 2")
                if total < 20 or at + total > size:
                    problem(f"says it is {total} bytes long; the file ends before that")
                if data[at + total - 4 : at + total] != b"7777":
                    problem("does not end with 7777")
                if edition == 2:
                    _grib2_sections(data, at + 16, at + total - 4, problem)
                at += total
                count += 1
    if count == 0:
        raise InputError(field, shown, "holds no GRIB message")
    return count


def _child(conn, function, args) -> None:
    # ecCodes prints its complaints to fd 2: the child's own stderr is closed so that what
    # reaches the user is the one line of the error
    faulthandler.disable()
    os.dup2(os.open(os.devnull, os.O_WRONLY), 2)
    try:
        conn.send(("ok", function(*args)))
    except InputError as exc:
        conn.send(("input", (exc.field, exc.value, exc.allowed)))
    except Exception as exc:  # reported by the parent with the file's name
        conn.send(("other", f"{type(exc).__name__}: {exc}"))
    finally:
        conn.close()


def decode_isolated(function, args: tuple, path, field: str):
    """`function(*args)` in a child process, its result sent back; a crash or a time-out of
    the decoder becomes an InputError naming the file instead of ending this process."""
    shown = str(path)
    limit = DECODE_SECONDS + DECODE_SECONDS_PER_MB * os.path.getsize(path) / 1e6
    # fork is quick and needs nothing pickled, but is safe only on Linux
    context = multiprocessing.get_context("fork" if sys.platform == "linux" else "spawn")
    parent, child = context.Pipe(duplex=False)
    process = context.Process(target=_child, args=(child, function, args), daemon=True)
    process.start()
    child.close()
    try:
        if not parent.poll(limit):
            process.kill()
            raise InputError(
                field,
                shown,
                f"the GRIB decoder took over {limit:.0f} s; is it damaged?",
            )
        try:
            kind, value = parent.recv()
        except EOFError:
            process.join()
            raise InputError(
                field,
                shown,
                f"the GRIB decoder crashed on it (exit {process.exitcode}); is it damaged?",
            ) from None
    finally:
        parent.close()
        process.join(timeout=5)
        if process.is_alive():  # interrupted, or the decoder will not stop
            process.kill()
            process.join()
    if kind == "ok":
        return value
    if kind == "input":
        raise InputError(*value)
    raise InputError(field, shown, f"could not be decoded ({value})")


def eccodes_or_error(path, field: str) -> None:
    """Raise a clear InputError if the GRIB decoder is not installed."""
    try:
        import eccodes  # noqa: F401
    except (ImportError, RuntimeError):  # RuntimeError: the Python module without its library
        raise InputError(
            field, str(path), "is GRIB, which needs ecCodes: pip install 'ramair[grib]'"
        ) from None


#: The fields a forecast gives the planner, by ecCodes short name.
FORECAST_FIELDS = ("u", "v", "t", "gh", "z", "q", "r")


#: GRIB2 (discipline, parameter category, parameter number) of the forecast fields: read as
#: three integers, they cost a tenth of the shortName concept ecCodes would evaluate.
GRIB2_PARAMETERS = {
    (0, 2, 2): "u",
    (0, 2, 3): "v",
    (0, 0, 0): "t",
    (0, 3, 5): "gh",
    (0, 3, 4): "z",
    (0, 1, 0): "q",
    (0, 1, 1): "r",
}


def _short_name(eccodes, h) -> str:
    """The message's field: by its GRIB2 parameter numbers, or (GRIB1) by ecCodes' name."""
    if eccodes.codes_get(h, "editionNumber") == 2:
        key = tuple(
            eccodes.codes_get(h, k) for k in ("discipline", "parameterCategory", "parameterNumber")
        )
        return GRIB2_PARAMETERS.get(key, "")
    return eccodes.codes_get(h, "shortName")


def _bracket(first: float, last: float, count: int, value: float, kind: str, problem):
    """Indices (k, k + 1) of the two grid lines around `value` on a regular axis from
    `first` to `last` in `count` steps, and the two coordinates."""
    if count < 2:
        problem(f"its grid has {count} {kind} line(s); interpolation needs two")
    step = (last - first) / (count - 1)
    s = (value - first) / step
    if not -1e-9 <= s <= count - 1 + 1e-9:
        lo, hi = sorted((first, last))
        problem(f"the drop zone's {kind} {value:g} lies outside the grid ({lo:g} to {hi:g})")
    k = min(int(np.floor(s)), count - 2)
    return k, first + k * step, first + (k + 1) * step


def read_cell(path, lat: float, lon: float, field: str):
    """The grid cell around (lat, lon) of every isobaric forecast field in a GRIB file, as
    an xarray Dataset (time, isobaricInhPa, latitude 2, longitude 2) — one pass with
    ecCodes, decoding four values of each message it needs and skipping the rest.

    Regular latitude-longitude grids only (GFS, ECMWF open data, ICON-global's regridded
    output); the file may hold other levels and fields, which are passed over."""
    import eccodes
    import xarray as xr

    shown = str(path)

    def problem(text):
        raise InputError(field, shown, text)

    cells: dict[tuple[str, float, np.datetime64], np.ndarray] = {}
    where = None
    # NCEP's GFS and NAM pack u and v as two fields of one GRIB2 message: with ecCodes'
    # multi-field support each field comes as a handle of its own (without it, the first
    # field alone, and the file seemed to have no v)
    eccodes.codes_grib_multi_support_on()
    try:
        with open(path, "rb") as f:
            while (h := eccodes.codes_grib_new_from_file(f)) is not None:
                try:
                    where = _take(eccodes, h, lat, lon, where, cells, problem)
                except eccodes.CodesInternalError as exc:
                    problem(f"could not be decoded ({exc})")
                finally:
                    eccodes.codes_release(h)
    finally:
        eccodes.codes_grib_multi_support_off()
    if not cells:
        problem("holds no isobaric u, v, t, gh or z messages")
    names = sorted({k[0] for k in cells})
    levels = np.array(sorted({k[1] for k in cells}, reverse=True))
    times = np.array(sorted({k[2] for k in cells}))
    lats, lons = where[2], where[3]
    data = {}
    for name in names:
        block = np.full((times.size, levels.size, 2, 2), np.nan)
        for (n, level, when), values in cells.items():
            if n == name:
                block[np.searchsorted(times, when), np.flatnonzero(levels == level)[0]] = values
        data[name] = (("time", "isobaricInhPa", "latitude", "longitude"), block)
    return xr.Dataset(
        data,
        coords={
            "time": times,
            "isobaricInhPa": levels,
            "latitude": np.array(lats),
            "longitude": np.array(lons),
        },
    )


def _take(eccodes, h, lat: float, lon: float, where, cells: dict, problem):
    """Put the 2 × 2 values around (lat, lon) of message field `h` into cells[(name, level,
    time)] if it is an isobaric forecast field; return the grid cell `where` (its grid, the
    four indices, the cell's latitudes and longitudes), found at the first such field."""
    name = _short_name(eccodes, h)
    if name not in FORECAST_FIELDS:
        return where
    if eccodes.codes_get(h, "typeOfLevel") != "isobaricInhPa":
        return where
    ni, nj = eccodes.codes_get(h, "Ni"), eccodes.codes_get(h, "Nj")
    grid = (
        eccodes.codes_get(h, "latitudeOfFirstGridPointInDegrees"),
        eccodes.codes_get(h, "latitudeOfLastGridPointInDegrees"),
        eccodes.codes_get(h, "longitudeOfFirstGridPointInDegrees"),
        eccodes.codes_get(h, "longitudeOfLastGridPointInDegrees"),
        ni,
        nj,
        eccodes.codes_get(h, "jPointsAreConsecutive"),
        eccodes.codes_get(h, "iScansNegatively"),
    )
    if where is not None and where[0] != grid:
        problem(
            f"its {name} messages are on another grid than its first ones; "
            "ramair reads forecasts whose fields share one grid"
        )
    if where is None:
        kind = eccodes.codes_get(h, "gridType")  # a string: costly, so once a grid
        if kind != "regular_ll":
            problem(f"has a {kind} grid; ramair reads regular latitude-longitude grids")
        la0, la1, lo0, lo1 = grid[:4]
        if grid[6] or grid[7]:
            problem(
                "scans its grid in an order ramair does not read (columns first, or east to west)"
            )
        if lo1 < lo0:
            lo1 += 360.0  # a grid across the 0° (or 180°) meridian
        step = (lo1 - lo0) / (ni - 1) if ni > 1 else 0.0
        x = lo0 + (lon - lo0) % 360.0  # the drop zone in the grid's convention
        j, lat_a, lat_b = _bracket(la0, la1, nj, lat, "lat", problem)
        if ni > 1 and abs(ni * step - 360.0) < 1e-6 * 360.0 and x > lo1:
            i, lon_a, lon_b = ni - 1, lo1, lo1 + step  # a global grid's last cell
        else:
            i, lon_a, lon_b = _bracket(lo0, lo1, ni, x, "lon", problem)
        index = [
            j * ni + i,
            j * ni + (i + 1) % ni,
            (j + 1) * ni + i,
            (j + 1) * ni + (i + 1) % ni,
        ]
        shift = x - lon  # a whole number of turns: the cell in the caller's degrees
        where = (grid, index, (lat_a, lat_b), (lon_a - shift, lon_b - shift))
    values = np.asarray(eccodes.codes_get_double_elements(h, "values", where[1]))
    if eccodes.codes_get(h, "bitmapPresent"):
        values[values == eccodes.codes_get(h, "missingValue")] = np.nan
    date, hhmm = (
        eccodes.codes_get(h, "validityDate"),
        eccodes.codes_get(h, "validityTime"),
    )
    when = np.datetime64(
        f"{date // 10000:04d}-{date // 100 % 100:02d}-{date % 100:02d}T"
        f"{hhmm // 100:02d}:{hhmm % 100:02d}",
        "ns",
    )
    key = (name, float(eccodes.codes_get(h, "level")), when)
    if key in cells:
        problem(
            f"holds {name} at {key[1]:g} hPa for {when} twice (an ensemble? give one member's file)"
        )
    cells[key] = values.reshape(2, 2)
    return where
