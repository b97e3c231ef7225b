"""International Standard Atmosphere, from the `ambiance` library (ICAO 1993)."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache, lru_cache

import numpy as np
from ambiance import Atmosphere as _Ambiance

from ramair.errors import InputError

#: Altitude range the ICAO tables cover (geometric height, m).
MIN_ALTITUDE = -5004.0
MAX_ALTITUDE = 81020.0


@dataclass(frozen=True)
class AirState:
    """Air at one or more altitudes: density kg/m³, pressure Pa, temperature K."""

    altitude: np.ndarray
    density: np.ndarray
    pressure: np.ndarray
    temperature: np.ndarray


@lru_cache(maxsize=4096)
def _isa_scalar(h: float) -> tuple[float, float, float]:
    air = _Ambiance(np.array([h]))
    return float(air.density[0]), float(air.pressure[0]), float(air.temperature[0])


def isa(altitude: float | np.ndarray) -> AirState:
    """ISA air state at geometric `altitude` (m above mean sea level); broadcasts over arrays.
    A single altitude is remembered (ambiance costs about 2 ms a call, and a trim or a
    sweep asks for the same few altitudes again and again)."""
    h = np.asarray(altitude, dtype=float)
    if h.ndim == 0 and MIN_ALTITUDE <= float(h) <= MAX_ALTITUDE:
        rho, p, t = _isa_scalar(float(h))
        return AirState(altitude=h, density=np.asarray(rho), pressure=np.asarray(p),
                        temperature=np.asarray(t))  # fmt: skip
    if not np.all(np.isfinite(h)) or np.any(h < MIN_ALTITUDE) or np.any(h > MAX_ALTITUDE):
        bad = h[~((h >= MIN_ALTITUDE) & (h <= MAX_ALTITUDE))].ravel()
        raise InputError(
            "altitude",
            float(bad[0]) if bad.size else float(np.ravel(h)[0]),
            f"must be between {MIN_ALTITUDE:g} and {MAX_ALTITUDE:g} m",
        )
    air = _Ambiance(h.ravel())
    shape = h.shape
    return AirState(
        altitude=h,
        density=air.density.reshape(shape),
        pressure=air.pressure.reshape(shape),
        temperature=air.temperature.reshape(shape),
    )


def density(altitude: float | np.ndarray) -> np.ndarray | float:
    """ISA air density (kg/m³) at geometric `altitude` (m); a float for a float."""
    rho = isa(altitude).density
    return float(rho) if rho.ndim == 0 else rho


#: Specific gas constant of dry air, J/(kg·K), and the ratio of the gas constants of dry
#: air and water vapour.
R_DRY = 287.05287
EPSILON = 0.622


#: Standard gravity (m/s²) and the Earth radius of the geopotential convention (m).
G_STANDARD = 9.80665
R_EARTH = 6_356_766.0


@dataclass(frozen=True)
class StandardAtmosphere:
    """ISA, optionally hotter or colder by `temperature_offset` ΔT (K) at every altitude.

    The ISA+ΔT column is in hydrostatic balance with sea-level pressure 101,325 Pa: with
    geopotential height H, ln(p/p_ISA) = −(g0/R)·∫₀ᴴ [1/(T_ISA + ΔT) − 1/T_ISA] dH', and
    ρ = p/(R·(T_ISA + ΔT)). Altitudes are geometric (MSL), not pressure altitudes.
    """

    temperature_offset: float = 0.0

    def __post_init__(self) -> None:
        if not (np.isfinite(self.temperature_offset) and abs(self.temperature_offset) <= 60.0):
            raise InputError(
                "temperature_offset_k", self.temperature_offset, "must be between -60 and 60 K"
            )

    def density(self, altitude: float | np.ndarray) -> np.ndarray | float:
        """Air density (kg/m³) at geometric `altitude` (m MSL)."""
        if self.temperature_offset == 0.0:
            return density(altitude)
        h = np.asarray(altitude, dtype=float)
        air = isa(h)
        grid, log_ratio = _hot_day_pressure(self.temperature_offset)
        p = air.pressure * np.exp(np.interp(h, grid, log_ratio))
        rho = p / (R_DRY * (air.temperature + self.temperature_offset))
        return float(rho) if np.ndim(rho) == 0 else rho


@cache
def _hot_day_pressure(offset: float) -> tuple[np.ndarray, np.ndarray]:
    """ln(p/p_ISA) of an ISA+ΔT column on a 10 m grid of geometric altitude, −5 to 81 km."""
    h = np.arange(MIN_ALTITUDE, MAX_ALTITUDE, 10.0)
    H = R_EARTH * h / (R_EARTH + h)
    t = isa(h).temperature
    f = 1.0 / (t + offset) - 1.0 / t
    cumulative = np.concatenate([[0.0], np.cumsum(0.5 * (f[1:] + f[:-1]) * np.diff(H))])
    at_sea_level = np.interp(0.0, h, cumulative)
    return h, -(G_STANDARD / R_DRY) * (cumulative - at_sea_level)


def virtual_temperature(temperature, pressure, dew_point) -> np.ndarray:
    """T_v = T(1 + r/ε)/(1 + r) (K) with the mixing ratio r = ε·e/(p − e) of the vapour
    pressure e at the dew point (Bolton 1980: e = 611.2·exp(17.67·Td/(Td + 243.5)) Pa, Td in
    °C); where the dew point is not known (NaN) the air is taken as dry."""
    t = np.asarray(temperature, dtype=float)
    p = np.asarray(pressure, dtype=float)
    td = np.asarray(dew_point, dtype=float) - 273.15
    e = 611.2 * np.exp(17.67 * td / (td + 243.5))
    r = np.where(np.isfinite(e), EPSILON * e / (p - e), 0.0)
    return t * (1.0 + r / EPSILON) / (1.0 + r)


@dataclass(frozen=True)
class SoundingAtmosphere:
    """The air of a sounding: ρ = p/(R·T_v), ln p and T_v interpolated linearly in
    altitude between the levels; above and below them the ISA, shifted to meet the nearest
    level (with a warning from whoever builds it)."""

    altitude: np.ndarray  # m MSL, rising
    pressure: np.ndarray  # Pa
    virtual_temperature: np.ndarray  # K

    @classmethod
    def from_levels(cls, altitude, pressure, temperature, dew_point) -> SoundingAtmosphere:
        return cls(
            np.asarray(altitude, dtype=float),
            np.asarray(pressure, dtype=float),
            virtual_temperature(temperature, pressure, dew_point),
        )

    def density(self, altitude: float | np.ndarray) -> np.ndarray | float:
        """Air density (kg/m³) at geometric `altitude` (m MSL)."""
        h = np.asarray(altitude, dtype=float)
        inside = (
            np.interp(h, self.altitude, np.log(self.pressure)),
            np.interp(h, self.altitude, self.virtual_temperature),
        )
        rho = np.exp(inside[0]) / (R_DRY * inside[1])
        # beyond the levels: ISA scaled to match the density at the nearest level
        lo, hi = self.altitude[0], self.altitude[-1]
        for edge, mask in ((lo, h < lo), (hi, h > hi)):
            if np.any(mask):
                at_edge = float(self.density(edge))
                rho = np.where(
                    mask,
                    density(np.clip(h, MIN_ALTITUDE, MAX_ALTITUDE)) * at_edge / density(edge),
                    rho,
                )
        return float(rho) if np.ndim(rho) == 0 else rho
