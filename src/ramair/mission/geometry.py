"""§1's geometry of a drop: the glide at each height, the reachable radius, the wind drift,
the manoeuvring height and the heights where the wind outruns the canopy.

With h₀ the release altitude (MSL), z_g the target's elevation, h_d the deployment's height
loss and h_a the height kept for the final approach and flare, the system glides from
h₀ − h_d. In the air mass it reaches

    R = ∫ u/w dh   from z_g + h_a up to h₀ − h_d        (= h_m·L/D, h_m = h₀ − z_g − h_d − h_a)

and the wind carries it

    d = ∫ v_wind/w dh   from z_g up to h₀ − h_d,

u and w being the horizontal speed and rate of descent of the trimmed zero-brake glide at
each height's density. The footprint of a release point is the circle of radius R about
the release point + d.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ramair.environment import Environment
from ramair.system import System

#: Largest step of the height grid the integrals are taken on, m.
HEIGHT_STEP = 10.0


@dataclass(frozen=True)
class GlideTable:
    """The zero-brake glide down a column of air: altitude (m MSL, rising), density
    (kg/m³), horizontal speed u and rate of descent w through the air (m/s), and the wind
    (n, 3) NED (m/s) at each altitude."""

    altitude: np.ndarray
    density: np.ndarray
    u: np.ndarray
    w: np.ndarray
    wind: np.ndarray
    L_D: float

    @property
    def wind_speed(self) -> np.ndarray:
        """Horizontal wind speed, m/s."""
        return np.hypot(self.wind[:, 0], self.wind[:, 1])

    def reach(self, bottom: float, top: float) -> float:
        """∫ u/w dh from `bottom` to `top` (m MSL): the glide's range in the air mass, m."""
        return float(_integral(self.altitude, self.u / self.w, bottom, top))

    def drift(self, bottom: float, top: float) -> np.ndarray:
        """∫ v_wind/w dh from `bottom` to `top` (m MSL): (north, east) drift, m."""
        return np.array(
            [_integral(self.altitude, self.wind[:, k] / self.w, bottom, top) for k in (0, 1)]
        )

    def drift_below(self, top: float) -> np.ndarray:
        """(n, 2) drift accumulated from `top` down to each altitude of the table, m."""
        h = np.minimum(self.altitude, top)
        out = np.zeros((h.size, 2))
        for k in (0, 1):
            f = self.wind[:, k] / self.w
            cumulative = np.concatenate([[0.0], np.cumsum(0.5 * (f[1:] + f[:-1]) * np.diff(h))])
            out[:, k] = cumulative[-1] - cumulative
        return out


def _integral(x: np.ndarray, f: np.ndarray, lo: float, hi: float) -> float:
    """Trapezoidal ∫ f dx over [lo, hi] of a tabulated f (x rising), exact at the ends."""
    if hi <= lo:
        return 0.0
    inside = (x > lo) & (x < hi)
    xs = np.concatenate([[lo], x[inside], [hi]])
    fs = np.concatenate([[np.interp(lo, x, f)], f[inside], [np.interp(hi, x, f)]])
    return float(np.trapezoid(fs, xs))


def glide_table(
    system: System, environment: Environment, bottom: float, top: float, knots=()
) -> GlideTable:
    """The trimmed zero-brake glide of `system` from `bottom` to `top` (m MSL) in
    `environment`, on a grid of at most HEIGHT_STEP that includes `knots` (the wind data's
    own levels, so that a piecewise-linear profile is integrated exactly).

    The trim's α, γ and L/D do not depend on density; V scales as 1/√ρ (eq 13).
    """
    from ramair.steady.trim import trim

    n = max(int(np.ceil((top - bottom) / HEIGHT_STEP)), 1) + 1
    grid = np.linspace(bottom, top, n)
    extra = np.asarray(knots, dtype=float)
    grid = np.unique(np.concatenate([grid, extra[(extra > bottom) & (extra < top)]]))
    t = trim(system, 0.0, 0.0)
    rho = np.asarray(environment.density(grid), dtype=float)
    scale = np.sqrt(t.density / rho)
    return GlideTable(
        altitude=grid,
        density=rho,
        u=t.u * scale,
        w=t.w * scale,
        wind=environment.wind_at(grid),
        L_D=float(t.L_D),
    )


def no_penetration_bands(table: GlideTable) -> list[tuple[float, float]]:
    """Height bands (bottom, top), m MSL, where the horizontal wind is at least the
    horizontal airspeed u: the canopy cannot make way against it there."""
    excess = table.wind_speed - table.u
    h = table.altitude
    bands = []
    inside = excess >= 0
    k = 0
    while k < h.size:
        if not inside[k]:
            k += 1
            continue
        j = k
        while j + 1 < h.size and inside[j + 1]:
            j += 1
        lo = h[k] if k == 0 else _crossing(h[k - 1], h[k], excess[k - 1], excess[k])
        hi = h[j] if j == h.size - 1 else _crossing(h[j], h[j + 1], excess[j], excess[j + 1])
        bands.append((float(lo), float(hi)))
        k = j + 1
    return bands


def _crossing(h0: float, h1: float, f0: float, f1: float) -> float:
    return h0 + (h1 - h0) * (0.0 - f0) / (f1 - f0) if f1 != f0 else h0
