"""The air a system flies in: atmosphere, wind field, ground elevation and geodetic origin.

One object the analyses take, so that density altitude and height above ground are separate
things: the default environment (ISA, calm, ground at 0 m, origin at 0°, 0°) gives the
results the analyses gave before they took one.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ramair.environment.atmosphere import StandardAtmosphere
from ramair.environment.wind import WindProfile
from ramair.errors import InputError


@dataclass(frozen=True)
class GeodeticPoint:
    """A point on the WGS-84 ellipsoid: latitude and longitude (deg), altitude (m MSL)."""

    lat: float
    lon: float
    altitude: float = 0.0

    def __post_init__(self) -> None:
        for name, value, limit in (("lat", self.lat, 90.0), ("lon", self.lon, 180.0)):
            if not (np.isfinite(value) and abs(value) <= limit):
                raise InputError(name, value, f"must be between -{limit:g} and {limit:g} degrees")
        if not (np.isfinite(self.altitude) and -1000.0 <= self.altitude <= 30_000.0):
            raise InputError("altitude_m", self.altitude, "must be between -1000 and 30000 m")

    def to_dict(self) -> dict:
        return {"lat": self.lat, "lon": self.lon, "altitude_m": self.altitude}


@dataclass(frozen=True)
class Environment:
    """atmosphere: anything with `density(altitude)` (kg/m³; ISA by default); wind: anything
    with `at(altitude)` giving the air velocity (…, 3) NED in m/s (calm by default);
    ground: the ground's elevation, m MSL; origin: where local NED axes start."""

    atmosphere: object = field(default_factory=StandardAtmosphere)
    wind: object = field(default_factory=WindProfile.calm)
    ground: float = 0.0
    origin: GeodeticPoint = field(default_factory=lambda: GeodeticPoint(0.0, 0.0, 0.0))

    def density(self, altitude):
        """Air density (kg/m³) at `altitude` (m MSL)."""
        return self.atmosphere.density(altitude)

    def wind_at(self, altitude, t=None, position=None) -> np.ndarray:
        """Air velocity (…, 3) NED (m/s) at `altitude` (m MSL), time `t` (s) and NED
        `position` (m); sources that depend on altitude only ignore the rest."""
        return np.asarray(self.wind.at(altitude, t, position), dtype=float)
