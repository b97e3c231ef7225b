"""Dryden turbulence (`ramair.environment.turbulence`): the generated gusts have the Dryden
spectra and variances within sampling error; each trajectory's gusts are its own seed's."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from scipy.signal import welch

from ramair.environment.turbulence import dryden_series

SPEED, DT = 15.0, 0.02  # m/s, s
SIGMA = np.array([1.5, 1.2, 0.8])  # m/s: along, across, down
LENGTH = np.array([200.0, 150.0, 50.0])  # m
N = 2**20  # samples: 5.8 h of flight
SEGMENT = 2**14


def _table(sigma=SIGMA, length=LENGTH):
    row = np.concatenate([sigma, length])
    return np.array([-1000.0, 30_000.0]), np.array([row, row])


def dryden_psd(f: np.ndarray, sigma: float, length: float, first_order: bool) -> np.ndarray:
    """The Dryden spectrum met at SPEED, one-sided, per Hz: Φ(Ω)·dΩ/df with Ω = 2πf/V."""
    om = 2.0 * np.pi * f / SPEED
    x = (length * om) ** 2
    if first_order:
        phi = sigma**2 * 2.0 * length / np.pi / (1.0 + x)
    else:
        phi = sigma**2 * length / np.pi * (1.0 + 3.0 * x) / (1.0 + x) ** 2
    return phi * 2.0 * np.pi / SPEED


@pytest.fixture(scope="module")
def gusts():
    h, p = _table()
    return dryden_series(N, DT, SPEED, 1000.0, h, p, 12345.0)


def test_the_gusts_have_the_dryden_spectra(gusts):
    """Welch's estimate (segments of 328 s, half overlapping) in frequency bands from
    0.005 Hz to 2.5 Hz (a tenth of Nyquist: no aliasing to speak of) against the forms,
    within 4 standard errors of each band's mean (1/√(segments × bins) each)."""
    f, psd = welch(gusts, fs=1.0 / DT, nperseg=SEGMENT, axis=0)
    segments = 2 * N // SEGMENT - 1
    edges = np.geomspace(0.005, 2.5, 13)
    for c in range(3):
        model = dryden_psd(f, SIGMA[c], LENGTH[c], first_order=c == 0)
        for lo, hi in itertools.pairwise(edges):
            band = (f >= lo) & (f < hi)
            bins = int(band.sum())
            assert bins >= 1
            ratio = np.mean(psd[band, c] / model[band])
            # Hann windows at half overlap: each segment about 0.9 of an independent one
            se = 1.0 / math.sqrt(0.9 * segments * bins)
            assert abs(ratio - 1.0) < 4.0 * se + 0.01, (c, lo, ratio)


def test_the_gusts_have_the_stated_variances(gusts):
    """Var = σ² within sampling error: for a process of correlation time τ = L/V, over T
    the variance's standard error is about σ²·√(2τ/T)·√2 (the cascade's longer tail)."""
    t = N * DT
    for c in range(3):
        tau = LENGTH[c] / SPEED
        se = SIGMA[c] ** 2 * math.sqrt(4.0 * tau / t)
        assert np.var(gusts[:, c]) == pytest.approx(SIGMA[c] ** 2, abs=4.0 * se)
        assert abs(np.mean(gusts[:, c])) < 4.0 * SIGMA[c] * math.sqrt(2.0 * tau / t)


def test_each_seed_its_own_gusts():
    h, p = _table()
    a = dryden_series(500, DT, SPEED, 1000.0, h, p, 7.0)
    b = dryden_series(500, DT, SPEED, 1000.0, h, p, 7.0)
    c = dryden_series(500, DT, SPEED, 1000.0, h, p, 8.0)
    assert np.array_equal(a, b)
    assert np.max(np.abs(a - c)) > 0.1
    # the components are uncorrelated with each other
    long = dryden_series(200_000, DT, SPEED, 1000.0, h, p, 9.0)
    r = np.corrcoef(long.T)
    assert np.max(np.abs(r[np.triu_indices(3, 1)])) < 0.1


def test_no_intensity_no_gusts():
    h, p = _table(sigma=np.zeros(3))
    assert np.all(dryden_series(100, DT, SPEED, 1000.0, h, p, 1.0) == 0.0)


def test_the_dryden_tables_follow_mil_f_8785c():
    """Low altitude (at 500 ft: L_u = 500/(0.177 + 0.000823·500)^1.2 = 944.66 ft, σ_u/σ_w =
    1/0.5885^0.4 = 1.236, σ_w = 0.1 W20, L_w = h); medium/high altitude from Fig. 7's curves
    with L = 1750 ft (moderate at 25,000 ft: 6.6 ft/s); continuous through 1000–2000 ft."""
    from ramair.environment.turbulence import FOOT, KNOT, Dryden

    light = Dryden("light")
    p = light.at(np.array([500.0 * FOOT]))[0]
    sigma_w = 0.1 * 15.0 * KNOT
    assert p[2] == pytest.approx(sigma_w, rel=1e-12)
    assert p[0] == pytest.approx(sigma_w / 0.5885**0.4, rel=1e-12)
    assert p[0] / p[2] == pytest.approx(1.236, abs=1e-3)
    assert p[3] / FOOT == pytest.approx(944.66, abs=0.01)
    assert p[5] / FOOT == pytest.approx(500.0, rel=1e-12)
    high = Dryden("moderate").at(np.array([25_000.0 * FOOT]))[0]
    np.testing.assert_allclose(high[:3], 6.6 * FOOT, rtol=1e-12)
    np.testing.assert_allclose(high[3:], 1750.0 * FOOT, rtol=1e-12)
    h = np.linspace(0.0, 3000.0 * FOOT, 3001)
    table = Dryden("severe").at(h)
    assert np.max(np.abs(np.diff(table[:, :3], axis=0))) < 0.01  # m/s per foot: no jump
    at_1000 = Dryden("severe").at(np.array([1000.0 * FOOT]))[0]
    np.testing.assert_allclose(at_1000[:3], 0.1 * 45.0 * KNOT, rtol=1e-12)  # σ_u = σ_w there


@pytest.mark.parametrize(("level", "field"), [("stormy", "level"), ("light", "w20")])
def test_bad_turbulence_values_are_refused_by_name(level, field):
    from ramair.environment.turbulence import Dryden
    from ramair.errors import InputError

    with pytest.raises(InputError, match=field):
        Dryden(level, w20=-1.0 if field == "w20" else None)
