"""Forecast error: the wind a drop meets is the forecast's (or the sounding's) plus an error
that varies with height.

Each horizontal component of the error is a zero-mean Gaussian process in altitude with
standard deviation σ and the exponential correlation exp(−|Δh|/L) of correlation length L —
an Ornstein–Uhlenbeck process in height. On any grid of altitudes h_k it is generated
exactly, level by level: e_{k+1} = ρ_k e_k + √(1 − ρ_k²) σ ξ_k with ρ_k = exp(−(h_{k+1} −
h_k)/L) and ξ_k standard normal (the process is Markov, so no approximation is made). N
profiles are made at once, one generator each, so that a sample of a study can be made again
alone from its own seed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ramair.environment.wind import WindProfile
from ramair.errors import InputError

#: The vertical spacing (m) errors are generated on unless a grid is given: a tenth of a
#: typical correlation length and finer than any sounding's levels.
ERROR_STEP = 25.0


def sample_generator(root_seed: int, index: int) -> np.random.Generator:
    """The random generator of sample `index` of a study seeded `root_seed`: independent
    streams from NumPy's SeedSequence of the pair, so any sample can be drawn again alone."""
    return np.random.default_rng(np.random.SeedSequence([int(root_seed), int(index)]))


@dataclass(frozen=True)
class ForecastError:
    """Random wind error of `sigma` (m/s, each horizontal component) correlated over
    `correlation_length` (m) in height."""

    sigma: float
    correlation_length: float

    def __post_init__(self) -> None:
        if not (math.isfinite(self.sigma) and 0.0 <= self.sigma <= 50.0):
            raise InputError("forecast_error.sigma_m_s", self.sigma, "must be 0 to 50 m/s")
        if not (math.isfinite(self.correlation_length) and 10.0 <= self.correlation_length):
            raise InputError(
                "forecast_error.correlation_length_m",
                self.correlation_length,
                "must be at least 10 m",
            )

    def errors(self, altitudes: np.ndarray, generators) -> np.ndarray:
        """The error (N × K × 2: north, east, m/s) at rising `altitudes` (K, m) of N profiles,
        one from each of `generators` (numpy Generators)."""
        h = np.asarray(altitudes, dtype=float)
        if h.ndim != 1 or h.size < 1 or np.any(np.diff(h) <= 0):
            raise InputError("altitudes", h.shape, "must be rising altitudes")
        # each profile's normals drawn from its own generator, in one order: level, component
        xi = np.stack([g.standard_normal((h.size, 2)) for g in generators])
        rho = np.exp(-np.diff(h) / self.correlation_length)
        keep = np.sqrt(1.0 - rho * rho)
        e = np.empty_like(xi)
        e[:, 0] = self.sigma * xi[:, 0]
        for k in range(1, h.size):
            e[:, k] = rho[k - 1] * e[:, k - 1] + keep[k - 1] * self.sigma * xi[:, k]
        return e

    def perturbed(
        self, wind, low: float, high: float, generators, step: float = ERROR_STEP
    ) -> list[WindProfile]:
        """N profiles of `wind` (anything with `at(altitude)`) from `low` to `high` (m),
        each plus its own error (one per generator), tabulated every `step` m."""
        if not high > low:
            raise InputError("altitudes", (low, high), "the top must be above the bottom")
        count = max(math.ceil((high - low) / step) + 1, 2)
        h = np.linspace(low, high, count)
        base = np.asarray(wind.at(h), dtype=float)
        e = self.errors(h, generators)
        profiles = []
        for k in range(e.shape[0]):
            v = base.copy()
            v[:, :2] += e[k]
            profiles.append(WindProfile(h, v))
        return profiles
