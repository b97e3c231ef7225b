"""Speed of release planning (§1). Run: python benchmarks/bench_mission.py"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import numpy as np
from _timing import median_time

from ramair.environment.wind import read_wyoming
from ramair.mission import load_mission, plan

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def main() -> None:
    sounding = EXAMPLES / "missions" / "norman-sounding.txt"
    t = median_time(lambda: read_wyoming(sounding))
    print(f"reading the shipped sounding (21 levels): {t * 1e3:.2f} ms")
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        h = np.linspace(0.0, 12_000.0, 100)
        rows = "".join(f"{a:.1f},{5 + 40 * a / 12000:.2f},{200 + 70 * a / 12000:.1f}\n" for a in h)
        (folder / "wind.csv").write_text("altitude_m,speed_m_s,direction_from_deg\n" + rows)
        text = (EXAMPLES / "missions" / "standard-35000ft-20km.toml").read_text()
        text = text.replace(
            'system = "../standard-300m2.toml"', f'system = "{EXAMPLES / "standard-300m2.toml"}"'
        )
        text = text.replace('source = "none"', 'source = "profile"\nfile = "wind.csv"')
        (folder / "m.toml").write_text(text)
        mission = load_mission(folder / "m.toml")
        t = median_time(lambda: plan(mission))
        print(f"a plan from 35,000 ft with a 100-level profile: {t * 1e3:.1f} ms")
        t = median_time(lambda: plan(load_mission(folder / "m.toml")))
        print(f"… including reading the mission, system and profile files: {t * 1e3:.1f} ms")
        p = plan(mission)
        north, east = np.meshgrid(np.linspace(-60e3, 60e3, 100), np.linspace(-60e3, 60e3, 100))
        t = median_time(lambda: plan(mission).margins(north, east))
        print(f"a LAR on a 100 × 100 grid of release points (plan included): {t * 1e3:.1f} ms")
        t = median_time(lambda: p.margins(north, east))
        print(f"… the grid alone, from the plan's brake envelope: {t * 1e3:.2f} ms")
        flown = load_mission(EXAMPLES / "missions" / "standard-25000ft-flown.toml")
        t = median_time(lambda: plan(flown))
        print(f"a plan with the deployment flown (fall, opening, settling): {t * 1e3:.0f} ms")
        forecasts(folder)


def forecasts(folder: Path) -> None:
    """A regional forecast like a GFS 0.25° cut-out: 31 pressure levels, 81 × 81 points,
    3 times, u, v, t, gh, q; written as netCDF (and GRIB2 if eccodes is installed)."""
    import xarray as xr

    from ramair.environment.wind import read_forecast

    levels = np.array([1000, 975, 950, 925, 900, 850, 800, 750, 700, 650, 600, 550, 500, 450,
                       400, 350, 300, 250, 200, 150, 100, 70, 50, 40, 30, 20, 15, 10, 7, 5, 3.0],
                      dtype=float)  # fmt: skip
    lats, lons = np.linspace(25.0, 45.0, 81), np.linspace(-107.0, -87.0, 81)
    times = np.array(["2026-12-15T12", "2026-12-15T15", "2026-12-15T18"], dtype="datetime64[ns]")
    p = levels[None, :, None, None] * 100.0
    shape = (times.size, levels.size, lats.size, lons.size)
    gh = np.broadcast_to(44330.8 * (1 - (p / 101325.0) ** 0.190263), shape)
    t = np.broadcast_to(np.maximum(288.15 - 0.0065 * gh, 216.65), shape)
    fields = {
        "gh": gh,
        "t": t,
        "u": 5.0 + 0.003 * gh + 0.2 * (lats[None, None, :, None] - 35.0) + 0 * t,
        "v": 2.0 - 0.001 * gh + 0.1 * (lons[None, None, None, :] + 97.0) + 0 * t,
        "q": np.broadcast_to(0.008 * (p / 101325.0) ** 3, shape),
    }
    dims = ("time", "isobaricInhPa", "latitude", "longitude")
    ds = xr.Dataset(
        {k: (dims, np.ascontiguousarray(v, dtype=np.float32)) for k, v in fields.items()},
        coords={"time": times, "isobaricInhPa": levels, "latitude": lats, "longitude": lons},
    )
    path = folder / "forecast.nc"
    ds.to_netcdf(path)
    size = path.stat().st_size / 1e6
    t_nc = median_time(lambda: read_forecast(path, 35.18, -97.44, "2026-12-15T13:30"))
    print(f"reading a forecast for one drop zone, netCDF ({size:.0f} MB): {t_nc * 1e3:.0f} ms")
    try:
        import eccodes
    except ImportError:
        print("(GRIB: eccodes is not installed; pip install 'ramair[grib]')")
        return
    grib = folder / "forecast.grib2"
    with open(grib, "wb") as f:
        for k, hours in enumerate((0, 3, 6)):
            for j, level in enumerate(levels):
                for name, values in fields.items():
                    h = eccodes.codes_grib_new_from_samples("regular_ll_pl_grib2")
                    eccodes.codes_set_key_vals(h, {
                        "Ni": lons.size, "Nj": lats.size,
                        "latitudeOfFirstGridPointInDegrees": lats[-1],
                        "latitudeOfLastGridPointInDegrees": lats[0],
                        "longitudeOfFirstGridPointInDegrees": lons[0] + 360.0,
                        "longitudeOfLastGridPointInDegrees": lons[-1] + 360.0,
                        "iDirectionIncrementInDegrees": 0.25, "jDirectionIncrementInDegrees": 0.25,
                        "dataDate": 20261215, "dataTime": 1200, "stepUnits": 1,
                        "forecastTime": hours, "typeOfLevel": "isobaricInhPa",
                        "level": int(level), "shortName": name,
                        "bitsPerValue": 16,
                    })  # fmt: skip
                    eccodes.codes_set_values(h, np.ravel(values[k, j][::-1]).astype(float))
                    eccodes.codes_write(h, f)
                    eccodes.codes_release(h)
    size = grib.stat().st_size / 1e6
    t_grib = median_time(lambda: read_forecast(grib, 35.18, -97.44, "2026-12-15T13:30"), repeat=3)
    print(f"… the same as GRIB2 ({size:.0f} MB, 465 messages): {t_grib * 1e3:.0f} ms")


if __name__ == "__main__":
    main()
