"""Continuous turbulence: the Dryden model (MIL-F-8785C, MIL-HDBK-1797), generated inside
the compiled batch for each trajectory from its own seed.

The gusts are frozen turbulence flown through at the airspeed V: along the horizontal
air-relative flight path (u), across it (v, to the right) and vertically (w, down). Their
spectra in spatial frequency Ω (rad/m), one-sided, each integrating to σ²:

    Φ_u(Ω) = σ_u² (2 L_u/π) / (1 + (L_u Ω)²)
    Φ_v(Ω) = σ_v² (L_v/π) (1 + 3 (L_v Ω)²) / (1 + (L_v Ω)²)²        (and Φ_w alike)

(MIL-F-8785C's form; MIL-HDBK-1797 writes the same spectra with half the lateral and
vertical scale lengths, 2 L_v → L_v.) In time, at speed V, each is white noise through a
forming filter with τ = L/V: u through 1/(1 + τs), v and w through (1 + √3 τs)/(1 + τs)²
= √3/(1 + τs) + (1 − √3)/(1 + τs)² — a cascade of two equal lags. Both are stepped exactly
(the discrete transition and noise covariance of the linear filter over the step), so the
spectra hold at any step and for τ changing with height and speed; the filters' states
are kept at unit variance and scaled by σ(h) on the way out.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ramair.compiled import into_batch_kernels, keep_cache_current
from ramair.environment.noise import TURBULENCE_STREAM, normal, normal_pair, stream_seed
from ramair.layout import Layout, Slot

SQRT3 = np.sqrt(3.0)

TURBULENCE_STATE = Layout(
    "turbulence state",
    (
        Slot("z_u", "—", "the u filter's state (unit variance)"),
        Slot("z_v1", "—", "the v cascade's first lag"),
        Slot("z_v2", "—", "the v cascade's second lag"),
        Slot("z_w1", "—", "the w cascade's first lag"),
        Slot("z_w2", "—", "the w cascade's second lag"),
        Slot("draws", "—", "the noise's counter: normal numbers, or pairs of them, drawn"),
        Slot("seed", "—", "the stream's seed"),
    ),
)
TS = TURBULENCE_STATE.index
STATE_SIZE = TURBULENCE_STATE.size

#: The columns of a turbulence table, by altitude.
TURBULENCE_COLUMNS = ("sigma_u", "sigma_v", "sigma_w", "length_u", "length_v", "length_w")


@njit(cache=True)
def start_turbulence(seed, z):  # pragma: no cover - compiled
    """The filters' state z (TURBULENCE_STATE) of a trajectory seeded `seed`, drawn from
    their stationary distribution: z_u ~ N(0, 1); each cascade's (z1, z2) ~ N(0, C),
    C = [[1/2, 1/4], [1/4, 1/4]] (the output √3 z1 + (1 − √3) z2 then has unit variance)."""
    s = stream_seed(seed, TURBULENCE_STREAM)
    z[TS.SEED] = s
    z[TS.Z_U] = normal(s, 0)
    l11, l21 = np.sqrt(0.5), np.sqrt(0.125)  # the Cholesky factor of C
    n1, n2, n3, n4 = normal(s, 1), normal(s, 2), normal(s, 3), normal(s, 4)
    z[TS.Z_V1], z[TS.Z_V2] = l11 * n1, l21 * (n1 + n2)
    z[TS.Z_W1], z[TS.Z_W2] = l11 * n3, l21 * (n3 + n4)
    z[TS.DRAWS] = 5.0


@njit(cache=True, inline="always")
def _lag(z, i, a, n):  # pragma: no cover - compiled
    """One exact step of a unit-variance first-order lag over a = Δt/τ."""
    e = np.exp(-a)
    z[i] = e * z[i] + np.sqrt(-np.expm1(-2.0 * a)) * n


@njit(cache=True, inline=into_batch_kernels)
def _cascade(z, i, a, n1, n2):  # pragma: no cover - compiled
    """One exact step over a = Δt/τ of two equal lags in cascade, z1' = (w − z1)/τ,
    z2' = (z1 − z2)/τ, with white noise w of intensity τ (stationary C as above): the
    transition e^{−a}[[1, 0], [a, 1]] and the noise covariance Q of the step."""
    e = np.exp(-a)
    e2 = e * e
    q11 = -0.5 * np.expm1(-2.0 * a)
    if a < 2e-3:  # their series (to 1e-8): the closed forms lose digits to cancellation
        q12 = a * a * (0.5 - a * (2.0 / 3.0) + 0.5 * a * a)
        q22 = a * a * a * (1.0 / 3.0 - 0.5 * a + 0.4 * a * a)
    else:
        q12 = 0.25 * (1.0 - e2 * (1.0 + 2.0 * a))
        q22 = 0.125 * (2.0 - e2 * (2.0 + 4.0 * a + 4.0 * a * a))
    l11 = np.sqrt(q11)
    l21 = q12 / l11 if l11 > 0.0 else 0.0
    l22 = np.sqrt(max(q22 - l21 * l21, 0.0))
    z1, z2 = z[i], z[i + 1]
    z[i] = e * z1 + l11 * n1
    z[i + 1] = e * (a * z1 + z2) + l21 * n1 + l22 * n2


@njit(cache=True, inline="always")
def _table(h, table_h, table_p, c):  # pragma: no cover - compiled
    """Column c of the table at altitude h: linear between its evenly spaced altitudes."""
    n = table_h.size
    s = (h - table_h[0]) / (table_h[1] - table_h[0])
    if s <= 0.0:
        return table_p[0, c]
    if s >= n - 1:
        return table_p[n - 1, c]
    k = int(s)
    f = s - k
    return table_p[k, c] * (1.0 - f) + table_p[k + 1, c] * f


@njit(cache=True)
def advance_turbulence(z, dt, speed, h, table_h, table_p, scale, out):  # pragma: no cover
    """Step the filters z over dt (s) at airspeed `speed` (m/s) and altitude h (m), the
    intensities and scale lengths (TURBULENCE_COLUMNS) read from the table (at evenly
    spaced altitudes table_h) at h and the intensities times `scale`; write the gusts
    along the path, across it and down (m/s) into out."""
    v = max(speed, 0.1)
    s, k = z[TS.SEED], z[TS.DRAWS]
    n0, n1 = normal_pair(s, k)
    n2, n3 = normal_pair(s, k + 1)
    n4, _ = normal_pair(s, k + 2)
    z[TS.DRAWS] = k + 3.0
    _lag(z, TS.Z_U, v * dt / _table(h, table_h, table_p, 3), n0)
    _cascade(z, TS.Z_V1, v * dt / _table(h, table_h, table_p, 4), n1, n2)
    _cascade(z, TS.Z_W1, v * dt / _table(h, table_h, table_p, 5), n3, n4)
    out[0] = scale * _table(h, table_h, table_p, 0) * z[TS.Z_U]
    out[1] = (
        scale * _table(h, table_h, table_p, 1) * (SQRT3 * z[TS.Z_V1] + (1.0 - SQRT3) * z[TS.Z_V2])
    )
    out[2] = (
        scale * _table(h, table_h, table_p, 2) * (SQRT3 * z[TS.Z_W1] + (1.0 - SQRT3) * z[TS.Z_W2])
    )


@njit(cache=True)
def dryden_series(n, dt, speed, h, table_h, table_p, seed):  # pragma: no cover - compiled
    """n samples every dt (s) of the gusts (n × 3: along, across, down; m/s) met at a
    constant airspeed (m/s) and altitude (m): for tests of the spectra."""
    z = np.empty(STATE_SIZE)
    start_turbulence(seed, z)
    out = np.empty((n, 3))
    g = np.empty(3)
    for i in range(n):
        advance_turbulence(z, dt, speed, h, table_h, table_p, 1.0, g)
        out[i, 0], out[i, 1], out[i, 2] = g[0], g[1], g[2]
    return out


keep_cache_current(globals())


# --- the Python side: Dryden's intensities and scale lengths by height ---------------------

FOOT = 0.3048
KNOT = 1852.0 / 3600.0
#: MIL-F-8785C Fig. 7 (MIL-HDBK-1797's counterpart): σ (ft/s) of the medium/high-altitude
#: turbulence against altitude (ft) for seven probabilities of exceedance — as JSBSim's
#: FGWinds.cpp and MATLAB's Dryden block both tabulate it.
HIGH_ALTITUDES_FT = (500, 1750, 3750, 7500, 15000, 25000, 35000, 45000, 55000, 65000, 75000, 80000)
HIGH_SIGMA_FT_S = {
    "2e-1": (3.2, 2.2, 1.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    "1e-1": (4.2, 3.6, 3.3, 1.6, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    "1e-2": (6.6, 6.9, 7.4, 6.7, 4.6, 2.7, 0.4, 0.0, 0.0, 0.0, 0.0, 0.0),
    "1e-3": (8.6, 9.6, 10.6, 10.1, 8.0, 6.6, 5.0, 4.2, 2.7, 0.0, 0.0, 0.0),
    "1e-4": (11.8, 13.0, 16.0, 15.1, 11.6, 9.7, 8.1, 8.2, 7.9, 4.9, 3.2, 2.1),
    "1e-5": (15.6, 17.6, 23.0, 23.6, 22.1, 20.0, 16.0, 15.1, 12.1, 7.9, 6.2, 5.1),
    "1e-6": (18.7, 21.5, 28.4, 30.2, 30.7, 31.0, 25.2, 23.1, 17.5, 10.7, 8.4, 7.2),
}
#: The named levels: their probability of exceedance aloft and wind at 20 ft near the ground.
LEVELS = {"light": ("1e-2", 15.0 * KNOT), "moderate": ("1e-3", 30.0 * KNOT),
          "severe": ("1e-5", 45.0 * KNOT)}  # fmt: skip
#: Low altitude below this height (ft); medium/high above twice it; between, interpolated.
LOW_TOP_FT = 1000.0
#: The medium/high-altitude scale length (ft), all three components (MIL-F-8785C).
HIGH_LENGTH_FT = 1750.0


def low_altitude(height_ft: np.ndarray, w20: float) -> np.ndarray:
    """MIL-F-8785C's low-altitude model at heights above ground (ft; clamped to 10–1000 ft
    for the scale lengths, 0–1000 ft for the intensities) with the wind w20 at 20 ft (m/s):
    rows of TURBULENCE_COLUMNS in m/s and m. σ_w = 0.1 W20, σ_u = σ_v = σ_w/(0.177 +
    0.000823 h)^0.4; L_w = h, L_u = L_v = h/(0.177 + 0.000823 h)^1.2."""
    h_l = np.clip(height_ft, 10.0, LOW_TOP_FT)
    h_s = np.clip(height_ft, 0.0, LOW_TOP_FT)
    sigma_w = 0.1 * w20 * np.ones_like(h_s)
    sigma_u = sigma_w / (0.177 + 0.000823 * h_s) ** 0.4
    length_u = h_l / (0.177 + 0.000823 * h_l) ** 1.2 * FOOT
    return np.stack([sigma_u, sigma_u, sigma_w, length_u, length_u, h_l * FOOT], axis=-1)


def high_altitude(height_ft: np.ndarray, probability: str) -> np.ndarray:
    """The medium/high-altitude model: σ_u = σ_v = σ_w from Fig. 7's curve of `probability`
    at the height (ft), L = 1750 ft each."""
    sigma = np.interp(height_ft, HIGH_ALTITUDES_FT, HIGH_SIGMA_FT_S[probability]) * FOOT
    length = np.full_like(sigma, HIGH_LENGTH_FT * FOOT)
    return np.stack([sigma, sigma, sigma, length, length, length], axis=-1)


class Dryden:
    """Dryden turbulence of a named level ("light", "moderate", "severe") or of a
    probability of exceedance aloft (HIGH_SIGMA_FT_S's keys) with the wind at 20 ft `w20`
    (m/s; the level's by default, 15, 30, 45 kt). Heights are above the ground."""

    def __init__(self, level: str = "light", w20: float | None = None):
        from ramair.errors import InputError

        if level in LEVELS:
            probability, default_w20 = LEVELS[level]
        elif level in HIGH_SIGMA_FT_S:
            probability, default_w20 = level, LEVELS["light"][1]
        else:
            allowed = ", ".join([*LEVELS, *HIGH_SIGMA_FT_S])
            raise InputError("turbulence.level", level, f"must be one of {allowed}")
        w20 = default_w20 if w20 is None else float(w20)
        if not (np.isfinite(w20) and 0.0 <= w20 <= 60.0):
            raise InputError("turbulence.w20_m_s", w20, "must be 0 to 60 m/s")
        self.level, self.probability, self.w20 = level, probability, w20

    def __repr__(self) -> str:
        return f"Dryden({self.level!r}, w20={self.w20:g})"

    def at(self, height: np.ndarray) -> np.ndarray:
        """TURBULENCE_COLUMNS (m/s, m) at heights above the ground (m): low altitude below
        1000 ft, medium/high above 2000 ft, the parameters interpolated between."""
        h_ft = np.asarray(height, dtype=float) / FOOT
        low, high = low_altitude(h_ft, self.w20), high_altitude(h_ft, self.probability)
        f = np.clip((h_ft - LOW_TOP_FT) / LOW_TOP_FT, 0.0, 1.0)[..., None]
        return low + f * (high - low)

    def table(self, ground: float, top: float, step: float = 10.0):
        """The table the kernels read: altitudes (m MSL) from `ground` to `top` every `step`
        m, and TURBULENCE_COLUMNS at each."""
        count = max(int(np.ceil((top - ground) / step)) + 1, 2)
        h = np.linspace(ground, max(top, ground + step), count)
        return h, np.ascontiguousarray(self.at(h - ground))
